//! `sim`: a simulated Panda (or FR3: the profile's limits) that runs the robot's 1 kHz loop
//! and enforces what the robot enforces on the command stream ([`MotionMonitor`]), failing
//! with the robot's error names.
//!
//! # Behaviour
//! The loop wakes every millisecond of wall time, reports the arm's state, takes the
//! controller's command and checks it. The simulated arm follows its commands exactly: the
//! measured position in a cycle is the previous command. Robot time advances one period per
//! command, so a slow host shows up as late cycles in the timing, not as a different motion;
//! a real robot would also count those cycles as lost packets.

use super::monitor::MotionMonitor;
use super::timing::{CYCLE, TimingRecorder};
use super::{ArmReading, Backend, BackendError, Command, Cycle, MotionRun};
use panda_planner_core::robot::{JointVector, RobotProfile};
use std::time::Instant;

/// The most cycles one simulated motion may run (ten minutes at 1 kHz).
pub const MAX_CYCLES: u64 = 600_000;

/// A simulated robot of one profile (a Panda or an FR3), at rest at a configuration.
#[derive(Debug, Clone)]
pub struct SimulatedPanda {
    position: JointVector,
    profile: RobotProfile,
}

impl SimulatedPanda {
    /// A simulated `profile` robot whose last command (and position) is `position`.
    pub fn new(profile: RobotProfile, position: JointVector) -> Self {
        SimulatedPanda { position, profile }
    }
}

impl Backend for SimulatedPanda {
    fn name(&self) -> &'static str {
        "sim"
    }

    fn profile(&self) -> &RobotProfile {
        &self.profile
    }

    fn read(&mut self) -> Result<ArmReading, BackendError> {
        Ok(ArmReading {
            measured: self.position,
            commanded: self.position,
        })
    }

    fn run(&mut self, controller: &mut dyn FnMut(&Cycle) -> Command) -> MotionRun {
        let mut monitor = MotionMonitor::new(self.profile.limits, self.position);
        let mut timing = TimingRecorder::default();
        let started = Instant::now();
        let refuse = |errors: Vec<String>, detail: String| {
            Err(BackendError::Refused {
                errors,
                detail: Some(detail),
            })
        };
        for cycle in 0..MAX_CYCLES {
            let tick = started + CYCLE * cycle as u32;
            if let Some(wait) = tick.checked_duration_since(Instant::now()) {
                std::thread::sleep(wait);
            }
            let command = controller(&Cycle {
                measured: self.position,
                ticks: u64::from(cycle > 0),
            });
            let sent = Instant::now();
            timing.record(sent, sent > tick + CYCLE);
            if let Err(violation) = monitor.command(&command.position) {
                let result = refuse(
                    vec![violation.error.as_str().to_string()],
                    violation.to_string(),
                );
                return MotionRun {
                    timing: timing.timing(),
                    result,
                };
            }
            self.position = command.position;
            if command.finished {
                let result = match monitor.finish() {
                    Ok(()) => Ok(()),
                    Err(violation) => refuse(
                        vec![violation.error.as_str().to_string()],
                        violation.to_string(),
                    ),
                };
                return MotionRun {
                    timing: timing.timing(),
                    result,
                };
            }
        }
        let detail = format!("the motion did not finish within {MAX_CYCLES} cycles");
        MotionRun {
            timing: timing.timing(),
            result: Err(BackendError::Other(detail)),
        }
    }
}
