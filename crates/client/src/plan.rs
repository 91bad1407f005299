//! The plan as the client streams it: a plan response read back (from the service or a
//! saved file) and checked into 1 ms setpoints the robot can be given one per cycle.

use panda_planner_api::PlanStatus;
use panda_planner_api::trajectory::TrajectoryReport;
use panda_planner_core::robot::JointVector;
use panda_planner_core::trajectory::CONTROL_PERIOD;
use serde::Deserialize;
use thiserror::Error;

/// The parts of a plan response the client uses.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct ReceivedPlan {
    pub status: PlanStatus,
    pub message: String,
    pub trajectory: Option<TrajectoryReport>,
    #[serde(default)]
    pub trajectory_error: Option<String>,
    /// The robot profile the plan was made for; plans saved before profiles existed were all
    /// made for the Panda.
    #[serde(default)]
    pub robot: Option<String>,
}

/// Where the arm should be at one cycle, and how it is moving there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setpoint {
    pub position: JointVector,
    pub velocity: JointVector,
    pub acceleration: JointVector,
}

impl Setpoint {
    pub fn at_rest(position: JointVector) -> Self {
        Setpoint {
            position,
            velocity: JointVector::zeros(),
            acceleration: JointVector::zeros(),
        }
    }
}

/// A trajectory ready to stream: one setpoint per millisecond, at rest at both ends.
#[derive(Debug, Clone, PartialEq)]
pub struct StreamPlan {
    pub setpoints: Vec<Setpoint>,
    pub waypoints: Vec<JointVector>,
    /// The robot profile the plan was made for.
    pub robot: String,
}

/// Why a plan cannot be streamed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlanError {
    #[error("the plan has no trajectory (status {status}: {message}){}", reason.as_deref().map(|r| format!("; {r}")).unwrap_or_default())]
    NoTrajectory {
        status: PlanStatus,
        message: String,
        reason: Option<String>,
    },
    #[error(
        "trajectory.sample_period = {0}: the robot takes a command every 0.001 s; request the plan with sample_period 0.001"
    )]
    SamplePeriod(f64),
    #[error("trajectory.samples: {0}")]
    Samples(String),
}

impl StreamPlan {
    /// Checks a received plan: it reached, carries 1 ms samples that are finite, evenly
    /// timed and at rest at the end.
    pub fn new(plan: &ReceivedPlan) -> Result<Self, PlanError> {
        let trajectory = match (&plan.trajectory, plan.status) {
            (Some(t), PlanStatus::Reached) => t,
            _ => {
                return Err(PlanError::NoTrajectory {
                    status: plan.status,
                    message: plan.message.clone(),
                    reason: plan.trajectory_error.clone(),
                });
            }
        };
        if (trajectory.sample_period - CONTROL_PERIOD).abs() > 1e-12 {
            return Err(PlanError::SamplePeriod(trajectory.sample_period));
        }
        if trajectory.samples.is_empty() {
            return Err(PlanError::Samples("no samples".into()));
        }
        let mut setpoints = Vec::with_capacity(trajectory.samples.len());
        for (k, sample) in trajectory.samples.iter().enumerate() {
            let values = sample
                .position
                .iter()
                .chain(&sample.velocity)
                .chain(&sample.acceleration);
            if !sample.t.is_finite() || values.into_iter().any(|v| !v.is_finite()) {
                return Err(PlanError::Samples(format!(
                    "samples[{k}] has a value that is not a finite number"
                )));
            }
            if (sample.t - k as f64 * CONTROL_PERIOD).abs() > 1e-9 {
                return Err(PlanError::Samples(format!(
                    "samples[{k}].t = {}: expected {} (one sample per 0.001 s from 0)",
                    sample.t,
                    k as f64 * CONTROL_PERIOD
                )));
            }
            setpoints.push(Setpoint {
                position: sample.position.into(),
                velocity: sample.velocity.into(),
                acceleration: sample.acceleration.into(),
            });
        }
        let last = setpoints[setpoints.len() - 1];
        if last.velocity != JointVector::zeros() || last.acceleration != JointVector::zeros() {
            return Err(PlanError::Samples("the last sample is not at rest".into()));
        }
        let waypoints = trajectory.waypoints.iter().map(|&w| w.into()).collect();
        Ok(StreamPlan {
            setpoints,
            waypoints,
            robot: plan.robot.clone().unwrap_or_else(|| "panda".to_string()),
        })
    }

    pub fn start(&self) -> JointVector {
        self.setpoints[0].position
    }

    pub fn goal(&self) -> JointVector {
        self.setpoints[self.setpoints.len() - 1].position
    }
}
