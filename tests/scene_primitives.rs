//! Oriented boxes, cylinders and spheres through every query and stage of the core: the
//! link queries against an independent reference, the whole-arm clearance with and without
//! the broad phase, the motion check's guarantee on thin turned obstacles, start and goal
//! validation, the potential field, and whole plans (both profiles, the floor, deadlines and
//! cancellation).

use crate::common::dense_check::problem::recheck_trajectory;
use nalgebra::{UnitQuaternion, Vector3};
use panda_planner::core::collision::arm_boxes::{
    arm_clearance_broad_phase, arm_clearance_exhaustive,
};
use panda_planner::core::collision::point_obstacle::closest_point;
use panda_planner::core::collision::segment_obstacle::{
    segment_distance, segment_distance_bound, segment_touches, touches_box,
};
use panda_planner::core::collision::{LinkModel, ObstacleShape, Obstacles};
use panda_planner::core::pipeline::{self, PlanJob};
use panda_planner::core::planner::apf::ApfParams;
use panda_planner::core::planner::rrt::RrtParams;
use panda_planner::core::planner::{
    Planner, PlannerChoice, PlanningProblem, ProblemError, Status, Termination, ValidityChecker,
};
use panda_planner::core::robot::{JointVector, RobotProfile, forward_kinematics};
use panda_planner::core::scene::{
    BoxObstacle, Cylinder, Floor, Obstacle, OrientedBox, Pose, Scene, Sphere, course_pair, pose,
};
use panda_planner::core::trajectory::TrajectoryOptions;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

fn random_pose(rng: &mut ChaCha8Rng) -> Pose {
    let axis = Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    );
    let q = UnitQuaternion::from_scaled_axis(axis * 2.0).into_inner();
    pose(
        [
            rng.random_range(-0.7..0.7),
            rng.random_range(-0.7..0.7),
            rng.random_range(0.0..1.0),
        ],
        [q.i, q.j, q.k, q.w],
    )
    .unwrap()
}

fn random_primitive(rng: &mut ChaCha8Rng, kind: usize) -> Obstacle {
    let at = random_pose(rng);
    let mut size = || rng.random_range(0.02..0.3);
    match kind % 3 {
        0 => Obstacle::OrientedBox(OrientedBox::new([size(), size(), size()], at).unwrap()),
        1 => Obstacle::Cylinder(Cylinder::new(size(), size() / 2.0, at).unwrap()),
        _ => Obstacle::Sphere(Sphere::new(size() / 2.0, at.translation.vector.into()).unwrap()),
    }
}

fn random_configuration(rng: &mut ChaCha8Rng) -> JointVector {
    let limits = RobotProfile::panda().limits;
    JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]))
}

/// The segment's distance from the obstacle, bracketed by the exact point distances (parry's
/// point projection, an independent code path) of 2001 points along it.
fn bracket(a: &Vector3<f64>, b: &Vector3<f64>, shape: &ObstacleShape) -> (f64, f64) {
    const STEPS: usize = 2000;
    let least = (0..=STEPS)
        .map(|k| closest_point(&(a + (b - a) * (k as f64 / STEPS as f64)), shape).1)
        .fold(f64::INFINITY, f64::min);
    let half_spacing = (b - a).norm() / STEPS as f64 / 2.0;
    ((least - half_spacing).max(0.0), least)
}

#[test]
fn link_queries_on_every_primitive_agree_with_point_projection() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let mut contacts = 0;
    for trial in 0..900 {
        let shape = ObstacleShape::new(&random_primitive(&mut rng, trial));
        let mut point = || {
            Vector3::new(
                rng.random_range(-0.9..0.9),
                rng.random_range(-0.9..0.9),
                rng.random_range(-0.2..1.2),
            )
        };
        let (a, b) = (point(), point());
        let distance = segment_distance(&a, &b, &shape);
        let (low, high) = bracket(&a, &b, &shape);
        // Every kind reports its distance exact to rounding.
        let tolerance = 1e-12;
        assert!(
            distance >= low - tolerance && distance <= high + tolerance,
            "trial {trial}: {distance} outside [{low}, {high}] for {:?}",
            shape.geometry
        );
        let bound = segment_distance_bound(&a, &b, &shape);
        if touches_box(&a, &b, &shape) {
            assert!(distance == 0.0 && bound < 1e-12, "{bound} vs {distance}");
        } else {
            assert_eq!(bound, distance);
        }
        let touches = segment_touches(&a, &b, &shape);
        assert_eq!(
            touches,
            distance <= 0.0,
            "trial {trial}: contact vs {distance}"
        );
        contacts += usize::from(touches);
    }
    assert!(
        contacts > 10,
        "the trials should meet their obstacles often, got {contacts}"
    );
}

