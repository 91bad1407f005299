//! The `trajectory` of a plan response: the timed, sampled motion of a reached plan, in the
//! shape `openapi/openapi.json` documents. The robot client reads it back, so it
//! deserializes as well.

use panda_planner_core::robot::DOF;
use panda_planner_core::trajectory::{Peaks, SampledTrajectory};
use serde::{Deserialize, Serialize};

/// The trajectory at one sample time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleReport {
    /// Seconds since the start.
    pub t: f64,
    pub position: [f64; DOF],
    pub velocity: [f64; DOF],
    pub acceleration: [f64; DOF],
}

/// A sampled trajectory: at rest at the start and at the goal, every joint within its
/// velocity, acceleration and jerk limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryReport {
    /// Seconds from the start to rest at the goal.
    pub duration: f64,
    /// Seconds between samples.
    pub sample_period: f64,
    /// The straight joint-space segments' end points the arm moves between, start first.
    pub waypoints: Vec<[f64; DOF]>,
    pub samples: Vec<SampleReport>,
    /// Largest |velocity| per joint, rad/s.
    pub peak_velocity: [f64; DOF],
    /// Largest |acceleration| per joint, rad/s².
    pub peak_acceleration: [f64; DOF],
    /// Largest |jerk| per joint, rad/s³.
    pub peak_jerk: [f64; DOF],
}

impl TrajectoryReport {
    pub fn new(
        waypoints: &[panda_planner_core::robot::JointVector],
        sampled: &SampledTrajectory,
    ) -> Self {
        let Peaks {
            velocity,
            acceleration,
            jerk,
        } = sampled.peaks;
        TrajectoryReport {
            duration: sampled.duration,
            sample_period: sampled.sample_period,
            waypoints: waypoints.iter().map(|q| (*q).into()).collect(),
            samples: sampled
                .samples
                .iter()
                .map(|s| SampleReport {
                    t: s.t,
                    position: s.position.into(),
                    velocity: s.velocity.into(),
                    acceleration: s.acceleration.into(),
                })
                .collect(),
            peak_velocity: velocity,
            peak_acceleration: acceleration,
            peak_jerk: jerk,
        }
    }
}
