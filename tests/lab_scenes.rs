//! Generated lab scenes (`core` `lab`) against the Panda's collision meshes: pick poses are
//! free for the meshes, have the hand next to an obstacle, and repeat for the same seed; the
//! named examples are such poses and `auto` solves them.
//! Skipped, saying so, when `scripts/dashboard-assets.sh` has not installed the meshes under
//! `web/dist/robot/`.

use panda_planner::core::collision::arm_meshes::ArmMeshes;
use panda_planner::core::collision::{LinkModel, Obstacles, self_clearance};
use panda_planner::core::lab::{HAND_NEAR, LAB_EXAMPLES, PickPoses, SceneKind};
use panda_planner::core::planner::apf::ApfParams;
use panda_planner::core::planner::rrt::RrtParams;
use panda_planner::core::planner::{Planner, PlannerChoice, PlanningProblem, Status, Termination};
use panda_planner::core::robot::{JointVector, RobotProfile, forward_kinematics};
use panda_planner::robot_meshes::{installed_mesh_dir, load_arm_meshes};
use std::path::Path;
use std::time::Duration;

fn arm_meshes() -> Option<ArmMeshes> {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("web/dist");
    let Some(dir) = installed_mesh_dir(&assets) else {
        eprintln!("skipped: no meshes under {assets:?}; run `bash scripts/dashboard-assets.sh`");
        return None;
    };
    Some(load_arm_meshes(&dir).unwrap())
}

#[test]
fn pick_poses_are_free_for_the_meshes_with_the_hand_next_to_an_obstacle() {
    let Some(meshes) = arm_meshes() else { return };
    let limits = RobotProfile::panda().limits;
    for kind in SceneKind::ALL {
        for seed in 0..3 {
            let scene = kind.generate(seed);
            let obstacles = Obstacles::new(&scene);
            let mut poses = PickPoses::new(&scene, &meshes, &limits, seed);
            for _ in 0..2 {
                let q = poses
                    .next(200_000)
                    .unwrap_or_else(|| panic!("{} {seed}: no pick pose", kind.name()));
                for j in 0..7 {
                    assert!((limits.lower[j]..=limits.upper[j]).contains(&q[j]));
                }
                let frames = forward_kinematics(&q).franka_frames();
                let arm = meshes.clearance(&frames, &obstacles).unwrap();
                assert!(arm.distance > 0.0, "{} {seed}: {arm:?}", kind.name());
                let hand_near = meshes.parts.iter().enumerate().any(|(i, part)| {
                    part.link >= 7
                        && meshes
                            .part_clearance(&frames, &obstacles, &[i])
                            .is_some_and(|c| c.distance < HAND_NEAR)
                });
                assert!(hand_near, "{} {seed}: hand not near", kind.name());
                assert!(self_clearance(&q, 0.0).distance > 0.0);
            }
            println!(
                "{} {seed}: {} draws for 2 pick poses",
                kind.name(),
                poses.draws()
            );
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_pick_poses() {
    let Some(meshes) = arm_meshes() else { return };
    let limits = RobotProfile::panda().limits;
    let scene = SceneKind::Shelf.generate(4);
    let draw = |seed| PickPoses::new(&scene, &meshes, &limits, seed).next(200_000);
    assert_eq!(draw(9), draw(9));
    assert_ne!(draw(9), draw(10));
}

#[test]
fn a_scene_without_obstacles_has_no_pick_poses() {
    let Some(meshes) = arm_meshes() else { return };
    let limits = RobotProfile::panda().limits;
    let empty = panda_planner::core::scene::Scene::default();
    let mut poses = PickPoses::new(&empty, &meshes, &limits, 1);
    assert_eq!(poses.next(1000), None);
    assert_eq!(poses.draws(), 0);
}

#[test]
fn each_example_start_and_goal_are_its_scenes_first_pick_poses_and_free_for_the_meshes() {
    let Some(meshes) = arm_meshes() else { return };
    let profile = RobotProfile::panda();
    for example in LAB_EXAMPLES {
        let scene = example.scene();
        let mut poses = PickPoses::new(&scene, &meshes, &profile.limits, example.seed);
        let drawn = [poses.next(1_000_000), poses.next(1_000_000)].map(|q| {
            let q = q.unwrap_or_else(|| panic!("{}: no pick pose", example.name));
            <[f64; 7]>::from(q)
        });
        assert_eq!(
            [example.start, example.goal],
            drawn,
            "{}: start and goal are not the scene's first pick poses",
            example.name
        );
        let obstacles = Obstacles::new(&scene);
        for q in [example.start, example.goal] {
            let frames = forward_kinematics(&JointVector::from(q)).franka_frames();
            let clearance = meshes.clearance(&frames, &obstacles).unwrap();
            assert!(clearance.distance > 0.0, "{}: {clearance:?}", example.name);
        }
        PlanningProblem::new(
            profile.clone(),
            scene,
            LinkModel::CAPSULES,
            JointVector::from(example.start),
            JointVector::from(example.goal),
        )
        .unwrap_or_else(|e| panic!("{}: the capsule model refuses: {e}", example.name));
    }
}

#[test]
fn each_example_is_solved_by_auto() {
    let profile = RobotProfile::panda();
    for example in LAB_EXAMPLES {
        let problem = PlanningProblem::new(
            profile.clone(),
            example.scene(),
            LinkModel::CAPSULES,
            JointVector::from(example.start),
            JointVector::from(example.goal),
        )
        .unwrap();
        let planner = Planner::new(
            PlannerChoice::Auto,
            ApfParams::default(),
            RrtParams::default(),
        )
        .unwrap();
        let outcome = planner.solve(
            &problem,
            0,
            &Termination::with_timeout(Duration::from_secs(20)),
        );
        assert_eq!(outcome.status, Status::Reached, "{}", example.name);
    }
}
