//! The `trajectory` of a plan response: the timed motion of a reached plan, in the shape
//! `openapi/openapi.json` documents. By default it carries what defines the motion exactly,
//! the waypoints and each segment's constant-jerk phases, not samples; samples at the
//! request's `sample_period` come on request. The robot client reads it back and rebuilds the
//! core's trajectory from it ([`TrajectoryReport::trajectory`]), so it deserializes as well.

use panda_planner_core::robot::{DOF, JointVector};
use panda_planner_core::time_law::{JerkProfile, PhaseSpec};
use panda_planner_core::trajectory::{Peaks, SampledTrajectory, Trajectory};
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

/// One phase of constant jerk of a segment's path parameter s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(as = TrajectoryPhase)]
pub struct PhaseReport {
    /// Seconds, > 0.
    #[schema(exclusive_minimum = 0)]
    pub duration: f64,
    /// d³s/dt³ during the phase, 1/s³.
    pub jerk: f64,
}

/// The motion along one straight segment: `q(t) = from + (to − from)·s(t − start)`, where
/// `s` starts at rest at 0, runs the phases in order (each integrating s''' = jerk exactly from
/// the state the previous one ended in) and ends at rest at 1. Equal waypoints have no
/// phases.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(as = TrajectorySegment)]
pub struct SegmentReport {
    pub phases: Vec<PhaseReport>,
}

/// The timed motion of a reached plan. The path is shortened into straight joint-space
/// segments, each checked for collision at 0.5 mm of arm displacement; the arm moves
/// exactly along them with a jerk-limited rest-to-rest profile per segment, so it is at
/// rest (zero velocity and acceleration) at the start, at every waypoint and at the goal.
/// Every joint stays within the Panda's velocity, acceleration and jerk limits less
/// libfranka's margins (1e-3, and three cycles of full acceleration below the velocity
/// limit), scaled by the request's factors; the robot's 1 ms backward differences of the
/// positions never exceed them. `waypoints` and `segments` define the motion exactly:
/// segment k runs from `waypoints[k]` to `waypoints[k + 1]`, starting when segment k − 1
/// ends (the first at t = 0). The 1 ms commands the final check approved are this motion at
/// t = 0, 0.001, … up to the first at or after `duration`; `panda-stream` evaluates them from
/// the segments with the service's own code.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
#[schema(as = Trajectory)]
pub struct TrajectoryReport {
    /// Seconds from the start to rest at the goal.
    pub duration: f64,
    /// Ends of the straight segments, start first and goal last, rad.
    #[schema(value_type = Vec<crate::schema::JointValues>)]
    pub waypoints: Vec<[f64; DOF]>,
    /// One per consecutive pair of waypoints.
    #[schema(required)]
    #[serde(default)]
    pub segments: Vec<SegmentReport>,
    /// Seconds between samples, as requested; null when the request asked for none.
    #[schema(required)]
    #[serde(default)]
    pub sample_period: Option<f64>,
    /// With a `sample_period`: one sample every sample_period from t = 0 to the first multiple
    /// of it at or after duration, the last at rest at the goal. Null otherwise.
    #[schema(required)]
    #[serde(default)]
    pub samples: Option<Vec<SampleReport>>,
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
    /// The report of `trajectory`, with `sampled` when samples were asked for.
    pub fn new(trajectory: &Trajectory, sampled: Option<&SampledTrajectory>) -> Self {
        let Peaks {
            velocity,
            acceleration,
            jerk,
        } = trajectory.peaks();
        TrajectoryReport {
            duration: trajectory.duration(),
            waypoints: trajectory.waypoints().iter().map(|q| (*q).into()).collect(),
            segments: trajectory
                .profiles()
                .map(|profile| SegmentReport {
                    phases: profile
                        .phases()
                        .map(|p| PhaseReport {
                            duration: p.duration,
                            jerk: p.jerk,
                        })
                        .collect(),
                })
                .collect(),
            sample_period: sampled.map(|s| s.sample_period),
            samples: sampled.map(|s| {
                s.samples
                    .iter()
                    .map(|s| SampleReport {
                        t: s.t,
                        position: s.position.into(),
                        velocity: s.velocity.into(),
                        acceleration: s.acceleration.into(),
                    })
                    .collect()
            }),
            peak_velocity: velocity,
            peak_acceleration: acceleration,
            peak_jerk: jerk,
        }
    }

    /// The trajectory the waypoints and segments define, bit for bit the one the report was
    /// made from; an error names the field and what is wrong with it.
    pub fn trajectory(&self) -> Result<Trajectory, String> {
        let waypoints: Vec<JointVector> = self.waypoints.iter().map(|&w| w.into()).collect();
        if let Some(k) = waypoints
            .iter()
            .position(|w| w.iter().any(|v| !v.is_finite()))
        {
            return Err(format!(
                "trajectory.waypoints[{k}] has a value that is not a finite number"
            ));
        }
        if waypoints.is_empty() {
            return Err("trajectory.waypoints: none; a trajectory has at least one".into());
        }
        if self.segments.len() != waypoints.len() - 1 {
            return Err(format!(
                "trajectory.segments: {} for {} waypoints, expected one per consecutive pair \
                 (a plan saved before segments existed: plan again)",
                self.segments.len(),
                waypoints.len()
            ));
        }
        let profiles = self
            .segments
            .iter()
            .enumerate()
            .map(|(k, segment)| {
                let phases: Vec<PhaseSpec> = segment
                    .phases
                    .iter()
                    .map(|p| PhaseSpec {
                        duration: p.duration,
                        jerk: p.jerk,
                    })
                    .collect();
                if phases.is_empty() {
                    Ok(JerkProfile::still())
                } else {
                    JerkProfile::unit_from_phases(&phases)
                        .map_err(|e| format!("trajectory.segments[{k}].{e}"))
                }
            })
            .collect::<Result<Vec<_>, String>>()?;
        Trajectory::from_profiles(&waypoints, profiles)
            .map_err(|e| format!("trajectory.segments: {e}"))
    }
}
