//! The plan as the client streams it: a plan response read back (from the service or a
//! saved file), its trajectory rebuilt from the waypoints and segment profiles, and evaluated
//! into 1 ms setpoints the robot can be given one per cycle.
//!
//! # Behaviour
//! The setpoints are the core's command stream of that trajectory
//! ([`Trajectory::commands`](panda_planner_core::trajectory::Trajectory::commands)), the
//! same routine the service's final check ran over, so what is streamed is bit for bit what
//! the final check approved. Samples the response may also carry are not used.
//!
//! # Cost
//! One trajectory evaluation per millisecond of motion, before the motion starts.

use panda_planner_api::PlanStatus;
use panda_planner_api::trajectory::TrajectoryReport;
use panda_planner_core::robot::JointVector;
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
    /// The waypoints and segments do not define a motion; the message names the field.
    #[error("{0}")]
    Trajectory(String),
}

impl StreamPlan {
    /// Checks a received plan: it reached, and its waypoints and segments define a motion
    /// the robot can take as at most 120000 commands; evaluates it at every 1 ms.
    pub fn new(plan: &ReceivedPlan) -> Result<Self, PlanError> {
        let report = match (&plan.trajectory, plan.status) {
            (Some(t), PlanStatus::Reached) => t,
            _ => {
                return Err(PlanError::NoTrajectory {
                    status: plan.status,
                    message: plan.message.clone(),
                    reason: plan.trajectory_error.clone(),
                });
            }
        };
        let trajectory = report.trajectory().map_err(PlanError::Trajectory)?;
        let commands = trajectory
            .commands()
            .map_err(|e| PlanError::Trajectory(format!("trajectory.segments: {e}")))?;
        let setpoints = commands
            .map(|sample| Setpoint {
                position: sample.position,
                velocity: sample.velocity,
                acceleration: sample.acceleration,
            })
            .collect();
        Ok(StreamPlan {
            setpoints,
            waypoints: trajectory.waypoints().to_vec(),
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
