//! The final dense check of a timed trajectory, the last thing that runs before it is
//! returned: every 1 ms sample against the scene, the arm itself, the floor and every limit
//! of the robot profile, exactly as the robot will receive it.
//!
//! # Behaviour
//! The trajectory is sampled at the robot's control period ([`CONTROL_PERIOD`]), whatever
//! period the response uses, from 0 to the first sample at or after its end. Each sample is
//! checked with the plan's [`ValidityChecker`] (the selected link model against the boxes
//! and the floor, and Franka's self-collision capsules), and against the profile's joint
//! ranges. Velocity, acceleration and jerk are the robot's own estimates, by the rules of
//! [`super::command_stream`] that the simulated Panda enforces too: backward differences of
//! the positions at 1 ms, with the robot at rest at the first sample before the motion and
//! holding the last one after it. The first sample that breaks a rule is reported with its
//! index, time, the rule and by how much. The check also keeps the smallest clearance from a box, from the floor
//! and between the self-collision capsules over every sample, so it runs to the end even
//! after a failure: the closest pairs it reports are those of the whole trajectory.
//!
//! The planner's checks and the time law make a failure impossible by construction (the arm
//! moves only on motion-checked segments, under limits with Franka's margins below the
//! robot's); this check is there so that a broken assumption is never returned as success.
//!
//! # Cost
//! One state check (forward kinematics, box clearance, self-clearance, floor) and a few
//! vector differences per millisecond of motion.

use super::CONTROL_PERIOD;
pub use super::command_stream::Quantity;
use super::command_stream::{CommandStream, HOLD_CYCLES, LimitBreach};
use super::timing::Trajectory;
use crate::collision::{Clearance, FloorClearance, Obstacles, SelfClearance};
use crate::planner::{Hazard, ValidityChecker};
use crate::robot::JointLimits;

/// A clearance and the sample where it was smallest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtSample<T> {
    pub value: T,
    pub sample: usize,
}

impl<T> AtSample<T> {
    /// The sample's time, s.
    pub fn t(&self) -> f64 {
        self.sample as f64 * CONTROL_PERIOD
    }
}

/// Which rule a sample broke.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Violation {
    /// The arm touches a box, itself or the floor.
    Collision(Hazard),
    /// A joint outside its range, or moving faster, accelerating or jerking more than its
    /// limit (1-based joint number, the value, the limit it breaks).
    Limit {
        quantity: Quantity,
        joint: usize,
        value: f64,
        limit: f64,
    },
}

impl From<LimitBreach> for Violation {
    fn from(breach: LimitBreach) -> Self {
        Violation::Limit {
            quantity: breach.quantity,
            joint: breach.joint,
            value: breach.value,
            limit: breach.limit,
        }
    }
}

/// The first sample that broke a rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failure {
    /// Index of the 1 ms sample; samples past the end are the robot holding the goal.
    pub sample: usize,
    pub violation: Violation,
}

impl Failure {
    /// The sample's time, s.
    pub fn t(&self) -> f64 {
        self.sample as f64 * CONTROL_PERIOD
    }

    /// The check's name on the wire: `collision`, `self_collision`, `floor`, `position`,
    /// `velocity`, `acceleration` or `jerk`.
    pub fn check(&self) -> &'static str {
        match self.violation {
            Violation::Collision(Hazard::Box(_)) => "collision",
            Violation::Collision(Hazard::SelfCollision(_)) => "self_collision",
            Violation::Collision(Hazard::Floor(_)) => "floor",
            Violation::Limit { quantity, .. } => quantity.as_str(),
        }
    }

    /// By how much the rule is broken: the penetration depth (m) of a contact, or how far
    /// the value lies beyond its limit.
    pub fn excess(&self) -> f64 {
        match self.violation {
            Violation::Collision(hazard) => -hazard.distance(),
            // A range is broken on one side, a rate limit by its magnitude.
            Violation::Limit {
                quantity: Quantity::Position,
                value,
                limit,
                ..
            } => (value - limit).abs(),
            Violation::Limit { value, limit, .. } => value.abs() - limit,
        }
    }
}

