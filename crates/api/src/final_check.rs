//! `diagnostics.final_check` of a plan response: what the dense check of the trajectory's
//! 1 ms samples found, in the shape `openapi/openapi.json` documents (`FinalCheck`).

use super::clearance::ClearanceReport;
use panda_planner_core::planner::PlanningProblem;
use panda_planner_core::time_law::CONTROL_PERIOD;
use panda_planner_core::trajectory::final_check::{AtSample, FinalCheck, Violation};
use serde::Serialize;
use std::time::Duration;
use utoipa::openapi::RefOr;
use utoipa::openapi::schema::{ObjectBuilder, Schema, Type};
use utoipa::{PartialSchema, ToSchema};

/// A clearance and the 1 ms sample where it was smallest. Its schema is `Clearance`'s
/// without `path_index`, plus `sample` and `t` ([`crate::schema`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampleClearance {
    #[serde(flatten)]
    pub clearance: ClearanceReport,
    /// Index of the 1 ms sample.
    pub sample: usize,
    /// The sample's time, s.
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
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FailureReport {
    /// Index of the 1 ms sample (past the end: the robot holding the goal).
    pub sample: usize,
    #[schema(minimum = 0)]
    pub t: f64,
    /// The rule broken.
    #[schema(value_type = crate::schema::CheckName)]
    pub check: &'static str,
    /// By how much: the penetration depth (m) of a contact, or how far the value lies
    /// beyond its limit.
    pub excess: f64,
    /// For a limit: the joint, 1-based.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = usize, minimum = 1, maximum = 7)]
    pub joint: Option<usize>,
    /// For a limit: the joint's position, velocity, acceleration or jerk.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = f64)]
    pub value: Option<f64>,
    /// For a limit: the limit it breaks.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = f64)]
    pub limit: Option<f64>,
    /// For a collision: what the arm touches.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = ClearanceReport)]
    pub contact: Option<ClearanceReport>,
    /// The failure in words, e.g. `sample 412 (t = 0.412 s): joint 2 velocity 1.02 rad/s is
    /// beyond the limit 1 rad/s by 0.020000`.
    pub message: String,
}

/// The dense check run before any trajectory is returned: every 1 ms sample (whatever
/// `sample_period` the response uses) against the boxes and the floor with the plan's link
/// model, Franka's self-collision capsules, and every limit of the profile (position, and
/// velocity, acceleration and jerk by backward differences at 1 ms as the robot computes
/// them, holding the goal for three cycles after the end).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = FinalCheck)]
pub struct FinalCheckReport {
    /// Whether every sample passed; when not, `status` is `final_check_failed`.
    pub passed: bool,
    /// 1 ms samples of the motion checked.
    #[schema(minimum = 1)]
    pub samples: usize,
    /// Seconds between the checked samples: always the robot's 0.001.
    #[schema(schema_with = crate::schema::control_period)]
    pub sample_period: f64,
    /// Time the check took, ms.
    #[schema(minimum = 0)]
    pub time_ms: f64,
    /// The closest link–box pair over the whole trajectory and its clearance; null without
    /// boxes.
    #[schema(required)]
    pub min_clearance: Option<SampleClearance>,
    /// The closest pair of self-collision capsules over the whole trajectory.
    #[schema(required)]
    pub min_self_clearance: Option<SampleClearance>,
    /// The lowest link above the floor over the whole trajectory; null without a floor.
    #[schema(required)]
    pub min_floor_clearance: Option<SampleClearance>,
    /// The first sample that broke a rule; null when every sample passed.
    #[schema(required, inline)]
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

/// [`SampleClearance`] flattens a [`ClearanceReport`] that never has a `path_index`. The
/// derive would compose it as `allOf` with `Clearance`, which together with both sides'
/// `additionalProperties: false` would accept nothing; so this is `Clearance`'s object
/// without `path_index`, plus the sample.
impl PartialSchema for SampleClearance {
    fn schema() -> RefOr<Schema> {
        let RefOr::T(Schema::Object(mut object)) = ClearanceReport::schema() else {
            unreachable!("Clearance is an object schema")
        };
        object.properties.shift_remove("path_index");
        object.required.retain(|name| name != "path_index");
        let at = |schema_type, description| {
            ObjectBuilder::new()
                .schema_type(schema_type)
                .minimum(Some(0))
                .description(Some(description))
                .build()
        };
        object.properties.insert(
            "sample".into(),
            at(Type::Integer, "Index of the 1 ms sample.").into(),
        );
        object
            .properties
            .insert("t".into(), at(Type::Number, "The sample's time, s.").into());
        object.required.extend(["sample".into(), "t".into()]);
        object.description = Some("A clearance and the 1 ms sample where it was smallest.".into());
        Schema::Object(object).into()
    }
}

impl ToSchema for SampleClearance {}