#[test]
fn an_unturned_oriented_box_measures_as_the_course_box() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let course = BoxObstacle::from_bounds([0.2, -0.1, 0.3, 0.5, 0.2, 0.45]).unwrap();
    let centre = (course.min + course.max) / 2.0;
    let size = course.max - course.min;
    let oriented = OrientedBox::new(
        size.into(),
        pose(centre.into(), [0.0, 0.0, 0.0, 1.0]).unwrap(),
    );
    let (aabb, obb) = (
        ObstacleShape::new(&Obstacle::Box(course)),
        ObstacleShape::new(&Obstacle::OrientedBox(oriented.unwrap())),
    );
    for _ in 0..5000 {
        let mut point = || {
            Vector3::new(
                rng.random_range(-0.2..0.9),
                rng.random_range(-0.5..0.6),
                rng.random_range(0.0..0.8),
            )
        };
        let (a, b) = (point(), point());
        let (d1, d2) = (
            segment_distance(&a, &b, &aabb),
            segment_distance(&a, &b, &obb),
        );
        assert!((d1 - d2).abs() < 1e-12, "{d1} vs {d2}");
        assert_eq!(
            segment_touches(&a, &b, &aabb),
            segment_touches(&a, &b, &obb)
        );
        let (p1, p2) = (closest_point(&a, &aabb), closest_point(&a, &obb));
        assert!((p1.0 - p2.0).norm() < 1e-12 && (p1.1 - p2.1).abs() < 1e-12);
    }
}

#[test]
fn the_broad_phase_gives_the_exhaustive_clearance_on_primitive_scenes() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let objects = (0..80)
        .map(|k| (Some(format!("o{k}")), random_primitive(&mut rng, k)))
        .collect();
    let scene = Scene::objects(objects);
    let obstacles = Obstacles::with_broad_phase(&scene, true);
    let broad_phase = obstacles.broad_phase().unwrap();
    for model in [LinkModel::SEGMENTS, LinkModel::CAPSULES] {
        for _ in 0..300 {
            let arm = forward_kinematics(&random_configuration(&mut rng));
            let exhaustive = arm_clearance_exhaustive(&arm, &obstacles, model);
            assert_eq!(
                arm_clearance_broad_phase(&arm, &obstacles, broad_phase, model),
                exhaustive
            );
        }
    }
}

/// map1's course pair crosses its 6.35 mm plate; a 1 mm plate turned 20° about x, and a disc
/// 1 mm thick in its place, are caught by the motion check just the same.
#[test]
fn thin_turned_obstacles_cannot_be_skipped_by_the_motion_check() {
    let pair = course_pair("map1-demo").unwrap();
    let tilt = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 20f64.to_radians()).into_inner();
    let at = pose([0.3, 0.0, 0.5], [tilt.i, tilt.j, tilt.k, tilt.w]).unwrap();
    let plate = Obstacle::OrientedBox(OrientedBox::new([0.3, 0.6, 0.001], at).unwrap());
    let disc = Obstacle::Cylinder(Cylinder::new(0.001, 0.3, at).unwrap());
    for (name, obstacle) in [("plate", plate), ("disc", disc)] {
        let scene = Scene::objects(vec![(Some(name.to_string()), obstacle)]);
        let checker = ValidityChecker::new(&scene, LinkModel::SEGMENTS);
        let start = checker.check_state(&JointVector::from(pair.start));
        assert!(start.is_free(), "{name}: the start is free");
        assert!(checker.check_state(&JointVector::from(pair.goal)).is_free());
        let blocked = checker
            .check_motion(&start, &JointVector::from(pair.goal))
            .expect_err(name);
        assert_eq!(
            blocked
                .contact
                .describe(checker.obstacles())
                .to_string()
                .split(" (")
                .next(),
            Some(format!("object {name:?}").as_str())
        );
    }
}

#[test]
fn a_start_or_goal_in_contact_names_the_link_and_the_object() {
    let pair = course_pair("map3-demo").unwrap();
    let hand = forward_kinematics(&JointVector::from(pair.goal)).points[9];
    let ball = Obstacle::Sphere(Sphere::new(0.02, hand.into()).unwrap());
    let scene = Scene::objects(vec![(Some("ball".into()), ball)]);
    let error = PlanningProblem::new(
        RobotProfile::panda(),
        scene.clone(),
        LinkModel::SEGMENTS,
        JointVector::from(pair.start),
        JointVector::from(pair.goal),
    )
    .unwrap_err();
    assert!(matches!(
        error,
        ProblemError::InCollision { field: "goal", .. }
    ));
    assert_eq!(
        error.to_string(),
        "goal is in collision with object \"ball\" (link joint7-end_effector)"
    );
    let unnamed = Scene::objects(vec![(None, scene.obstacles[0])]);
    let error = PlanningProblem::new(
        RobotProfile::panda(),
        unnamed,
        LinkModel::SEGMENTS,
        JointVector::from(pair.goal),
        JointVector::from(pair.start),
    )
    .unwrap_err();
    assert_eq!(
        error.to_string(),
        "start is in collision with object 0 (link joint7-end_effector)"
    );
}

