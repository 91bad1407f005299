//! How a caller wants a trajectory timed and sampled: the scaling of the robot's envelope
//! ([`crate::time_law::envelope`]) and the sample period, each checked against its range.

use crate::time_law::Scaling;
use thiserror::Error;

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
