//! Trajectories the Panda accepts: a planner's path shortened into straight segments that
//! the validity checker approved ([`simplify`](crate::planner::simplify)), timed under the robot's velocity, acceleration and jerk
//! limits so the arm starts and ends at rest, and sampled at the caller's period on request.
//!
//! [`timing`] is the time law over the whole path (each segment's profile from
//! [`crate::time_law`]), [`limits`] the caller's scaling of the envelope and sample period,
//! [`sample`] the one evaluation at a fixed period
//! (the 1 kHz command stream and the optional samples),
//! [`command_stream`] the rules the robot holds a 1 kHz command stream to,
//! [`sample_travel`] how far the arm can move between two samples, and
//! [`final_check()`] the dense check of every 1 ms sample before a trajectory is returned.

pub mod command_stream;
pub mod final_check;
pub mod limits;
pub mod sample;
pub mod sample_travel;
pub mod timing;

pub use final_check::{FinalCheck, final_check};
pub use limits::{OptionError, TrajectoryOptions};
pub use sample::{CommandCountError, MAX_SAMPLES, Sample, SampleError, SampledTrajectory};
pub use timing::{JointMotion, PathPoint, Peaks, ProfileMismatch, Trajectory};

use crate::planner::simplify::{PathError, simplify_seeded};
use crate::planner::{Termination, ValidityChecker};
use crate::robot::{JointLimits, JointVector};
use crate::time_law::MotionLimits;
use thiserror::Error;

/// Why a path could not be turned into a trajectory.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TrajectoryError {
    #[error(transparent)]
    Options(#[from] OptionError),
    #[error(transparent)]
    Path(#[from] PathError),
    #[error(transparent)]
    Samples(#[from] SampleError),
    #[error(transparent)]
    Commands(#[from] CommandCountError),
}

/// A path made into a timed trajectory, sampled when the caller asked for samples.
#[derive(Debug, Clone, PartialEq)]
pub struct TimedPath {
    pub trajectory: Trajectory,
    pub sampled: Option<SampledTrajectory>,
}

impl TimedPath {
    /// Shortens `path` (start first, goal last) with `checker`, times it within
    /// `robot_limits` scaled by `options`, and samples it at `options.sample_period` when
    /// there is one. A trajectory the robot could not take as at most [`MAX_SAMPLES`] 1 ms
    /// commands is refused whatever the sample period. `seed` drives the random shortcuts,
    /// which stop early when `termination` does.
    pub fn new(
        path: &[JointVector],
        checker: &ValidityChecker,
        robot_limits: &JointLimits,
        options: &TrajectoryOptions,
        seed: u64,
        termination: &Termination,
    ) -> Result<Self, TrajectoryError> {
        options.validate()?;
        let envelope = MotionLimits::streaming(robot_limits);
        let waypoints = simplify_seeded(path, checker, &envelope, seed, termination)?;
        TimedPath::time(&waypoints, robot_limits, options)
    }

    /// Times the straight segments between `waypoints` (already shortened, at least one)
    /// within `robot_limits` scaled by `options` (already validated), and samples them at
    /// `options.sample_period` when there is one.
    pub fn time(
        waypoints: &[JointVector],
        robot_limits: &JointLimits,
        options: &TrajectoryOptions,
    ) -> Result<Self, TrajectoryError> {
        let limits = MotionLimits::streaming(robot_limits).scaled(options.scaling);
        let trajectory = Trajectory::new(waypoints, &limits);
        trajectory.command_count()?;
        let sampled = options
            .sample_period
            .map(|period| SampledTrajectory::new(&trajectory, period))
            .transpose()?;
        Ok(TimedPath {
            trajectory,
            sampled,
        })
    }
}
