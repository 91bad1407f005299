//! The limits a trajectory is timed under: the robot's velocity, acceleration and jerk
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
use thiserror::Error;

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

/// The shortest sample period accepted, s.
pub const MIN_SAMPLE_PERIOD: f64 = 0.0001;
/// The longest sample period accepted, s.
pub const MAX_SAMPLE_PERIOD: f64 = 1.0;

/// How a caller wants a trajectory timed and sampled (by default: full limits, no samples).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrajectoryOptions {
    pub scaling: Scaling,
    /// Time between the samples the caller wants, s; `None` for none (the trajectory is
    /// defined by its waypoints and segment profiles alone).
    pub sample_period: Option<f64>,
}

/// A trajectory option outside its range: the field as the wire names it, its value, and
/// the rule.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{field} = {value}: {rule}")]
pub struct OptionError {
    pub field: &'static str,
    pub value: f64,
    pub rule: &'static str,
}

impl TrajectoryOptions {
    /// Checks every option against its range.
    pub fn validate(&self) -> Result<(), OptionError> {
        scaling_factor("max_velocity_scaling_factor", self.scaling.velocity)?;
        scaling_factor("max_acceleration_scaling_factor", self.scaling.acceleration)?;
        if let Some(period) = self.sample_period
            && !(MIN_SAMPLE_PERIOD..=MAX_SAMPLE_PERIOD).contains(&period)
        {
            return Err(OptionError {
                field: "sample_period",
                value: period,
                rule: "must be between 0.0001 and 1 (seconds)",
            });
        }
        Ok(())
    }
}

fn scaling_factor(field: &'static str, value: f64) -> Result<(), OptionError> {
    if value > 0.0 && value <= 1.0 {
        Ok(())
    } else {
        Err(OptionError {
            field,
            value,
            rule: "must be > 0 and <= 1",
        })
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

    #[test]
    fn options_out_of_range_name_the_field_and_rule() {
        let base = TrajectoryOptions::default();
        base.validate().unwrap();
        let with = |velocity, acceleration, sample_period| TrajectoryOptions {
            scaling: Scaling {
                velocity,
                acceleration,
            },
            sample_period: Some(sample_period),
        };
        let cases = [
            (
                with(0.0, 1.0, 0.001),
                "max_velocity_scaling_factor = 0: must be > 0 and <= 1",
            ),
            (
                with(1.5, 1.0, 0.001),
                "max_velocity_scaling_factor = 1.5: must be > 0 and <= 1",
            ),
            (
                with(1.0, f64::NAN, 0.001),
                "max_acceleration_scaling_factor = NaN: must be > 0 and <= 1",
            ),
            (
                with(1.0, 1.0, 0.0),
                "sample_period = 0: must be between 0.0001 and 1 (seconds)",
            ),
            (
                with(1.0, 1.0, f64::INFINITY),
                "sample_period = inf: must be between 0.0001 and 1 (seconds)",
            ),
        ];
        for (options, message) in cases {
            assert_eq!(options.validate().unwrap_err().to_string(), message);
        }
        with(1.0, 1.0, 1.0).validate().unwrap();
        with(1e-6, 1e-6, 0.0001).validate().unwrap();
    }
}
