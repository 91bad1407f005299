//! The dense re-check of one `POST /v1/plan` exchange: the request's scene, and the
//! response's link model, floor, robot, path and trajectory, checked by [`super`]'s own
//! shapes and compared with what the response reports.
//!
//! # Behaviour
//! Only a `reached` plan with a trajectory is checked (nothing else is handed to a robot).
//! The scene is the request's map as the wire converts it (a built-in name through the core's
//! catalogue, or the posted boxes, text, objects or collision objects); the link model,
//! its `link_radius`, the floor and the robot profile are the ones the response says it
//! planned with, and must be the request's where the request named them. The meshes are the
//! ones installed under the server's assets directory. Any finding panics, naming the test's
//! label, the place, the volume and the obstacle.

use super::arm::Arm;
use super::commands::commands;
use super::world::World;
use super::{DenseCheck, Hit, Measured, Minimums, TOLERANCE};
use crate::common::assert_within_robot_limits;
use panda_planner::api::convert::scene;
use panda_planner::api::plan::PlanRequest;
use panda_planner::api::trajectory::TrajectoryReport;
use panda_planner::core::collision::link_model::LinkShape;
use panda_planner::core::robot::{JointVector, RobotProfile};
use panda_planner::robot_meshes::installed_arm_meshes;
use serde_json::Value;
use std::path::Path;

/// Re-checks the plan `response` answered to `request` by a server whose assets are under
/// `assets`; whether it did (only a reached plan with a trajectory is checked).
pub fn recheck_plan(request: &Value, response: &Value, assets: &Path) -> bool {
    if response["status"] != "reached" || response["trajectory"].is_null() {
        return false;
    }
    let label = format!("dense re-check of the plan for {}", short(request));
    let check = plan_check(request, response, assets, &label);
    let trajectory: TrajectoryReport = serde_json::from_value(response["trajectory"].clone())
        .unwrap_or_else(|e| panic!("{label}: the trajectory does not parse: {e}"));
    let start = joints(&request["start"]);
    let waypoints: Vec<JointVector> = trajectory.waypoints.iter().map(|&w| w.into()).collect();
    assert_eq!(
        waypoints[0], start,
        "{label}: the trajectory leaves from elsewhere than the start"
    );

    let samples = commands(&trajectory);
    let fail = |finding: super::Finding| -> ! { panic!("{label}: {finding}") };
    let minimums = check.check_samples(&samples).unwrap_or_else(|f| fail(f));
    assert_within_robot_limits(&label, &samples, &check.limits);
    check.check_segments(&waypoints).unwrap_or_else(|f| fail(f));
    let rows: Vec<JointVector> = response["path"]
        .as_array()
        .expect("a path")
        .iter()
        .map(joints)
        .collect();
    let (row_minimums, rows_measured) = check.check_rows(&rows).unwrap_or_else(|f| fail(f));

    let final_check = &response["diagnostics"]["final_check"];
    let reported_samples = final_check["samples"]
        .as_u64()
        .expect("final_check.samples") as usize;
    assert!(
        (reported_samples..=reported_samples + 1).contains(&samples.len()),
        "{label}: {} commands re-checked, the final check checked {reported_samples}",
        samples.len()
    );
    agree_with_final_check(&check, &samples, &minimums, final_check, &label);
    let tolerance = check.world.any_tolerance();
    agree_with_rows(&row_minimums, &rows_measured, response, tolerance, &label);
    true
}

/// The check of the plan's scene, link model, floor and robot.
fn plan_check(request: &Value, response: &Value, assets: &Path, label: &str) -> DenseCheck {
    let parsed: PlanRequest = serde_json::from_value(request.clone())
        .unwrap_or_else(|e| panic!("{label}: the request does not parse: {e}"));
    let scene = scene(&parsed.map, usize::MAX)
        .unwrap_or_else(|e| panic!("{label}: the request's map: {}", e.detail));
    let diagnostics = &response["diagnostics"];
    let link_model = diagnostics["link_model"]
        .as_str()
        .expect("diagnostics.link_model");
    let margin = diagnostics["link_radius"]
        .as_f64()
        .expect("diagnostics.link_radius");
    if let Some(asked) = &parsed.link_model {
        assert_eq!(
            asked, link_model,
            "{label}: planned with another link model"
        );
    }
    if let Some(asked) = parsed.link_radius {
        assert_eq!(asked, margin, "{label}: planned with another link_radius");
    }
    let robot = response["robot"]
        .as_str()
        .expect("the response names its robot");
    assert_eq!(
        parsed.robot.as_deref().unwrap_or("panda"),
        robot,
        "{label}: another robot"
    );
    let limits = RobotProfile::from_name(robot)
        .expect("a known robot")
        .limits;
    let arm = match LinkShape::from_name(link_model).expect("a known link model") {
        LinkShape::Meshes => {
            let meshes = installed_arm_meshes(assets)
                .unwrap_or_else(|e| panic!("{label}: planned with the meshes, but {e}"));
            Arm::meshes(meshes.meshes(), margin)
        }
        shape => Arm::capsules(shape, margin),
    };
    let floor = diagnostics["floor"].as_f64();
    DenseCheck::new(World::new(&scene, floor), arm, limits)
}

