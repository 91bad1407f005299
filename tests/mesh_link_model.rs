//! The `meshes` link model (the Panda's collision meshes as exact convex solids) wherever a
//! link model is used: start and goal validation in both directions against the capsules
//! (a pose capsules accept whose hull touches a box, a pick pose capsules refuse that the
//! meshes leave free), motion checks that cannot step over a thin plate, the per-joint
//! sweep bound of every mesh point, the floor at the lowest hull vertex and the margin.
//! Skipped, saying so, when `scripts/dashboard-assets.sh` has not installed the meshes.

use nalgebra::{UnitQuaternion, Vector3};
use panda_planner::config::DEFAULT_ASSETS_DIR;
use panda_planner::core::collision::arm_meshes::{ArmMeshes, LoadedMeshes};
use panda_planner::core::collision::{ArmPart, LinkModel, Obstacles, arm_clearance};
use panda_planner::core::lab::pick_poses::PickPoses;
use panda_planner::core::lab::scenes::SceneKind;
use panda_planner::core::planner::{
    CONTACT_MARGIN, Hazard, PlanningProblem, ProblemError, ValidityChecker,
};
use panda_planner::core::robot::{DOF, JointVector, RobotProfile, forward_kinematics};
use panda_planner::core::scene::{BoxObstacle, Floor, Obstacle, OrientedBox, Scene, pose};
use panda_planner::robot_meshes::installed_arm_meshes;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::Path;

const READY: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

fn meshes() -> Option<LoadedMeshes> {
    installed_arm_meshes(Path::new(DEFAULT_ASSETS_DIR))
        .inspect_err(|error| eprintln!("skipped: {error}"))
        .ok()
}

fn model(meshes: LoadedMeshes, margin: f64) -> LinkModel {
    LinkModel::with_meshes(meshes, margin).unwrap()
}

fn cube(centre: &Vector3<f64>, half: f64) -> Scene {
    let (lo, hi) = (centre.add_scalar(-half), centre.add_scalar(half));
    Scene::new(vec![
        BoxObstacle::from_bounds([lo.x, lo.y, lo.z, hi.x, hi.y, hi.z]).unwrap(),
    ])
}

fn problem(scene: &Scene, model: LinkModel, start: JointVector) -> Result<(), ProblemError> {
    let goal = JointVector::from(READY);
    PlanningProblem::new(RobotProfile::panda(), scene.clone(), model, start, goal).map(|_| ())
}

/// Every mesh vertex of `meshes` at `q` in the base frame, with its part's index.
fn vertices(meshes: &ArmMeshes, q: &JointVector) -> Vec<(usize, Vector3<f64>)> {
    let frames = forward_kinematics(q).franka_frames();
    let mut all = Vec::new();
    for (index, part) in meshes.parts.iter().enumerate() {
        all.extend(
            part.vertices
                .iter()
                .map(|v| (index, part.to_base(&frames, v))),
        );
    }
    all
}

#[test]
fn the_meshes_refuse_a_start_whose_hull_touches_a_box_the_capsules_leave_free() {
    let Some(loaded) = meshes() else { return };
    let start = JointVector::from([0.3, -0.4, 0.2, -2.0, 0.1, 1.9, 0.6]);
    // A 1 cm cube on a mesh vertex touches that mesh; find one the capsules do not reach
    // (they leave about half the mesh surface outside, bulges of the housings most).
    let (part, scene) = vertices(loaded.meshes(), &start)
        .into_iter()
        .map(|(part, v)| (part, cube(&v, 0.005)))
        .find(|(_, scene)| {
            let free = |model| {
                arm_clearance(&forward_kinematics(&start), &Obstacles::new(scene), model)
                    .is_some_and(|c| c.distance > 0.01)
            };
            free(LinkModel::CAPSULES) && !free(model(loaded, 0.0))
        })
        .expect("a mesh vertex outside the capsules");
    problem(&scene, LinkModel::CAPSULES, start).expect("the capsules leave it free");
    let refused = problem(&scene, model(loaded, 0.0), start).unwrap_err();
    let ProblemError::InCollision {
        field,
        obstacle,
        link,
    } = &refused
    else {
        panic!("{refused}");
    };
    assert_eq!((*field, obstacle.as_str()), ("start", "box 0"), "{refused}");
    // The part named touches the cube: the cube sits on one of its own vertices or on
    // another part's surface equally near.
    let frames = forward_kinematics(&start).franka_frames();
    let touching = (0..loaded.meshes().parts.len())
        .filter(|&i| {
            loaded
                .meshes()
                .part_clearance(&frames, &Obstacles::new(&scene), &[i])
                .is_some_and(|c| c.distance <= 0.0)
        })
        .map(|i| ArmPart::Mesh(i).name())
        .collect::<Vec<_>>();
    assert!(
        touching.contains(link),
        "{link} not in {touching:?} (cube on part {part})"
    );
}

#[test]
fn the_meshes_accept_pick_poses_the_capsules_refuse() {
    let Some(loaded) = meshes() else { return };
    let limits = RobotProfile::panda().limits;
    let scene = SceneKind::Shelf.generate(2);
    let mut poses = PickPoses::new(&scene, loaded.meshes(), &limits, 2);
    let refused_by_capsules = (0..40)
        .map_while(|_| poses.next(200_000))
        .find(|q| problem(&scene, LinkModel::CAPSULES, *q).is_err())
        .expect("a pick pose the capsules refuse among 40");
    let capsules = problem(&scene, LinkModel::CAPSULES, refused_by_capsules).unwrap_err();
    assert!(
        matches!(capsules, ProblemError::InCollision { field: "start", .. }),
        "{capsules}"
    );
    problem(&scene, model(loaded, 0.0), refused_by_capsules).expect("free for the meshes");
}

