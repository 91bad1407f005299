//! The Panda's collision meshes as the reference solid (`core` `collision::arm_meshes`):
//! they load from example-robot-data's STL files, sit where the arm is, and answer contact
//! and clearance. Skipped, saying so, when `scripts/dashboard-assets.sh` has not installed
//! the meshes under `web/dist/robot/`.

use nalgebra::Vector3;
use panda_planner::core::collision::Obstacles;
use panda_planner::core::collision::arm_meshes::{ArmMeshes, FINGER_TRAVEL};
use panda_planner::core::collision::stl::parse_stl;
use panda_planner::core::robot::link_frames::FRANKA_LINK_NAMES;
use panda_planner::core::robot::{JointVector, forward_kinematics};
use panda_planner::core::scene::{BoxObstacle, Scene};
use std::path::PathBuf;

fn arm_meshes() -> Option<ArmMeshes> {
    let robot = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("web/dist/robot");
    let Some(version) = std::fs::read_dir(&robot)
        .ok()
        .and_then(|d| d.flatten().map(|e| e.path()).max())
    else {
        eprintln!(
            "skipped: no meshes under {}; run `bash scripts/dashboard-assets.sh`",
            robot.display()
        );
        return None;
    };
    let dir = version.join("robots/panda_description/meshes/collision");
    let meshes = std::array::from_fn(|link| {
        let bytes = std::fs::read(dir.join(format!("{}.stl", FRANKA_LINK_NAMES[link]))).unwrap();
        parse_stl(&bytes).unwrap()
    });
    Some(ArmMeshes::new(&meshes, FINGER_TRAVEL).unwrap())
}

fn cube(centre: Vector3<f64>, half: f64) -> Scene {
    let b = BoxObstacle::from_bounds([
        centre.x - half,
        centre.y - half,
        centre.z - half,
        centre.x + half,
        centre.y + half,
        centre.z + half,
    ])
    .unwrap();
    Scene::new(vec![b])
}

#[test]
fn a_box_between_the_open_fingers_is_free_one_on_a_fingertip_touches_it_and_one_aside_is_far() {
    let Some(meshes) = arm_meshes() else { return };
    let q = JointVector::from_column_slice(&[0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
    let arm = forward_kinematics(&q);
    let frames = arm.franka_frames();
    let (_, tcp) = arm.end_effector();
    // Between the open fingers' tips (4 cm out each): a 1 cm cube touches nothing.
    let between = meshes
        .clearance(&frames, &Obstacles::new(&cube(tcp, 0.005)))
        .unwrap();
    assert!(between.distance > 0.01, "{between:?}");
    // The same cube on the left finger's rubber tip touches it, and that part is named.
    let tip = meshes
        .parts
        .iter()
        .position(|p| p.name == "leftfinger3")
        .unwrap();
    let part = &meshes.parts[tip];
    let centre = part.vertices.iter().sum::<Vector3<f64>>() / part.vertices.len() as f64;
    let on_tip = part.to_base(&frames, &centre);
    let touched = meshes
        .clearance(&frames, &Obstacles::new(&cube(on_tip, 0.005)))
        .unwrap();
    assert!(
        touched.distance <= 0.0 && touched.part == tip,
        "{touched:?}"
    );
    // 30 cm to the side of the hand: free, by about 30 cm less the hand's half width.
    let aside = tcp + frames.rotations[8].column(1) * 0.3;
    let free = meshes
        .clearance(&frames, &Obstacles::new(&cube(aside, 0.01)))
        .unwrap();
    assert!((0.15..0.3).contains(&free.distance), "{free:?}");
}

#[test]
fn a_box_inside_a_link_is_contact() {
    let Some(meshes) = arm_meshes() else { return };
    let arm = forward_kinematics(&JointVector::zeros());
    let frames = arm.franka_frames();
    // A 2 cm cube inside link 4's housing around the elbow joint (joint 4's origin).
    let inside = meshes
        .clearance(&frames, &Obstacles::new(&cube(frames.origins[4], 0.01)))
        .unwrap();
    assert!(inside.distance <= 0.0, "{inside:?}");
}
