//! What a planner returns: a status that says what ended the plan, the path, and the
//! diagnostics that explain it, including which planner produced the path and how the time
//! was split between the stages of the plan.

use super::termination::StopReason;
use super::validity::Hazard;
use crate::collision::{Clearance, Obstacles};
use crate::robot::JointVector;
use std::time::Duration;

/// What ended a plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Within the tolerance of the goal; the path ends exactly at the goal.
    Reached,
    /// The next step would have touched a box, the floor or the arm itself; the arm stopped
    /// before it.
    Collision,
    /// Stalled far from the goal and no random walk was left or could escape.
    LocalMinimum,
    /// The iteration cap was reached.
    MaxIterations,
    /// The deadline passed.
    Timeout,
    /// The caller cancelled the plan.
    Cancelled,
    /// The planner reached the goal, but the timed trajectory failed the final dense check
    /// (collision or a limit at a 1 ms sample); no trajectory is returned. Set after
    /// planning, by whoever times and checks the path, never by a planner.
    FinalCheckFailed,
}

impl From<StopReason> for Status {
    /// The status of a plan stopped from outside: by its deadline, or by its caller.
    fn from(reason: StopReason) -> Self {
        match reason {
            StopReason::Timeout => Status::Timeout,
            StopReason::Cancelled => Status::Cancelled,
        }
    }
}

impl Status {
    /// The status as the wire contract spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            Status::Reached => "reached",
            Status::Collision => "collision",
            Status::LocalMinimum => "local_minimum",
            Status::MaxIterations => "max_iterations",
            Status::Timeout => "timeout",
            Status::Cancelled => "cancelled",
            Status::FinalCheckFailed => "final_check_failed",
        }
    }
}

/// The planning method whose result an outcome reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The artificial potential field of the report.
    Apf,
    /// Bidirectional sampling in joint space, then shortcutting.
    RrtConnect,
}

impl Method {
    /// The method as the wire contract spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Apf => "apf",
            Method::RrtConnect => "rrt_connect",
        }
    }
}

/// A step of a plan that took time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StageKind {
    Apf,
    RrtConnect,
    /// Shortening a sampled path by straight, motion-checked joint-space shortcuts.
    Shortcut,
}

impl StageKind {
    /// The stage as the wire contract spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            StageKind::Apf => "apf",
            StageKind::RrtConnect => "rrt_connect",
            StageKind::Shortcut => "shortcut",
        }
    }
}

/// One stage of a plan: what ran, how it ended, its iterations and its time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stage {
    pub kind: StageKind,
    /// What ended the stage; for shortcutting, `Reached` when every attempt ran, otherwise
    /// what cut it short.
    pub status: Status,
    /// The stage's own iterations: potential-field steps, sampling rounds or shortcut
    /// attempts.
    pub iterations: u64,
    pub time: Duration,
}

/// A clearance and the path row where it occurred.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClearanceAt {
    pub clearance: Clearance,
    pub path_index: usize,
}

/// Why the plan ended as it did, and what it cost. The fields before `planner` describe the
/// run of the method that produced the path.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostics {
    pub iterations: u64,
    pub random_walks: u32,
    /// Joint-space distance to the goal of the planner's last own configuration (before the
    /// path is closed at the goal when reached).
    pub final_error: f64,
    /// The smallest link–box clearance over the path's rows, with the problem's link model;
    /// `None` in a scene without boxes.
    pub min_clearance: Option<ClearanceAt>,
    /// For `collision`: the contact the refused step would have made.
    pub contact: Option<Hazard>,
    /// Sum of joint-space distances between consecutive path rows, radians.
    pub path_length: f64,
    pub planning_time: Duration,
    pub seed: u64,
    /// The iteration cap of the method whose path this is.
    pub iteration_cap: u64,
    /// The method whose path this is.
    pub planner: Method,
    /// Every stage that ran, in order; their times add up to at most `planning_time`.
    pub stages: Vec<Stage>,
}

/// A planner's answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub status: Status,
    /// Every configuration the planner visited, start first.
    pub path: Vec<JointVector>,
    pub diagnostics: Diagnostics,
}

impl Outcome {
    /// Whether the planner already shortened its path (its last stage is the shortcut), so
    /// the path is final.
    pub fn is_shortened(&self) -> bool {
        self.diagnostics
            .stages
            .last()
            .is_some_and(|stage| stage.kind == StageKind::Shortcut)
    }

    /// The status said in words, e.g. "stopped: local minimum after 2 random walks", naming
    /// obstacles as `obstacles` does.
    pub fn summary(&self, obstacles: &Obstacles) -> String {
        let d = &self.diagnostics;
        if d.planner == Method::RrtConnect {
            return self.sampling_summary();
        }
        match self.status {
            Status::Reached => format!(
                "reached the goal after {} iterations and {} random walks",
                d.iterations, d.random_walks
            ),
            Status::Collision => match d.contact {
                Some(Hazard::Box(c)) => format!(
                    "stopped: link {} would touch {} after {} iterations",
                    c.part.name(),
                    obstacles.label(c.obstacle),
                    d.iterations
                ),
                Some(other) => format!(
                    "stopped: the arm would touch {} after {} iterations",
                    other.describe(obstacles),
                    d.iterations
                ),
                None => format!("stopped: collision after {} iterations", d.iterations),
            },
            Status::LocalMinimum => {
                format!(
                    "stopped: local minimum after {} random walks",
                    d.random_walks
                )
            }
            Status::MaxIterations => {
                format!("stopped: iteration cap of {} reached", d.iteration_cap)
            }
            Status::Timeout => {
                format!("stopped: deadline passed after {} iterations", d.iterations)
            }
            Status::Cancelled => format!("cancelled after {} iterations", d.iterations),
            Status::FinalCheckFailed => {
                "the planned path reached the goal but its trajectory failed the final check"
                    .to_string()
            }
        }
    }

    /// The summary of a sampled plan, saying first why the potential field gave way to it.
    fn sampling_summary(&self) -> String {
        let d = &self.diagnostics;
        let fallback = d
            .stages
            .iter()
            .find(|stage| stage.kind == StageKind::Apf)
            .map(|apf| format!("apf stopped ({}); ", apf.status.as_str()))
            .unwrap_or_default();
        let result = match self.status {
            Status::Reached => {
                format!(
                    "rrt_connect reached the goal after {} iterations",
                    d.iterations
                )
            }
            other => format!(
                "rrt_connect stopped ({}) after {} iterations",
                other.as_str(),
                d.iterations
            ),
        };
        fallback + &result
    }
}

/// Sum of joint-space distances between consecutive rows.
pub fn path_length(path: &[JointVector]) -> f64 {
    path.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}
