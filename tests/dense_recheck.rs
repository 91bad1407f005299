//! The tests' dense re-check (`tests/common/dense_check`) can fail, and says where: a
//! trajectory through an obstacle, one grazing the floor, one into self-collision, one too
//! fast, and a segment that crosses map1's 6.35 mm plate between two free samples are each
//! reported with the place, the volume and what it touches. Its own bounds hold: its
//! integration of the wire's jerk phases gives the core's commands, and no arm point moves
//! farther than its sweep bound says.

use crate::common::dense_check::arm::Arm;
use crate::common::dense_check::commands::{PERIOD, commands};
use crate::common::dense_check::world::World;
use crate::common::dense_check::{DenseCheck, Hit, Place};
use crate::common::{
    GOAL, SELF_COLLIDING, START, VIA, assert_within_robot_limits, panda_with, plan_through,
};
use nalgebra::Vector3;
use panda_planner::config::DEFAULT_ASSETS_DIR;
use panda_planner::core::collision::link_model::{LinkShape, PANDA_CAPSULE_RADII};
use panda_planner::core::robot::{JointVector, LINKS, RobotProfile, forward_kinematics};
use panda_planner::core::scene::{BoxObstacle, Scene, builtin_map, course_pair};
use panda_planner::robot_meshes::installed_arm_meshes;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::Path;

fn panda() -> panda_planner::core::robot::JointLimits {
    RobotProfile::panda().limits
}

/// The 1 ms commands of the Panda-timed motion through `waypoints`, as the wire carries it.
fn commands_through(waypoints: &[[f64; 7]]) -> Vec<JointVector> {
    let plan = plan_through(waypoints, &panda());
    commands(plan.trajectory.as_ref().unwrap())
}

fn capsules(scene: &Scene, floor: Option<f64>) -> DenseCheck {
    DenseCheck::new(
        World::new(scene, floor),
        Arm::capsules(LinkShape::Capsules, 0.0),
        panda(),
    )
}

#[test]
fn a_trajectory_through_a_box_is_reported_at_its_first_sample_in_contact_naming_link_and_box() {
    // A 2 cm box around the end effector where the motion passes VIA.
    let hand = forward_kinematics(&VIA.into()).points[9];
    let r = Vector3::repeat(0.01);
    let scene = Scene::new(vec![BoxObstacle {
        min: hand - r,
        max: hand + r,
    }]);
    let check = DenseCheck::new(
        World::new(&scene, None),
        Arm::capsules(LinkShape::Segments, 0.0),
        panda(),
    );
    let samples = commands_through(&[START, VIA, GOAL]);
    let finding = check
        .check_samples(&samples)
        .expect_err("the box is in the way");
    let Place::Sample { index, t } = finding.place else {
        panic!("{finding}")
    };
    assert_eq!(
        finding.hit,
        Hit::Obstacle {
            volume: "joint7-end_effector".into(),
            index: 0,
            obstacle: "box 0".into()
        },
        "{finding}"
    );
    assert!(finding.distance <= 0.0);
    assert_eq!(t, index as f64 * PERIOD);
    // The first in contact: the sample before is free.
    assert!(
        check.measure(&samples[index - 1]).contact().is_none(),
        "{finding}"
    );
    assert!(
        finding.to_string().starts_with(&format!(
            "sample {index} (t = {t:.3} s): joint7-end_effector touches box 0"
        )),
        "{finding}"
    );
}

