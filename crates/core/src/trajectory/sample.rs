//! Evaluating a trajectory at a fixed period: the one routine behind the robot's 1 kHz
//! command stream ([`Trajectory::commands`]), which the final check approves and the robot
//! client streams, and behind the samples a plan response carries on request.
//!
//! # Behaviour
//! Sample `k` is the trajectory at `t = k × period` ([`Trajectory::at`]), from 0 to the first
//! multiple of the period at or after the end, where the arm is at rest at the goal. The same
//! trajectory gives the same samples, bit for bit, wherever it is evaluated;
//! [`Trajectory::positions_on_path`] gives the same positions with where each lies on the
//! path, for the final check.
//!
//! # Cost
//! One evaluation (a binary search over segments and phases) per sample; the positions on
//! the path walk forward over the segments and phases instead, since the samples come in
//! order.

use super::timing::{PathCursor, PathPoint, Trajectory};
use crate::robot::JointVector;
use crate::time_law::CONTROL_PERIOD;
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
    pub sample_period: f64,
    pub samples: Vec<Sample>,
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

/// A trajectory too long for the robot's command stream.
#[derive(Debug, Clone, PartialEq, Error)]
#[error(
    "the {duration:.3} s trajectory needs {commands} commands at 1 ms, more than the limit of \
     {limit}; raise the scaling factors"
)]
pub struct CommandCountError {
    pub duration: f64,
    pub commands: usize,
    pub limit: usize,
}

impl Trajectory {
    /// The trajectory every `period` seconds, from 0 to the first multiple of `period` at
    /// or after the end (module doc). The count is [`sample_count`]; callers bound it first.
    pub fn samples(&self, period: f64) -> impl ExactSizeIterator<Item = Sample> + '_ {
        self.sample_times(period).map(move |t| {
            let motion = self.at(t);
            Sample {
                t,
                position: motion.position,
                velocity: motion.velocity,
                acceleration: motion.acceleration,
            }
        })
    }

    /// The same samples' positions, to the bit, each with where it lies on the path
    /// ([`Trajectory::on_path`]): what the final check carries its bounds along.
    pub fn positions_on_path(
        &self,
        period: f64,
    ) -> impl ExactSizeIterator<Item = (JointVector, Option<PathPoint>)> + '_ {
        let mut cursor = PathCursor::default();
        self.sample_times(period)
            .map(move |t| self.on_path(t, &mut cursor))
    }

    /// The times of the samples every `period`: `k × period` from 0 to the first at or after
    /// the end.
    fn sample_times(&self, period: f64) -> impl ExactSizeIterator<Item = f64> {
        (0..sample_count(self.duration(), period)).map(move |k| k as f64 * period)
    }

    /// How many 1 ms commands the robot takes for this trajectory, when that is at most
    /// [`MAX_SAMPLES`].
    pub fn command_count(&self) -> Result<usize, CommandCountError> {
        let duration = self.duration();
        let commands = sample_count(duration, CONTROL_PERIOD);
        if commands > MAX_SAMPLES {
            return Err(CommandCountError {
                duration,
                commands,
                limit: MAX_SAMPLES,
            });
        }
        Ok(commands)
    }

    /// The 1 kHz command stream: [`Trajectory::samples`] at [`CONTROL_PERIOD`], when it has
    /// at most [`MAX_SAMPLES`] commands.
    pub fn commands(
        &self,
    ) -> Result<impl ExactSizeIterator<Item = Sample> + '_, CommandCountError> {
        self.command_count()?;
        Ok(self.samples(CONTROL_PERIOD))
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
        Ok(SampledTrajectory {
            sample_period,
            samples: trajectory.samples(sample_period).collect(),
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