#[test]
fn no_mesh_point_moves_farther_than_the_sweep_bound_a_motion_check_steps_by() {
    let Some(loaded) = meshes() else { return };
    let checker = ValidityChecker::new(&Scene::default(), model(loaded, 0.0));
    let limits = RobotProfile::panda().limits;
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut tightest: f64 = 0.0;
    for _ in 0..200 {
        let from = JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]));
        let delta = JointVector::from_fn(|_, _| rng.random_range(-0.2..=0.2));
        let to = from + delta;
        let bound = checker.sweep(&delta);
        let moved = vertices(loaded.meshes(), &from)
            .into_iter()
            .zip(vertices(loaded.meshes(), &to))
            .map(|((_, a), (_, b))| (b - a).norm())
            .fold(0.0, f64::max);
        assert!(moved <= bound, "{moved} > {bound} from {from} by {delta}");
        tightest = tightest.max(moved / bound);
    }
    // The bound is not vacuous: some motion comes near it.
    assert!(tightest > 0.3, "largest displacement / bound {tightest}");
    // Joint 7 turns the hand and fingers: its bound covers the fingertips.
    let single = JointVector::from_fn(|j, _| if j == DOF - 1 { 1.0 } else { 0.0 });
    assert!(checker.sweep(&single) > 0.1);
}

/// Turning joint 1 from −0.8 to 0.8 rad at the ready pose sweeps the hand through a 1 mm
/// plate standing where the hand is at 0: the meshes' motion check stops on it, naming the
/// plate and a mesh part, though start and goal are both free.
#[test]
fn a_motion_through_a_thin_plate_is_blocked_for_the_meshes() {
    let Some(loaded) = meshes() else { return };
    let (_, hand) = forward_kinematics(&JointVector::from(READY)).end_effector();
    let tilt = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 20f64.to_radians()).into_inner();
    let at = pose(hand.into(), [tilt.i, tilt.j, tilt.k, tilt.w]).unwrap();
    let plate = Obstacle::OrientedBox(OrientedBox::new([0.1, 0.001, 0.1], at).unwrap());
    let scene = Scene::objects(vec![(Some("plate".to_string()), plate)]);
    let checker = ValidityChecker::new(&scene, model(loaded, 0.0));
    let turned = |q1: f64| {
        let mut q = JointVector::from(READY);
        q[0] = q1;
        q
    };
    let start = checker.check_state(&turned(-0.8));
    assert!(start.is_free(), "the start is free: {:?}", start.contact());
    assert!(checker.check_state(&turned(0.8)).is_free());
    let blocked = checker
        .check_motion(&start, &turned(0.8))
        .expect_err("the plate is in the way");
    let Hazard::Box(contact) = blocked.contact else {
        panic!("{:?}", blocked.contact);
    };
    assert!(matches!(contact.part, ArmPart::Mesh(_)), "{contact:?}");
    assert_eq!(
        checker.obstacles().label(contact.obstacle),
        "object \"plate\""
    );
    // Conservative advancement stops at the plate's face, within the contact margin.
    assert!(
        checker.check_state(&blocked.q).distance() <= CONTACT_MARGIN,
        "{}",
        blocked.q
    );
    assert!(
        blocked.q[0] > -0.8 && blocked.q[0] < 0.0,
        "before the plate: {}",
        blocked.q
    );
}

#[test]
fn the_floor_meets_the_lowest_hull_vertex_and_the_margin_is_the_distance_kept() {
    let Some(loaded) = meshes() else { return };
    let lowest_at = |q: &JointVector| {
        vertices(loaded.meshes(), q)
            .into_iter()
            .filter(|(part, _)| loaded.meshes().parts[*part].link >= 2)
            .map(|(part, v)| (v.z, part))
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap()
    };
    // A configuration reaching down to 2–12 cm above the base plane, where a floor may be.
    let limits = RobotProfile::panda().limits;
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let (q, lowest) = std::iter::repeat_with(|| {
        JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]))
    })
    .map(|q| (q, lowest_at(&q)))
    .find(|(_, lowest)| (0.02..0.12).contains(&lowest.0))
    .unwrap();
    let floor_at = |height: f64, margin: f64| {
        let scene = Scene::default().with_floor(Some(Floor::new(height).unwrap()));
        ValidityChecker::new(&scene, model(loaded, margin))
            .check_state(&q)
            .floor
            .unwrap()
    };
    let below = floor_at(lowest.0 - 0.002, 0.0);
    assert!((below.distance - 0.002).abs() < 1e-9, "{below:?}");
    assert_eq!(below.part, ArmPart::Mesh(lowest.1));
    assert!(floor_at(lowest.0 + 0.002, 0.0).distance < 0.0);
    // A margin of 3 mm refuses the floor 2 mm below the meshes.
    assert!(floor_at(lowest.0 - 0.002, 0.003).distance < 0.0);
    // The margin is subtracted from the exact mesh distance to a box as well.
    let near = cube(&Vector3::new(0.6, 0.0, 0.6), 0.05);
    let clearance = |margin| {
        ValidityChecker::new(&near, model(loaded, margin))
            .check_state(&JointVector::from(READY))
            .clearance
            .unwrap()
    };
    let (bare, padded) = (clearance(0.0), clearance(0.02));
    assert!((bare.distance - padded.distance - 0.02).abs() < 1e-12);
    assert_eq!(bare.part, padded.part);
}
