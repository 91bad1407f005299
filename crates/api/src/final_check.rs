//! `diagnostics.final_check` of a plan response: what the dense check of the trajectory's
//! 1 ms samples found, in the shape `openapi/openapi.json` documents (`FinalCheck`).

use super::clearance::ClearanceReport;
use panda_planner_core::planner::PlanningProblem;
use panda_planner_core::trajectory::CONTROL_PERIOD;
use panda_planner_core::trajectory::final_check::{AtSample, FinalCheck, Violation};
use serde::Serialize;
use std::time::Duration;

/// A clearance and the 1 ms sample where it was smallest.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampleClearance {
    #[serde(flatten)]
    pub clearance: ClearanceReport,
    /// Index of the 1 ms sample.
    pub sample: usize,
    /// Its time, s.
    pub t: f64,
}

impl SampleClearance {
    fn new<T>(at: &AtSample<T>, report: ClearanceReport) -> Self {
        SampleClearance {
            clearance: report,
            sample: at.sample,
            t: at.t(),
        }
    }
}

/// The first sample that broke a rule.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FailureReport {
    pub sample: usize,
    pub t: f64,
    /// `collision`, `self_collision`, `floor`, `position`, `velocity`, `acceleration` or
    /// `jerk`.
    pub check: &'static str,
    /// By how much: the penetration depth (m) of a contact, or how far the value lies
    /// beyond its limit.
    pub excess: f64,
    /// For a limit: the 1-based joint, its value and the limit.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limit: Option<f64>,
    /// For a collision: what the arm touches.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact: Option<ClearanceReport>,
    /// The failure in words.
    pub message: String,
}

/// The final check's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FinalCheckReport {
    /// Whether every sample passed; when not, the plan's status is `final_check_failed`.
    pub passed: bool,
    /// 1 ms samples of the motion checked.
    pub samples: usize,
    /// Seconds between the checked samples: always the robot's 0.001.
    pub sample_period: f64,
    /// Time the check took, ms.
    pub time_ms: f64,
    /// The closest link–box pair over the whole trajectory.
    pub min_clearance: Option<SampleClearance>,
    /// The closest pair of self-collision capsules.
    pub min_self_clearance: Option<SampleClearance>,
    /// The lowest link above the floor, when there is one.
    pub min_floor_clearance: Option<SampleClearance>,
    pub failure: Option<FailureReport>,
}

impl FinalCheckReport {
    /// The report of `check` on a trajectory of `problem`.
    pub fn new(check: &FinalCheck, time: Duration, problem: &PlanningProblem) -> Self {
        let scene = problem.scene();
        let failure = check.failure.map(|failure| {
            let (joint, value, limit, contact) = match failure.violation {
                Violation::Collision(hazard) => (
                    None,
                    None,
                    None,
                    Some(ClearanceReport::contact(&hazard, scene)),
                ),
                Violation::Limit {
                    joint,
                    value,
                    limit,
                    ..
                } => (Some(joint), Some(value), Some(limit), None),
            };
            FailureReport {
                sample: failure.sample,
                t: failure.t(),
                check: failure.check(),
                excess: failure.excess(),
                joint,
                value,
                limit,
                contact,
                message: failure.describe(problem.checker().obstacles()).to_string(),
            }
        });
        FinalCheckReport {
            passed: check.passed(),
            samples: check.samples,
            sample_period: CONTROL_PERIOD,
            time_ms: time.as_secs_f64() * 1e3,
            min_clearance: check
                .min_clearance
                .as_ref()
                .map(|at| SampleClearance::new(at, ClearanceReport::of_box(&at.value, scene))),
            min_self_clearance: check
                .min_self_clearance
                .as_ref()
                .map(|at| SampleClearance::new(at, ClearanceReport::of_self(&at.value))),
            min_floor_clearance: check
                .min_floor_clearance
                .as_ref()
                .map(|at| SampleClearance::new(at, ClearanceReport::of_floor(&at.value))),
            failure,
        }
    }
}
