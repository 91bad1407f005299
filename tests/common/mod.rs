//! Helpers shared by the trajectory and client tests: the robot's backward-difference check and
//! the dense re-check of paths and trajectories ([`dense_check`]), written independently of the
//! code under test, and plans made from hand-picked waypoints.

pub mod dense_check;
pub mod detours;
pub mod panda_stream;
pub mod process;
pub mod service;

use panda_planner::api::PlanStatus;
use panda_planner::api::trajectory::TrajectoryReport;
use panda_planner::core::robot::{DOF, JointLimits, JointVector, RobotProfile};
use panda_planner::core::time_law::MotionLimits;
use panda_planner::core::trajectory::Trajectory;
use panda_planner_client::plan::ReceivedPlan;

/// Checks what the robot checks on a 1 kHz command stream, which holds the first command
/// before it and the last after it: positions within range, and backward-difference
/// velocity, acceleration and jerk within the limits.
pub fn assert_within_robot_limits(label: &str, positions: &[JointVector], limits: &JointLimits) {
    let dt = 0.001;
    let (first, last) = (positions[0], positions[positions.len() - 1]);
    let stream: Vec<JointVector> = [first; 3]
        .into_iter()
        .chain(positions.iter().copied())
        .chain([last; 3])
        .collect();
    let v = |i: usize| (stream[i] - stream[i - 1]) / dt;
    let a = |i: usize| (v(i) - v(i - 1)) / dt;
    for (k, q) in stream.iter().enumerate().skip(3) {
        let (velocity, acceleration, jerk) = (v(k), a(k), (a(k) - a(k - 1)) / dt);
        for j in 0..DOF {
            let at = format!("{label}: command {k}, joint {}", j + 1);
            assert!(
                q[j] >= limits.lower[j] && q[j] <= limits.upper[j],
                "{at}: position {}",
                q[j]
            );
            assert!(
                velocity[j].abs() <= limits.velocity[j],
                "{at}: velocity {}",
                velocity[j]
            );
            assert!(
                acceleration[j].abs() <= limits.acceleration[j],
                "{at}: acceleration {}",
                acceleration[j]
            );
            assert!(jerk[j].abs() <= limits.jerk[j], "{at}: jerk {}", jerk[j]);
        }
    }
}

/// Distance from `q` to the nearest point of the polyline through `waypoints`.
pub fn distance_to_polyline(q: &JointVector, waypoints: &[JointVector]) -> f64 {
    if waypoints.len() == 1 {
        return (q - waypoints[0]).norm();
    }
    waypoints
        .windows(2)
        .map(|w| {
            let d = w[1] - w[0];
            let s = ((q - w[0]).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
            (q - (w[0] + d * s)).norm()
        })
        .fold(f64::INFINITY, f64::min)
}

/// A configuration inside the Panda's limits in which the hand is inside Franka's
/// self-collision capsule of link 1 (by 6 cm even without the margin).
pub const SELF_COLLIDING: [f64; 7] = [-0.083, -1.557, 2.457, -2.755, 1.098, 1.039, 1.764];

/// Three configurations inside the joint ranges: two segments that are not collinear.
pub const START: [f64; 7] = [-0.5, 0.2, 0.3, -2.0, 0.1, 1.8, 0.5];
pub const VIA: [f64; 7] = [0.4, -0.3, 0.1, -1.6, 0.4, 2.2, -0.2];
pub const GOAL: [f64; 7] = [0.9, 0.3, -0.4, -2.2, -0.2, 1.6, 0.9];

/// A reached plan response for the straight segments through `waypoints`, timed under
/// `limits` (the Panda's, or deliberately wrong ones), as the service answers it by default
/// (waypoints and segments, no samples).
pub fn plan_through(waypoints: &[[f64; 7]], limits: &JointLimits) -> ReceivedPlan {
    let path: Vec<JointVector> = waypoints.iter().map(|&w| w.into()).collect();
    let trajectory = Trajectory::new(&path, &MotionLimits::streaming(limits));
    ReceivedPlan {
        status: PlanStatus::Reached,
        message: "made by the test".into(),
        trajectory: Some(TrajectoryReport::new(&trajectory, None)),
        trajectory_error: None,
        robot: None,
    }
}

/// The Panda's limits with every limit of one kind multiplied by `factor`.
pub fn panda_with(kind: &str, factor: f64) -> JointLimits {
    let mut limits = RobotProfile::panda().limits;
    let values = match kind {
        "velocity" => &mut limits.velocity,
        "acceleration" => &mut limits.acceleration,
        "jerk" => &mut limits.jerk,
        other => panic!("no limit {other}"),
    };
    values.iter_mut().for_each(|v| *v *= factor);
    limits
}
