//! One streaming run, from a checked plan to a report: check the plan was made for the
//! robot's profile, read the arm, check the position the robot last commanded against the
//! trajectory's start, optionally check the whole command stream against the robot's rules
//! before moving, run the motion in the backend's loop, and measure where the arm ended.
//!
//! # Start handling
//! The motion starts from the position the robot last commanded (libfranka's `q_d`; the
//! simulator's last command), never from the measured position or a rounded copy, because
//! the robot accepts a first command only at that position. When the trajectory's start
//! differs from it by more than [`START_TOLERANCE`] on any joint the client refuses, naming
//! the joint and the difference. Within it, the stream begins exactly at the commanded
//! position and closes the gap with a jerk-limited approach ([`Playback`]).
//!
//! Why 5e-5 rad: an offset of that size on every joint moves no point of the arm by more
//! than 0.33 mm (5e-5 × the sum of the joints' sweep radii, 6.58 m), under the planner's
//! 0.5 mm motion resolution, so the approach is no larger than a step the motion check
//! itself takes unchecked; it passes the 1e-5 rad offsets of rounding and re-reading that
//! the issue reports aborting motions, with five times that to spare, and refuses 1e-3 rad,
//! which may move the arm by up to 6.6 mm. A caller may raise it to [`MAX_START_TOLERANCE`].

use super::backend::{Backend, BackendError, MotionMonitor};
use super::plan::StreamPlan;
use super::playback::{Ending, Playback};
use super::report::{Outcome, StreamReport};
use super::sink::CommandLog;
use panda_planner_core::robot::DOF;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// The default and largest per-joint distance (rad) between the position the robot last
/// commanded and the trajectory's start that the client moves from (module doc).
pub const START_TOLERANCE: f64 = 5e-5;

/// The largest start tolerance a caller may set, rad.
pub const MAX_START_TOLERANCE: f64 = 1e-3;

/// How strict a run is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StreamOptions {
    /// Largest per-joint distance (rad) between the robot's last commanded position and the
    /// trajectory's start that the client will move from; at most [`MAX_START_TOLERANCE`].
    pub start_tolerance: f64,
    /// Largest joint-space distance (rad) from the goal at the end that counts as reached.
    pub goal_tolerance: f64,
    /// Check every command against the robot's rules before moving (for a real robot).
    pub preflight: bool,
}

impl Default for StreamOptions {
    fn default() -> Self {
        StreamOptions {
            start_tolerance: START_TOLERANCE,
            goal_tolerance: 0.01,
            preflight: false,
        }
    }
}

fn report(backend: &dyn Backend, outcome: Outcome, message: String) -> StreamReport {
    StreamReport::new(outcome, backend.name(), message)
}

fn robot_error(backend: &dyn Backend, error: &BackendError) -> StreamReport {
    let mut r = report(backend, Outcome::RobotError, error.to_string());
    if let BackendError::Refused { errors, .. } = error {
        r.robot_errors = errors.clone();
    }
    r
}

/// Streams `plan` to `backend`, within the limits of the backend's profile. `on_start` is
/// called just before the motion begins; every command sent is appended to `log`.
pub fn stream(
    plan: &StreamPlan,
    backend: &mut dyn Backend,
    stop: Arc<AtomicBool>,
    options: &StreamOptions,
    log: &mut CommandLog,
    on_start: &mut dyn FnMut(&Playback),
) -> StreamReport {
    let profile = backend.profile().clone();
    if plan.robot != profile.name {
        let message = format!(
            "not moving: the plan was made for the {} profile but the robot is {} ({} limits); plan again with \"robot\": \"{}\"",
            plan.robot, profile.name, profile.name, profile.name
        );
        return report(backend, Outcome::Refused, message);
    }
    let reading = match backend.read() {
        Ok(reading) => reading,
        Err(e) => return robot_error(backend, &e),
    };
    let start = plan.start();
    for j in 0..DOF {
        let offset = reading.commanded[j] - start[j];
        if offset.abs().is_nan() || offset.abs() > options.start_tolerance {
            let message = format!(
                "not moving: joint {} is {:.6} rad from the trajectory's start (last commanded {:.6}, start {:.6}), more than the tolerance of {} rad; plan from the robot's commanded position",
                j + 1,
                offset.abs(),
                reading.commanded[j],
                start[j],
                options.start_tolerance
            );
            return report(backend, Outcome::Refused, message);
        }
    }
    let limits = &profile.limits;
    let mut playback = Playback::new(plan, reading.commanded, limits, stop);
    if options.preflight {
        let mut monitor = MotionMonitor::new(*limits, reading.commanded);
        let checked = playback
            .planned_positions()
            .try_for_each(|q| monitor.command(&q))
            .and_then(|()| monitor.finish());
        if let Err(violation) = checked {
            let mut r = report(
                backend,
                Outcome::Refused,
                format!("not moving: the robot would refuse this trajectory: {violation}"),
            );
            r.robot_errors = vec![violation.error.as_str().to_string()];
            return r;
        }
    }
    on_start(&playback);
    let run = backend.run(&mut |cycle| {
        let command = playback.next(cycle);
        log.push(command);
        command
    });
    let final_error = backend
        .read()
        .ok()
        .map(|after| (after.measured - plan.goal()).norm());
    let mut r = match &run.result {
        Err(e) => robot_error(backend, e),
        Ok(()) => match (playback.ending(), final_error) {
            (Ending::Completed, Some(error)) if error <= options.goal_tolerance => {
                report(backend, Outcome::Reached, "reached the goal".into())
            }
            (Ending::Completed, error) => report(
                backend,
                Outcome::MissedGoal,
                format!(
                    "the motion finished {} from the goal, more than the tolerance of {} rad",
                    error.map_or("at an unknown distance".into(), |e| format!("{e:.4} rad")),
                    options.goal_tolerance
                ),
            ),
            (Ending::Stopped | Ending::Running, _) => report(
                backend,
                Outcome::Stopped,
                "stopped on request: the arm was brought to rest on its path".into(),
            ),
        },
    };
    r.commands_sent = playback.commands_sent();
    r.commands_planned = playback.planned_commands() as u64;
    r.late_cycles = run.timing.late_cycles;
    r.worst_cycle_ms = run.timing.worst_cycle.as_secs_f64() * 1e3;
    r.final_error = final_error;
    r
}
