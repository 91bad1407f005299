//! Sampling a trajectory at a fixed period, as the plan response carries it and as the robot
//! client streams it.

use super::timing::{Peaks, Trajectory};
use crate::robot::JointVector;
use thiserror::Error;

/// The most samples one trajectory may have (two minutes at 1 kHz).
pub const MAX_SAMPLES: usize = 120_000;

/// The trajectory at one sample time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time since the start, s.
    pub t: f64,
    pub position: JointVector,
    pub velocity: JointVector,
    pub acceleration: JointVector,
}

/// Samples every `sample_period` from 0 to the first multiple of it at or after the end, where
/// the arm is at rest at the goal.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledTrajectory {
    /// Time from the start to rest at the goal, s.
    pub duration: f64,
    pub sample_period: f64,
    pub samples: Vec<Sample>,
    /// Peaks of the time law itself; differences of the sampled positions never exceed them.
    pub peaks: Peaks,
}

/// A trajectory too long for its sample period.
#[derive(Debug, Clone, PartialEq, Error)]
#[error(
    "sample_period = {sample_period}: the {duration:.3} s trajectory needs {samples} samples, \
     more than the limit of {limit}; raise sample_period or the scaling factors"
)]
pub struct SampleError {
    pub sample_period: f64,
    pub duration: f64,
    pub samples: usize,
    pub limit: usize,
}

/// How many samples cover `duration` at `period`, both ends included; `usize::MAX` when
/// that is not a finite count (a duration made infinite by a vanishing scaling factor).
pub fn sample_count(duration: f64, period: f64) -> usize {
    // The small allowance keeps a duration that is a whole number of periods from getting an
    // extra sample through rounding.
    let periods = (duration / period - 1e-9).ceil();
    if periods.is_nan() {
        return usize::MAX;
    }
    let periods = periods.max(0.0);
    if periods < (usize::MAX / 2) as f64 {
        periods as usize + 1
    } else {
        usize::MAX
    }
}

impl SampledTrajectory {
    /// Samples `trajectory` every `sample_period` seconds.
    pub fn new(trajectory: &Trajectory, sample_period: f64) -> Result<Self, SampleError> {
        let duration = trajectory.duration();
        let count = sample_count(duration, sample_period);
        if count > MAX_SAMPLES {
            return Err(SampleError {
                sample_period,
                duration,
                samples: count,
                limit: MAX_SAMPLES,
            });
        }
        let samples = (0..count)
            .map(|k| {
                let t = k as f64 * sample_period;
                let motion = trajectory.at(t);
                Sample {
                    t,
                    position: motion.position,
                    velocity: motion.velocity,
                    acceleration: motion.acceleration,
                }
            })
            .collect();
        Ok(SampledTrajectory {
            duration,
            sample_period,
            samples,
            peaks: trajectory.peaks(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_periods_count_both_ends() {
        assert_eq!(sample_count(1.0, 0.001), 1001);
        assert_eq!(sample_count(0.0, 0.001), 1);
    }

    #[test]
    fn an_infinite_duration_is_an_unbounded_count_not_an_overflow() {
        assert_eq!(sample_count(f64::INFINITY, 0.001), usize::MAX);
        assert_eq!(sample_count(f64::NAN, 0.001), usize::MAX);
        assert_eq!(sample_count(1e300, 0.001), usize::MAX);
    }
}
