//! One straight joint-space segment under the envelope: the 1-D limits along it and its
//! rest-to-rest profile, the time law of every segment of a trajectory and the time the
//! shortcuts weigh a path by.
//!
//! # Behaviour
//! A segment moving the joints by `Δ` is run as `w + Δ s(t)` with `s` from 0 to 1. Joint `j`
//! moves `|Δ_j|` per unit of `s`, so the limits along it are the tightest `limit_j / |Δ_j|`
//! over the moving joints ([`limits_along`]): every joint stays within its own velocity,
//! acceleration and jerk limit and the joints arrive together. [`segment_profile`] is the
//! time-optimal [`JerkProfile::rest_to_rest`] under them, or [`JerkProfile::still`] for a
//! segment that does not move.
//!
//! # Cost
//! A pass over the seven joints and one profile (a square or cube root): far below one
//! collision query.

use super::envelope::MotionLimits;
use super::jerk_profile::{JerkProfile, Limits1};
use crate::robot::{DOF, JointVector};

/// The 1-D limits for a segment that moves the joints by `delta` per unit of path parameter.
pub fn limits_along(delta: &JointVector, limits: &MotionLimits) -> Limits1 {
    let tightest = |per_joint: &[f64; DOF]| {
        (0..DOF)
            .filter(|&j| delta[j] != 0.0)
            .map(|j| per_joint[j] / delta[j].abs())
            .fold(f64::INFINITY, f64::min)
    };
    Limits1 {
        velocity: tightest(&limits.velocity),
        acceleration: tightest(&limits.acceleration),
        jerk: tightest(&limits.jerk),
    }
}

/// The rest-to-rest profile, over the path parameter from 0 to 1, of the straight segment
/// that moves the joints by `delta` within `limits`.
pub fn segment_profile(delta: &JointVector, limits: &MotionLimits) -> JerkProfile {
    if *delta == JointVector::zeros() {
        JerkProfile::still()
    } else {
        JerkProfile::rest_to_rest(1.0, limits_along(delta, limits))
    }
}

/// How long (s) the straight segment from `from` to `to` takes from rest to rest within
/// `limits`.
pub fn segment_duration(from: &JointVector, to: &JointVector, limits: &MotionLimits) -> f64 {
    segment_profile(&(to - from), limits).duration()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::RobotProfile;

    #[test]
    fn the_slowest_joint_sets_the_time_and_a_still_segment_takes_none() {
        let limits = MotionLimits::streaming(&RobotProfile::panda().limits);
        let q = JointVector::zeros();
        let mut one_joint = q;
        one_joint[0] = 1.0;
        let mut two_joints = one_joint;
        two_joints[6] = 0.5;
        let alone = segment_duration(&q, &one_joint, &limits);
        // Joint 6 is faster than joint 0 and moves half as far: joint 0 still sets the time.
        assert_eq!(segment_duration(&q, &two_joints, &limits), alone);
        assert_eq!(
            alone,
            JerkProfile::rest_to_rest(
                1.0,
                Limits1 {
                    velocity: limits.velocity[0],
                    acceleration: limits.acceleration[0],
                    jerk: limits.jerk[0],
                }
            )
            .duration()
        );
        assert_eq!(segment_duration(&q, &q, &limits), 0.0);
    }
}
