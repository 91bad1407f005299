//! The envelope a 1 kHz command stream may use: the robot's velocity, acceleration and jerk
//! limits with the margins Franka's own client keeps below them, scaled by the caller's
//! velocity and acceleration factors as MoveIt's `max_velocity_scaling_factor` and
//! `max_acceleration_scaling_factor` do.
//!
//! # Why the margins
//! The robot differentiates the commanded positions and refuses any step that exceeds a limit.
//! libfranka's rate limiter (`rate_limiting.h`, mirrored by `franka::rate_limiting::fer`)
//! stays [`LIMIT_EPS`] below every limit, and keeps the velocity a further three cycles of
//! full acceleration below its limit because the robot extrapolates a lost command with
//! constant acceleration ([`PACKETS_LOST_TOLERANCE`]). The time law uses the same envelope.

use crate::robot::{DOF, JointLimits};

/// The robot's control period, s.
pub const CONTROL_PERIOD: f64 = 0.001;

/// How far below each limit the time law stays (libfranka's `kLimitEps`).
pub const LIMIT_EPS: f64 = 1e-3;

/// Lost commands the velocity headroom covers (libfranka's `kTolNumberPacketsLost` for the
/// Panda).
pub const PACKETS_LOST_TOLERANCE: f64 = 3.0;

/// Per-joint velocity (rad/s), acceleration (rad/s²) and jerk (rad/s³) limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotionLimits {
    pub velocity: [f64; DOF],
    pub acceleration: [f64; DOF],
    pub jerk: [f64; DOF],
}

impl MotionLimits {
    /// The envelope a command stream may use on a robot with `limits`: each limit less the
    /// margins of the module doc.
    pub fn streaming(limits: &JointLimits) -> Self {
        MotionLimits {
            velocity: std::array::from_fn(|j| {
                limits.velocity[j]
                    - LIMIT_EPS
                    - PACKETS_LOST_TOLERANCE * CONTROL_PERIOD * limits.acceleration[j]
            }),
            acceleration: limits.acceleration.map(|a| a - LIMIT_EPS),
            jerk: limits.jerk.map(|j| j - LIMIT_EPS),
        }
    }

    /// These limits with velocity scaled by `scaling.velocity` and acceleration and jerk by
    /// `scaling.acceleration`.
    pub fn scaled(&self, scaling: Scaling) -> Self {
        MotionLimits {
            velocity: self.velocity.map(|v| v * scaling.velocity),
            acceleration: self.acceleration.map(|a| a * scaling.acceleration),
            jerk: self.jerk.map(|j| j * scaling.acceleration),
        }
    }
}

/// Velocity and acceleration scaling factors, each in (0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scaling {
    /// Fraction of the velocity limits used.
    pub velocity: f64,
    /// Fraction of the acceleration and jerk limits used.
    pub acceleration: f64,
}

impl Default for Scaling {
    fn default() -> Self {
        Scaling {
            velocity: 1.0,
            acceleration: 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::RobotProfile;

    #[test]
    fn the_streaming_envelope_is_libfrankas_for_the_panda() {
        let limits = MotionLimits::streaming(&RobotProfile::panda().limits);
        // franka::rate_limiting::fer::MAX_JOINT_VELOCITY[0] = 2.175 - 1e-3 - 3e-3 * 15.
        assert!((limits.velocity[0] - 2.129).abs() < 1e-12);
        assert!((limits.velocity[6] - 2.549).abs() < 1e-12);
        assert!((limits.acceleration[1] - 7.499).abs() < 1e-12);
        assert!((limits.jerk[1] - 3749.999).abs() < 1e-9);
    }

    #[test]
    fn scaling_scales_velocity_and_acceleration_with_jerk() {
        let base = MotionLimits::streaming(&RobotProfile::panda().limits);
        let scaled = base.scaled(Scaling {
            velocity: 0.5,
            acceleration: 0.25,
        });
        assert_eq!(scaled.velocity[2], base.velocity[2] * 0.5);
        assert_eq!(scaled.acceleration[2], base.acceleration[2] * 0.25);
        assert_eq!(scaled.jerk[2], base.jerk[2] * 0.25);
    }
}
