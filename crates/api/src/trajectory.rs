//! The `trajectory` of a plan response: the timed, sampled motion of a reached plan, in the
//! shape `openapi/openapi.json` documents. The robot client reads it back, so it
//! deserializes as well.

use panda_planner_core::robot::DOF;
use panda_planner_core::trajectory::{Peaks, SampledTrajectory};
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// The trajectory at one sample time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(as = TrajectorySample)]
pub struct SampleReport {
    /// Seconds since the start.
    pub t: f64,
    /// rad
    #[schema(value_type = crate::schema::JointValues)]
    pub position: [f64; DOF],
    /// rad/s
    #[schema(value_type = crate::schema::JointValues)]
    pub velocity: [f64; DOF],
    /// rad/s²
    #[schema(value_type = crate::schema::JointValues)]
    pub acceleration: [f64; DOF],
}

/// The timed motion of a reached plan. The path is shortened into straight joint-space
/// segments, each checked for collision at 0.5 mm of arm displacement; the arm moves
/// exactly along them with a jerk-limited rest-to-rest profile per segment, so it is at
/// rest (zero velocity and acceleration) at the start, at every waypoint and at the goal.
/// Every joint stays within the Panda's velocity, acceleration and jerk limits less
/// libfranka's margins (1e-3, and three cycles of full acceleration below the velocity
/// limit), scaled by the request's factors; the robot's 1 ms backward differences of the
/// sampled positions never exceed them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(as = Trajectory)]
pub struct TrajectoryReport {
    /// Seconds from the start to rest at the goal.
    pub duration: f64,
    /// Seconds between samples, as requested.
    pub sample_period: f64,
    /// Ends of the straight segments, start first and goal last, rad.
    #[schema(value_type = Vec<crate::schema::JointValues>)]
    pub waypoints: Vec<[f64; DOF]>,
    /// One sample every sample_period from t = 0 to the first multiple of it at or after
    /// duration; the last is at rest at the goal.
    pub samples: Vec<SampleReport>,
    /// Largest |velocity| each joint reaches, rad/s.
    #[schema(value_type = crate::schema::JointValues)]
    pub peak_velocity: [f64; DOF],
    /// Largest |acceleration| each joint reaches, rad/s².
    #[schema(value_type = crate::schema::JointValues)]
    pub peak_acceleration: [f64; DOF],
    /// Largest |jerk| each joint reaches, rad/s³.
    #[schema(value_type = crate::schema::JointValues)]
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