/// The lowest capsule surface of the links a joint moves, and its link, by the control
/// points' heights (not by parry).
fn lowest_surface(q: &JointVector) -> (f64, String) {
    let arm = forward_kinematics(q);
    LINKS
        .iter()
        .enumerate()
        .skip(1)
        .map(|(i, link)| {
            let z = arm.points[link.from].z.min(arm.points[link.to].z);
            (z - PANDA_CAPSULE_RADII[i], link.name())
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap()
}

#[test]
fn a_trajectory_grazing_the_floor_is_reported_naming_the_lowest_link() {
    let samples = commands_through(&[START, VIA, GOAL]);
    let lowest = samples
        .iter()
        .map(|q| lowest_surface(q).0)
        .fold(f64::INFINITY, f64::min);
    // A floor 0.1 mm above the motion's lowest point: grazed, at one sample or a few.
    let height = lowest + 1e-4;
    let check = capsules(&Scene::default(), Some(height));
    let finding = check
        .check_samples(&samples)
        .expect_err("the floor is grazed");
    let Place::Sample { index, .. } = finding.place else {
        panic!("{finding}")
    };
    let (surface, link) = lowest_surface(&samples[index]);
    assert_eq!(
        finding.hit,
        Hit::Floor {
            volume: link,
            height
        },
        "{finding}"
    );
    assert!(
        (finding.distance - (surface - height)).abs() < 1e-12,
        "{finding}"
    );
    assert!(
        finding.distance <= 0.0 && finding.distance >= -1e-4,
        "{finding}"
    );
    // Just below the lowest point the floor is never touched.
    let below = capsules(&Scene::default(), Some(lowest - 1e-4));
    let minimums = below.check_samples(&samples).expect("free above the floor");
    let (floor, _) = minimums.floor.unwrap();
    assert!((floor.distance - 1e-4).abs() < 1e-9, "{floor:?}");
}

#[test]
fn a_trajectory_into_self_collision_is_reported_naming_both_links() {
    let samples = commands_through(&[START, SELF_COLLIDING]);
    let check = capsules(&Scene::default(), None);
    let finding = check
        .check_samples(&samples)
        .expect_err("the hand meets link 1");
    assert!(
        matches!(finding.hit, Hit::SelfCollision { .. }),
        "{finding}"
    );
    let last = check.measure(samples.last().unwrap());
    assert_eq!(
        last.itself.hit,
        Hit::SelfCollision {
            first: "link1",
            second: "hand"
        }
    );
    assert!(last.itself.distance < -0.06, "{last:?}");
    assert!(
        finding.to_string().contains("Franka's capsules of"),
        "{finding}"
    );
}

#[test]
#[should_panic(expected = "joint 1: velocity")]
fn a_trajectory_too_fast_for_the_panda_is_reported_naming_joint_and_velocity() {
    // Timed for limits 1.5 times the Panda's velocities, re-checked as the Panda.
    let plan = plan_through(&[START, GOAL], &panda_with("velocity", 1.5));
    let samples = commands(plan.trajectory.as_ref().unwrap());
    assert_within_robot_limits("too fast", &samples, &panda());
}

#[test]
fn a_segment_through_map1s_plate_between_two_free_samples_is_reported() {
    let pair = course_pair("map1-demo").unwrap();
    let scene = builtin_map("map1").unwrap().scene();
    let check = DenseCheck::new(
        World::new(&scene, None),
        Arm::capsules(LinkShape::Segments, 0.0),
        panda(),
    );
    let (above, below): (JointVector, JointVector) = (pair.start.into(), pair.goal.into());
    // Both ends are free: checked as samples alone, the motion passes.
    check
        .check_samples(&[above, below])
        .expect("both ends free");
    let finding = check
        .check_segments(&[above, below])
        .expect_err("the plate is in the way");
    let Place::Segment { index: 0, s } = finding.place else {
        panic!("{finding}")
    };
    assert!(s > 0.0 && s < 1.0, "{finding}");
    assert!(
        matches!(&finding.hit, Hit::Obstacle { index: 0, obstacle, .. } if obstacle == "box 0"),
        "{finding}"
    );
    assert!(
        finding
            .to_string()
            .starts_with("segment 0 (waypoint 0 to 1) at s = "),
        "{finding}"
    );
}

#[test]
fn the_wire_integration_gives_the_cores_commands() {
    let plan = plan_through(&[START, VIA, GOAL], &panda());
    let report = plan.trajectory.as_ref().unwrap();
    let trajectory = report.trajectory().unwrap();
    let samples = commands(report);
    let cores = trajectory.samples(PERIOD).count();
    assert!(
        (cores..=cores + 1).contains(&samples.len()),
        "{} and {cores}",
        samples.len()
    );
    for (k, q) in samples.iter().enumerate() {
        let core = trajectory.at(k as f64 * PERIOD).position;
        assert!((q - core).amax() < 1e-9, "command {k}: {q} and {core}");
    }
}

/// `count` random motions of up to 0.05 rad per joint inside the Panda's ranges: start,
/// motion, and the bound `radii` gives for it.
fn random_motions(radii: [f64; 7], count: usize) -> Vec<(JointVector, JointVector, f64)> {
    let limits = panda();
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    (0..count)
        .map(|_| {
            let q: JointVector =
                std::array::from_fn(|j| rng.random_range(limits.lower[j]..limits.upper[j])).into();
            let delta: JointVector = std::array::from_fn(|_| rng.random_range(-0.05..0.05)).into();
            let bound: f64 = (0..7).map(|j| delta[j].abs() * radii[j]).sum();
            (q, delta, bound)
        })
        .collect()
}

#[test]
fn no_mesh_vertex_moves_farther_than_the_meshes_sweep_bound() {
    let Ok(meshes) = installed_arm_meshes(Path::new(DEFAULT_ASSETS_DIR))
        .inspect_err(|error| eprintln!("skipped: {error}"))
    else {
        return;
    };
    let meshes = meshes.meshes();
    let arm = Arm::meshes(meshes, 0.0);
    for (q, delta, bound) in random_motions(arm.sweep_radii(), 300) {
        let a = forward_kinematics(&q).franka_frames();
        let b = forward_kinematics(&(q + delta)).franka_frames();
        for part in &meshes.parts {
            for v in &part.vertices {
                let moved = (a.to_base(part.link, v) - b.to_base(part.link, v)).norm();
                assert!(moved <= bound, "{}: {moved} > {bound} at {q}", part.name);
            }
        }
    }
}

#[test]
fn no_arm_point_moves_farther_than_the_sweep_bound() {
    let arm = Arm::capsules(LinkShape::Capsules, 0.0);
    for (q, delta, bound) in random_motions(arm.sweep_radii(), 2000) {
        let (a, b) = (forward_kinematics(&q), forward_kinematics(&(q + delta)));
        let moved = (0..a.points.len())
            .map(|p| (a.points[p] - b.points[p]).norm())
            .fold(0.0, f64::max);
        assert!(moved <= bound, "{moved} > {bound} at {q}");
        let (fa, fb) = (a.franka_frames(), b.franka_frames());
        for capsule in &panda_planner::core::collision::self_capsules::SELF_CAPSULES {
            for end in [capsule.a, capsule.b] {
                let moved =
                    (fa.to_base(capsule.link, &end) - fb.to_base(capsule.link, &end)).norm();
                assert!(moved <= bound, "{moved} > {bound} at {q}");
            }
        }
    }
}
