//! The Panda model against the course's worked examples (notes §2c, §2d) and a
//! finite-difference check of every control point's Jacobian.

use nalgebra::{Matrix3, Vector3};
use panda_planner::core::robot::{
    CONTROL_POINT_COUNT, DOF, HANDOUT_POSE, JointVector, RobotProfile, forward_kinematics,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn assert_points(q: [f64; 7], expected: &[(usize, [f64; 3])], tolerance: f64) {
    let arm = forward_kinematics(&JointVector::from(q));
    for &(point, xyz) in expected {
        let error = (arm.points[point] - Vector3::from(xyz)).norm();
        assert!(
            error < tolerance,
            "q = {q:?}, point {point}: got {:?}, expected {xyz:?} (error {error:.2e} m)",
            arm.points[point]
        );
    }
}

#[test]
fn handout_pose_matches_notes_2c_and_2d() {
    assert_points(
        HANDOUT_POSE,
        &[
            (0, [0.0, 0.0, 0.141]),
            (1, [0.0, 0.0, 0.333]),
            (2, [0.0, 0.0, 0.528]),
            (3, [0.0825, 0.0, 0.649]),
            (4, [0.2075, 0.0, 0.7315]),
            (5, [0.4665, 0.015, 0.7315]),
            (6, [0.5545, 0.0, 0.6805]),
            (7, [0.5545, -0.1, 0.6265]),
            (8, [0.5545, 0.1, 0.6265]),
            (9, [0.5545, 0.0, 0.5215]),
        ],
        1e-4,
    );
    let (rotation, position) = forward_kinematics(&JointVector::from(HANDOUT_POSE)).end_effector();
    let expected = Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
    assert!((rotation - expected).norm() < 1e-9, "{rotation}");
    assert!((position - Vector3::new(0.5545, 0.0, 0.5215)).norm() < 1e-4);
}

#[test]
fn zero_configuration_matches_notes_2c_and_2d() {
    assert_points(
        [0.0; 7],
        &[
            (3, [0.0825, 0.0, 0.649]),
            (4, [0.0, 0.0, 0.774]),
            (5, [0.0, 0.015, 1.033]),
            (6, [0.088, 0.0, 0.982]),
            (7, [0.1587, -0.0707, 0.928]),
            (8, [0.0173, 0.0707, 0.928]),
            (9, [0.088, 0.0, 0.823]),
        ],
        1e-4,
    );
    let (rotation, _) = forward_kinematics(&JointVector::zeros()).end_effector();
    let h = std::f64::consts::FRAC_1_SQRT_2;
    let expected = Matrix3::new(h, h, 0.0, h, -h, 0.0, 0.0, 0.0, -1.0);
    assert!((rotation - expected).norm() < 1e-4, "{rotation}");
}

#[test]
fn lab4_demo_start_matches_notes_2c() {
    assert_points(
        [0.0, -1.0, 0.0, -2.0, 0.0, 1.57, 0.0],
        &[
            (2, [-0.16409, 0.0, 0.43836]),
            (3, [-0.22133, 0.0, 0.57316]),
            (4, [-0.16072, 0.0, 0.71012]),
            (5, [0.05722, 0.015, 0.85005]),
            (6, [0.15883, 0.0, 0.85461]),
            (9, [0.24463, 0.0, 0.72074]),
        ],
        1e-4,
    );
}

#[test]
fn simulator_neutral_end_effector_matches_notes_2c() {
    let neutral = [
        -0.01779206,
        -0.76012354,
        0.01978261,
        -2.34205014,
        0.02984053,
        1.54119353,
        0.75344866,
    ];
    assert_points(neutral, &[(9, [0.3064, 0.0073, 0.4836])], 1e-4);
}

#[test]
fn end_effector_jacobian_at_the_handout_pose_matches_notes_2c() {
    let jac = forward_kinematics(&JointVector::from(HANDOUT_POSE)).end_effector_jacobian();
    #[rustfmt::skip]
    let expected = [
        [0.0, 0.1885, 0.0, 0.1275, 0.0, 0.21, 0.0],
        [0.5545, 0.0, 0.5545, 0.0, 0.21, 0.0, 0.0],
        [0.0, -0.5545, 0.0, 0.472, 0.0, 0.088, 0.0],
        [0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, -1.0, 0.0, -1.0, 0.0],
        [1.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0],
    ];
    for (r, row) in expected.iter().enumerate() {
        for (c, &value) in row.iter().enumerate() {
            assert!(
                (jac[(r, c)] - value).abs() < 1e-4,
                "J[{r}][{c}] = {}, expected {value}",
                jac[(r, c)]
            );
        }
    }
}

fn random_configuration(rng: &mut ChaCha8Rng) -> JointVector {
    let limits = RobotProfile::panda().limits;
    JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]))
}

#[test]
fn every_point_jacobian_matches_central_differences_at_random_configurations() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let h = 1e-6;
    for _ in 0..200 {
        let q = random_configuration(&mut rng);
        let arm = forward_kinematics(&q);
        for point in 0..CONTROL_POINT_COUNT {
            let jac = arm.jacobian(point);
            for j in 0..DOF {
                let mut plus = q;
                let mut minus = q;
                plus[j] += h;
                minus[j] -= h;
                let numeric = (forward_kinematics(&plus).points[point]
                    - forward_kinematics(&minus).points[point])
                    / (2.0 * h);
                let error = (jac.column(j) - numeric).norm();
                assert!(
                    error < 1e-7,
                    "point {point}, joint {j}, q = {q:?}: error {error:.2e}"
                );
            }
        }
    }
}

#[test]
fn joint_7_moves_only_the_hand_points() {
    let mut q = JointVector::from(HANDOUT_POSE);
    let before = forward_kinematics(&q).points;
    q[6] += 0.5;
    let after = forward_kinematics(&q).points;
    for point in 0..CONTROL_POINT_COUNT {
        let moved = (after[point] - before[point]).norm() > 1e-9;
        assert_eq!(moved, point == 7 || point == 8, "point {point}");
    }
}

#[test]
fn jacobian_transpose_product_equals_the_sum_over_points() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..50 {
        let arm = forward_kinematics(&random_configuration(&mut rng));
        let forces: [Vector3<f64>; CONTROL_POINT_COUNT] = std::array::from_fn(|_| {
            Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
        });
        let direct: JointVector = (0..CONTROL_POINT_COUNT)
            .map(|p| arm.jacobian(p).transpose() * forces[p])
            .sum();
        assert!((arm.jacobian_transpose_times(&forces) - direct).norm() < 1e-12);
    }
}
