//! Planning: the problem, the validity checker every planner shares, the termination value
//! polled each iteration, the outcome, and the planners themselves.
//!
//! The vocabulary follows OMPL: a [`PlanningProblem`] (scene, robot, start, goal) is solved
//! by a planner under a [`Termination`], consulting a [`ValidityChecker`], and produces an
//! [`Outcome`] whose [`Status`] says what ended it. The planners are the report's potential
//! field ([`apf`]), RRT-Connect ([`rrt`]) and the hybrid of the two ([`auto`]); a request
//! picks one through [`PlannerChoice`] and runs it as a [`Planner`].

pub mod apf;
pub mod auto;
pub mod choice;
pub mod motion;
pub mod outcome;
pub mod problem;
pub mod rrt;
pub mod shortcut;
pub mod simplify;
pub mod termination;
pub mod validity;

pub use choice::{Planner, PlannerChoice};
pub use outcome::{ClearanceAt, Diagnostics, Method, Outcome, Stage, StageKind, Status};
pub use problem::{PlanningProblem, ProblemError};
pub use termination::{StopReason, Termination};
pub use validity::{Blocked, CONTACT_MARGIN, CheckedState, Hazard, ValidityChecker};
