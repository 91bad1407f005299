//! Playback: the controller the backend's 1 kHz loop calls, giving one position command per
//! cycle from the plan's setpoints, and bringing the arm to rest on request.
//!
//! # Behaviour
//! - When the robot's commanded position is not exactly the trajectory's start (the start
//!   check lets a small offset through), a short jerk-limited approach from it to the start
//!   at a fifth of the limits comes first, because the robot only accepts a first command
//!   at its own position.
//! - Robot time indexes the setpoints, so a cycle the robot missed skips a setpoint rather
//!   than slowing the motion down.
//! - When the stop flag is raised (Ctrl-C, SIGTERM, SIGHUP), the arm brakes along the
//!   straight segment it is on: the motion is the direction of the current velocity, and the
//!   quickest jerk-limited stop from the current velocity and acceleration
//!   ([`JerkProfile::brake`]) stops no later than the segment's own profile would, so the arm
//!   stays on the segment the validity checker approved. The last command is at rest.

use super::backend::{Command, Cycle};
use super::plan::{Setpoint, StreamPlan};
use panda_planner_core::robot::{JointLimits, JointVector};
use panda_planner_core::time_law::{
    CONTROL_PERIOD, JerkProfile, MotionLimits, Scaling, limits_along,
};
use panda_planner_core::trajectory::Trajectory;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// The fraction of the limits the approach to the start uses.
pub const APPROACH_SCALING: f64 = 0.2;

/// A stop in progress: a 1-D brake along a fixed direction from where the stop began.
#[derive(Debug, Clone)]
struct Brake {
    origin: JointVector,
    direction: JointVector,
    profile: JerkProfile,
    elapsed_ticks: u64,
}

impl Brake {
    fn new(from: &Setpoint, limits: &MotionLimits) -> Self {
        let speed = from.velocity.norm();
        let direction = if speed > 0.0 {
            from.velocity / speed
        } else {
            JointVector::zeros()
        };
        let along = limits_along(&direction, limits);
        let profile = if speed > 0.0 {
            JerkProfile::brake(speed, from.acceleration.dot(&direction), along)
        } else {
            JerkProfile::brake(0.0, 0.0, along)
        };
        Brake {
            origin: from.position,
            direction,
            profile,
            elapsed_ticks: 0,
        }
    }

    fn next(&mut self, ticks: u64) -> Command {
        self.elapsed_ticks += ticks;
        let t = self.elapsed_ticks as f64 * CONTROL_PERIOD;
        let along = self.profile.at(t);
        Command {
            position: self.origin + self.direction * along.position,
            finished: t >= self.profile.duration(),
        }
    }
}

/// How the playback ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Ending {
    /// Still running.
    Running,
    /// The last setpoint, at the goal, was sent.
    Completed,
    /// The stop flag was raised and the arm was brought to rest short of the goal.
    Stopped,
}

/// The controller for one motion.
#[derive(Debug)]
pub struct Playback {
    schedule: Vec<Setpoint>,
    tick: usize,
    brake_limits: MotionLimits,
    brake: Option<Brake>,
    stop: Arc<AtomicBool>,
    commands_sent: u64,
    approach_setpoints: usize,
    ending: Ending,
}

impl Playback {
    /// Plays `plan` from `origin`, the position the robot holds as commanded; the stop flag
    /// is read every cycle.
    pub fn new(
        plan: &StreamPlan,
        origin: JointVector,
        limits: &JointLimits,
        stop: Arc<AtomicBool>,
    ) -> Self {
        let brake_limits = MotionLimits::streaming(limits);
        let mut schedule = Vec::with_capacity(plan.setpoints.len());
        if origin != plan.start() {
            let gentle = brake_limits.scaled(Scaling {
                velocity: APPROACH_SCALING,
                acceleration: APPROACH_SCALING,
            });
            let approach = Trajectory::new(&[origin, plan.start()], &gentle);
            let cycles = (approach.duration() / CONTROL_PERIOD).ceil() as usize;
            schedule.extend((0..cycles).map(|k| {
                let motion = approach.at(k as f64 * CONTROL_PERIOD);
                Setpoint {
                    position: motion.position,
                    velocity: motion.velocity,
                    acceleration: motion.acceleration,
                }
            }));
        }
        let approach_setpoints = schedule.len();
        schedule.extend_from_slice(&plan.setpoints);
        Playback {
            schedule,
            tick: 0,
            brake_limits,
            brake: None,
            stop,
            commands_sent: 0,
            approach_setpoints,
            ending: Ending::Running,
        }
    }

    /// Commands in the motion when nothing stops it.
    pub fn planned_commands(&self) -> usize {
        self.schedule.len()
    }

    /// Setpoints of the approach to the start (0 when the robot was exactly there).
    pub fn approach_setpoints(&self) -> usize {
        self.approach_setpoints
    }

    /// The positions the motion commands when nothing stops it, one per cycle.
    pub fn planned_positions(&self) -> impl Iterator<Item = JointVector> + '_ {
        self.schedule.iter().map(|s| s.position)
    }

    pub fn commands_sent(&self) -> u64 {
        self.commands_sent
    }

    pub fn ending(&self) -> Ending {
        self.ending
    }

    /// The command for this cycle.
    pub fn next(&mut self, cycle: &Cycle) -> Command {
        let last = self.schedule.len() - 1;
        if self.brake.is_none() && self.tick < last && self.stop.load(Ordering::Relaxed) {
            self.brake = Some(Brake::new(&self.schedule[self.tick], &self.brake_limits));
        }
        let command = match &mut self.brake {
            Some(brake) => {
                let command = brake.next(cycle.ticks);
                if command.finished {
                    self.ending = Ending::Stopped;
                }
                command
            }
            None => {
                self.tick = (self.tick + cycle.ticks as usize).min(last);
                let finished = self.tick == last;
                if finished {
                    self.ending = Ending::Completed;
                }
                Command {
                    position: self.schedule[self.tick].position,
                    finished,
                }
            }
        };
        self.commands_sent += 1;
        command
    }
}
