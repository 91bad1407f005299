//! Where commands go: one trait for the simulated Panda and the real one.
//!
//! A backend owns the 1 kHz loop, as the robot does: [`Backend::run`] calls the controller
//! once per control cycle with the arm's measured state and the robot time since the previous
//! cycle, and sends the position command it returns, until a command is marked final.

#[cfg(feature = "franka")]
pub mod franka;
pub mod monitor;
pub mod sim;
pub mod timing;

pub use monitor::{MotionMonitor, RobotError, Violation};
pub use sim::SimulatedPanda;
pub use timing::LoopTiming;

use panda_planner_core::robot::{JointVector, RobotProfile};
use thiserror::Error;

/// The arm's state when nothing moves it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmReading {
    /// Measured joint positions, rad.
    pub measured: JointVector,
    /// The position the robot itself holds as commanded; a motion must start here.
    pub commanded: JointVector,
}

/// What the controller sees each cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycle {
    pub measured: JointVector,
    /// Control periods of robot time since the previous cycle: 0 on the first, 1 normally,
    /// more after cycles the robot did not get a command for.
    pub ticks: u64,
}

/// A joint position command; `finished` ends the motion (the arm must be at rest).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    pub position: JointVector,
    pub finished: bool,
}

/// Why a backend could not read or move the arm.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BackendError {
    /// The robot refused the command stream, with the robot's own error names.
    #[error("the robot stopped the motion: {}{}", errors.join(", "), detail.as_deref().map(|d| format!(" ({d})")).unwrap_or_default())]
    Refused {
        errors: Vec<String>,
        detail: Option<String>,
    },
    /// The robot could not be reached or the connection dropped.
    #[error("connection to the robot: {0}")]
    Connection(String),
    /// The connected robot says it is another arm than the operator declared.
    #[error(
        "the robot reports {reported_by}, not the {declared} profile given; stream with --profile {reported}"
    )]
    OtherProfile {
        declared: &'static str,
        reported: &'static str,
        /// What the robot said, e.g. `FCI protocol version 10 (an FR3)`.
        reported_by: &'static str,
    },
    /// Anything else the robot library reported.
    #[error("robot: {0}")]
    Other(String),
}

/// Accepts the operator's `declared` profile only if it is the `reported` one the robot
/// identified itself as (`reported_by` says how).
pub fn confirm_profile(
    declared: &RobotProfile,
    reported: &'static str,
    reported_by: &'static str,
) -> Result<(), BackendError> {
    if declared.name == reported {
        Ok(())
    } else {
        Err(BackendError::OtherProfile {
            declared: declared.name,
            reported,
            reported_by,
        })
    }
}

/// How a motion went: the loop's timing, and whether the robot accepted every command.
#[derive(Debug, Clone, PartialEq)]
pub struct MotionRun {
    pub timing: LoopTiming,
    pub result: Result<(), BackendError>,
}

/// A robot the client can stream to.
pub trait Backend {
    /// A short name for reports, e.g. `sim`.
    fn name(&self) -> &'static str;

    /// The robot profile the connected robot is (the simulator's configured one; for the
    /// real robot, the one the operator declared and the robot confirmed): its limits are the
    /// ones enforced, and a plan made for another profile is refused.
    fn profile(&self) -> &RobotProfile;

    /// Reads the arm's state without moving it.
    fn read(&mut self) -> Result<ArmReading, BackendError>;

    /// Runs one motion in the robot's 1 kHz loop, asking `controller` for each command.
    fn run(&mut self, controller: &mut dyn FnMut(&Cycle) -> Command) -> MotionRun;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_declared_profile_is_confirmed_only_by_the_same_robot() {
        assert_eq!(
            confirm_profile(&RobotProfile::panda(), "panda", "FCI protocol version 5"),
            Ok(())
        );
        let refused = confirm_profile(
            &RobotProfile::panda(),
            "fr3",
            "FCI protocol version 10 (an FR3)",
        )
        .unwrap_err();
        assert_eq!(
            refused.to_string(),
            "the robot reports FCI protocol version 10 (an FR3), not the panda profile given; stream with --profile fr3"
        );
    }
}
