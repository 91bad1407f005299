//! `franka`: the real Panda through `franka-rs` (imported as `franka`), a pure-Rust FCI
//! client. Built with the cargo feature `franka`.
//!
//! # Behaviour
//! [`FrankaBackend::connect`] opens the FCI connection (robot address, optionally with
//! `:port`), raising the calling thread to realtime priority unless told not to, and sets
//! the collision thresholds and joint impedance libfranka's examples use. A motion runs
//! `Robot::control_joint_positions` with the joint impedance controller, and with
//! franka-rs's rate limiter and low-pass filter off: the trajectory already keeps inside the
//! limits, and either would move the arm off the segments the validity checker approved.
//! The callback's `period` is robot time, so a cycle the robot did not get a command for
//! advances the trajectory and counts as late. The motion must be run on the thread that
//! connected.

use super::timing::TimingRecorder;
use super::{ArmReading, Backend, BackendError, Command, Cycle, MotionRun, confirm_profile};
use franka::{
    ControllerMode, FciVersion, FrankaError, JointPositions, MAX_CUTOFF_FREQUENCY, RealtimeConfig,
    Robot,
};
use panda_planner_core::robot::{JointVector, RobotProfile};
use std::time::Instant;

/// A connected Panda or FR3.
pub struct FrankaBackend {
    robot: Robot,
    profile: RobotProfile,
}

fn backend_error(error: FrankaError) -> BackendError {
    match error {
        FrankaError::Control(exception) => BackendError::Refused {
            errors: exception
                .last_motion_errors
                .names()
                .iter()
                .map(|n| n.to_string())
                .collect(),
            detail: Some(exception.message),
        },
        FrankaError::Network(message) => BackendError::Connection(message),
        other => BackendError::Other(other.to_string()),
    }
}

impl FrankaBackend {
    /// Connects to the robot at `address`, which the operator declares to be a `profile`
    /// robot, and refuses the connection when the robot says otherwise: the FCI protocol
    /// version it negotiates names the arm (5: the Panda, 10: the FR3). With `realtime` the
    /// connection requires a realtime kernel and the permission to use realtime scheduling,
    /// as libfranka does by default.
    pub fn connect(
        address: &str,
        realtime: bool,
        profile: RobotProfile,
    ) -> Result<Self, BackendError> {
        let config = if realtime {
            RealtimeConfig::Enforce
        } else {
            RealtimeConfig::Ignore
        };
        let robot = Robot::new(address, config).map_err(|e| match e {
            FrankaError::Network(message) => BackendError::Connection(format!(
                "cannot connect to the robot at {address}: {message}"
            )),
            other => backend_error(other),
        })?;
        let (reported, reported_by) = match robot.fci_version() {
            FciVersion::V5 => ("panda", "FCI protocol version 5 (a Panda)"),
            FciVersion::V10 => ("fr3", "FCI protocol version 10 (an FR3)"),
        };
        confirm_profile(&profile, reported, reported_by)?;
        robot
            .set_collision_behavior(
                [20.0; 7], [20.0; 7], [10.0; 7], [10.0; 7], [20.0; 6], [20.0; 6], [10.0; 6],
                [10.0; 6],
            )
            .map_err(backend_error)?;
        robot
            .set_joint_impedance([3000.0, 3000.0, 3000.0, 2500.0, 2500.0, 2000.0, 2000.0])
            .map_err(backend_error)?;
        Ok(FrankaBackend { robot, profile })
    }
}

impl Backend for FrankaBackend {
    fn name(&self) -> &'static str {
        "franka"
    }

    fn profile(&self) -> &RobotProfile {
        &self.profile
    }

    fn read(&mut self) -> Result<ArmReading, BackendError> {
        let state = self.robot.read_once().map_err(backend_error)?;
        Ok(ArmReading {
            measured: JointVector::from(state.q),
            commanded: JointVector::from(state.q_d),
        })
    }

    fn run(&mut self, controller: &mut dyn FnMut(&Cycle) -> Command) -> MotionRun {
        let mut timing = TimingRecorder::default();
        let result = self.robot.control_joint_positions(
            |state, period| {
                let ticks = period.as_millis();
                let command = controller(&Cycle {
                    measured: JointVector::from(state.q),
                    ticks,
                });
                timing.record(Instant::now(), false);
                timing.missed(ticks.saturating_sub(1));
                let mut output = JointPositions::new(command.position.into());
                output.motion_finished = command.finished;
                output
            },
            ControllerMode::JointImpedance,
            false,
            MAX_CUTOFF_FREQUENCY,
        );
        MotionRun {
            timing: timing.timing(),
            result: result.map_err(backend_error),
        }
    }
}