impl Failure {
    /// The failure in words, naming obstacles as `obstacles` does.
    pub fn describe<'a>(&'a self, obstacles: &'a Obstacles) -> DescribedFailure<'a> {
        DescribedFailure {
            failure: self,
            obstacles,
        }
    }
}

/// A failure with the names of its scene's obstacles ([`Failure::describe`]).
pub struct DescribedFailure<'a> {
    failure: &'a Failure,
    obstacles: &'a Obstacles,
}

impl std::fmt::Display for DescribedFailure<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let failure = self.failure;
        write!(f, "sample {} (t = {:.3} s): ", failure.sample, failure.t())?;
        match failure.violation {
            Violation::Collision(hazard) => write!(
                f,
                "the arm touches {}, {:.6} m deep",
                hazard.describe(self.obstacles),
                failure.excess()
            ),
            Violation::Limit {
                quantity,
                joint,
                value,
                limit,
            } => write!(
                f,
                "joint {joint} {} {value} {unit} is beyond the limit {limit} {unit} by {:.6}",
                quantity.as_str(),
                failure.excess(),
                unit = quantity.unit()
            ),
        }
    }
}

/// What the final check found.
#[derive(Debug, Clone, PartialEq)]
pub struct FinalCheck {
    /// 1 ms samples of the motion checked (the hold samples not counted).
    pub samples: usize,
    /// The closest link–box pair over the checked samples; `None` without boxes.
    pub min_clearance: Option<AtSample<Clearance>>,
    /// The closest pair of self-collision capsules.
    pub min_self_clearance: Option<AtSample<SelfClearance>>,
    /// The lowest link above the floor; `None` without a floor.
    pub min_floor_clearance: Option<AtSample<FloorClearance>>,
    /// The first sample that broke a rule; `None` when every sample passed.
    pub failure: Option<Failure>,
}

impl FinalCheck {
    pub fn passed(&self) -> bool {
        self.failure.is_none()
    }
}

fn keep_smaller<T: Copy>(
    best: &mut Option<AtSample<T>>,
    candidate: Option<T>,
    sample: usize,
    distance: impl Fn(&T) -> f64,
) {
    if let Some(value) = candidate
        && best
            .as_ref()
            .is_none_or(|b| distance(&value) < distance(&b.value))
    {
        *best = Some(AtSample { value, sample });
    }
}

/// Checks every 1 ms sample of `trajectory` ([`Trajectory::samples`] at the control period,
/// the command stream the robot client streams) with `checker` and against `limits`. The
/// caller bounds the count ([`Trajectory::commands`]).
pub fn final_check(
    trajectory: &Trajectory,
    checker: &ValidityChecker,
    limits: &JointLimits,
) -> FinalCheck {
    let commands = trajectory.samples(CONTROL_PERIOD);
    let samples = commands.len();
    let mut check = FinalCheck {
        samples,
        min_clearance: None,
        min_self_clearance: None,
        min_floor_clearance: None,
        failure: None,
    };
    // Before the motion the robot holds the start, at rest.
    let mut stream = CommandStream::at_rest(trajectory.start());
    for (sample, command) in commands.enumerate() {
        let q = command.position;
        let state = checker.check_state(&q);
        keep_smaller(&mut check.min_clearance, state.clearance, sample, |c| {
            c.distance
        });
        keep_smaller(
            &mut check.min_self_clearance,
            Some(state.self_clearance),
            sample,
            |c| c.distance,
        );
        keep_smaller(&mut check.min_floor_clearance, state.floor, sample, |c| {
            c.distance
        });
        if let Some(contact) = state.contact() {
            check.failure.get_or_insert(Failure {
                sample,
                violation: Violation::Collision(contact),
            });
        }
        if let Err(breach) = stream.command(&q, limits) {
            check.failure.get_or_insert(Failure {
                sample,
                violation: breach.into(),
            });
        }
    }
    // After it the robot holds the last command.
    for sample in samples..samples + HOLD_CYCLES {
        if let Err(breach) = stream.command(&stream.last(), limits) {
            check.failure.get_or_insert(Failure {
                sample,
                violation: breach.into(),
            });
        }
    }
    check
}