/// A block turned 30° about z where map3's box stands, a can beyond it and a ball behind the
/// robot, as a lab would post them.
fn shelf_and_can() -> Scene {
    let turn = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 30f64.to_radians()).into_inner();
    let shelf = Obstacle::posed_box(
        [0.3, 0.2, 0.3],
        pose([0.42, 0.0, 0.2], [turn.i, turn.j, turn.k, turn.w]).unwrap(),
    )
    .unwrap();
    let can = Cylinder::new(
        0.2,
        0.04,
        pose([0.76, 0.0, 0.45], [0.0, 0.0, 0.0, 1.0]).unwrap(),
    );
    let ball = Sphere::new(0.05, [-0.4, 0.0, 0.6]).unwrap();
    Scene::objects(vec![
        (Some("shelf".into()), shelf),
        (Some("can".into()), Obstacle::Cylinder(can.unwrap())),
        (None, Obstacle::Sphere(ball)),
    ])
}

const START: [f64; 7] = [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707];
const GOAL: [f64; 7] = [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707];

fn job(robot: RobotProfile, floor: Option<Floor>, choice: PlannerChoice) -> PlanJob {
    let problem = PlanningProblem::new(
        robot,
        shelf_and_can().with_floor(floor),
        LinkModel::new(choice.default_link_shape(false), 0.0).unwrap(),
        JointVector::from(START),
        JointVector::from(GOAL),
    )
    .unwrap();
    PlanJob {
        problem,
        planner: Planner::new(choice, ApfParams::default(), RrtParams::default()).unwrap(),
        seed: 3,
        timeout: Duration::from_secs(20),
        trajectory: TrajectoryOptions::default(),
    }
}

#[test]
fn plans_among_primitives_pass_the_final_check_for_both_profiles_and_the_floor() {
    for (robot, floor) in [
        (RobotProfile::panda(), None),
        (RobotProfile::panda(), Some(Floor::COURSE)),
        (RobotProfile::fr3(), Some(Floor::COURSE)),
    ] {
        let name = robot.name;
        let job = job(robot, floor, PlannerChoice::Auto);
        let result = pipeline::run(&job, &Termination::with_timeout(job.timeout), 100_000);
        assert_eq!(result.status, Status::Reached, "{name}: {}", result.message);
        let check = &result.final_check.as_ref().unwrap().check;
        assert!(check.passed());
        let nearest = check.min_clearance.unwrap().value;
        assert!(nearest.distance > 0.0 && nearest.obstacle < 3);
        let timed = result.trajectory.as_ref().unwrap();
        recheck_trajectory(name, &job.problem, &timed.trajectory);
        // The same request gives the same plan, bit for bit.
        let again = pipeline::run(&job, &Termination::with_timeout(job.timeout), 100_000);
        assert_eq!(again.outcome.path, result.outcome.path);
    }
}

#[test]
fn the_potential_field_is_repelled_by_primitives_and_stops_before_them() {
    let job = job(RobotProfile::panda(), None, PlannerChoice::Apf);
    let result = pipeline::run(&job, &Termination::with_timeout(job.timeout), 100_000);
    // Whatever ends it, no row of its path touches an object.
    let checker = job.problem.checker();
    for q in &result.outcome.path {
        assert!(checker.check_state(q).is_free(), "{}", result.message);
    }
    // The field near a can points away from its axis.
    let can = ObstacleShape::new(&shelf_and_can().obstacles[1]);
    let near = Vector3::new(0.76 + 0.07, 0.0, 0.45);
    let force = panda_planner::core::planner::apf::forces::repulsive_force(&near, &can, 0.001, 0.1);
    assert!(
        force.x > 0.0 && force.y.abs() < 1e-12 && force.z.abs() < 1e-12,
        "{force}"
    );
}

#[test]
fn deadlines_and_cancellation_stop_plans_among_primitives() {
    let job = job(RobotProfile::panda(), None, PlannerChoice::Apf);
    let cancelled = Arc::new(AtomicBool::new(true));
    let termination = Termination::with_timeout(job.timeout).with_cancel_flag(cancelled);
    let result = pipeline::run(&job, &termination, 100);
    assert_eq!(result.status, Status::Cancelled, "{}", result.message);
    let result = pipeline::run(&job, &Termination::with_timeout(Duration::ZERO), 100);
    assert_eq!(result.status, Status::Timeout, "{}", result.message);
}

/// The bounding box the broad phase and the cheap bounds prune by holds every point of the
/// primitive (points found by projecting far points onto it).
#[test]
fn bounding_boxes_hold_their_primitives() {
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    for trial in 0..300 {
        let shape = ObstacleShape::new(&random_primitive(&mut rng, trial));
        for _ in 0..200 {
            let direction = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            let (surface, _) = closest_point(&(direction * 10.0), &shape);
            for axis in 0..3 {
                assert!(
                    surface[axis] >= shape.min[axis] - 1e-12
                        && surface[axis] <= shape.max[axis] + 1e-12,
                    "trial {trial}: {surface} outside {} – {}",
                    shape.min,
                    shape.max
                );
            }
        }
    }
}