/// The final check's closest obstacle, self pair and floor: the same pair at the same sample
/// measures the same here, and no sample comes closer.
fn agree_with_final_check(
    check: &DenseCheck,
    samples: &[JointVector],
    minimums: &Minimums,
    reported: &Value,
    label: &str,
) {
    let kinds = [
        ("min_clearance", &minimums.obstacle),
        ("min_self_clearance", &minimums.itself),
        ("min_floor_clearance", &minimums.floor),
    ];
    for (field, mine) in kinds {
        let theirs = &reported[field];
        let Some((nearest, at)) = mine else {
            assert!(
                theirs.is_null(),
                "{label}: final_check.{field} {theirs}, none here"
            );
            continue;
        };
        let distance = theirs["distance"].as_f64().unwrap_or_else(|| {
            panic!("{label}: final_check.{field} is {theirs}, here {nearest:?}")
        });
        let sample = theirs["sample"].as_u64().expect("the sample") as usize;
        let same_pair = pair_distance(check, &samples[sample], theirs);
        let tolerance = match theirs["box"].as_u64() {
            Some(index) => check.world.tolerance(index as usize),
            None => TOLERANCE,
        };
        assert!(
            (same_pair - distance).abs() <= tolerance,
            "{label}: final_check.{field} {theirs}: the same pair measures {same_pair} here"
        );
        assert!(
            (nearest.distance - distance).abs() <= tolerance,
            "{label}: final_check.{field} {theirs}: the nearest here is {} at sample {at} ({:.9} m)",
            nearest.hit,
            nearest.distance
        );
    }
}

/// The distance at `q` of the pair a reported clearance names.
fn pair_distance(check: &DenseCheck, q: &JointVector, reported: &Value) -> f64 {
    let link = reported["link"].as_str().expect("a link");
    let measured = check.measure_named(
        q,
        &match reported["kind"].as_str() {
            Some("box") => Hit::Obstacle {
                volume: link.into(),
                index: reported["box"].as_u64().unwrap() as usize,
                obstacle: String::new(),
            },
            Some("self") => Hit::SelfCollision {
                first: static_name(link),
                second: static_name(reported["other_link"].as_str().unwrap()),
            },
            Some("floor") => Hit::Floor {
                volume: link.into(),
                height: reported["floor_height"].as_f64().unwrap(),
            },
            other => panic!("unknown clearance kind {other:?}"),
        },
    );
    measured.unwrap_or_else(|| panic!("no such pair here: {reported}"))
}

fn static_name(name: &str) -> &'static str {
    panda_planner::core::robot::link_frames::FRANKA_LINK_NAMES
        .into_iter()
        .find(|n| *n == name)
        .unwrap_or_else(|| panic!("no Franka link {name:?}"))
}

/// The rows' `path_clearance` and the plan's `min_clearance` over them.
fn agree_with_rows(
    minimums: &Minimums,
    rows: &[Measured],
    response: &Value,
    tolerance: f64,
    label: &str,
) {
    let reported = response["path_clearance"]
        .as_array()
        .expect("path_clearance");
    for (index, (theirs, mine)) in reported.iter().zip(rows).enumerate() {
        let mine = mine.obstacle.as_ref().map(|n| n.distance);
        match (theirs.as_f64(), mine) {
            (Some(theirs), Some(mine)) => assert!(
                (theirs - mine).abs() <= tolerance,
                "{label}: path_clearance[{index}] {theirs}, here {mine}"
            ),
            (None, None) => {}
            (theirs, mine) => panic!("{label}: path_clearance[{index}] {theirs:?}, here {mine:?}"),
        }
    }
    let thinned = response["path_rows"]["thinned"].as_bool().unwrap_or(true);
    let theirs = &response["diagnostics"]["min_clearance"];
    if let (false, Some(distance), Some((nearest, _))) =
        (thinned, theirs["distance"].as_f64(), &minimums.obstacle)
    {
        assert!(
            (nearest.distance - distance).abs() <= tolerance,
            "{label}: diagnostics.min_clearance {theirs}, the nearest row here {nearest:?}"
        );
    }
}

fn joints(value: &Value) -> JointVector {
    let values: Vec<f64> = value
        .as_array()
        .expect("seven joint values")
        .iter()
        .map(|v| v.as_f64().expect("a number"))
        .collect();
    JointVector::from_column_slice(&values)
}

/// The request in at most 200 characters, to name it in messages.
fn short(request: &Value) -> String {
    let text = request.to_string();
    match text.char_indices().nth(200) {
        Some((end, _)) => format!("{}…", &text[..end]),
        None => text,
    }
}
