//! The answer to `POST /v1/plan` (and `panda-planner plan`): the document a plan's result
//! ([`panda_planner_core::pipeline::PlanResult`]) becomes.

use super::attempts_report::AttemptsReport;
use super::clearance::ClearanceReport;
use super::final_check::FinalCheckReport;
use super::plan::GainValue;
use super::status::PlanStatus;
use super::trajectory::TrajectoryReport;
use panda_planner_core::pipeline::{PlanJob, PlanResult};
use panda_planner_core::planner::apf::{ApfParams, Gain};
use serde::Serialize;
use std::time::Duration;
use utoipa::ToSchema;

/// The parameters the plan ran with.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct EffectiveParams {
    /// α: joint-space length of one normalised gradient step, rad.
    #[schema(exclusive_minimum = 0, maximum = 1)]
    pub step_size: f64,
    /// ζ: attractive field strength, one number or one per control point.
    pub attractive_gain: GainValue,
    /// η: repulsive field strength, one number or one per control point.
    pub repulsive_gain: GainValue,
    /// ρ0: distance from a box within which it repels, m.
    #[schema(exclusive_minimum = 0, maximum = 10)]
    pub influence_distance: f64,
    /// d: distance to a control point's goal position beyond which attraction is conic
    /// rather than parabolic, m.
    #[schema(exclusive_minimum = 0, maximum = 10)]
    pub conic_threshold: f64,
    /// Joint-space distance to the goal that counts as reached, rad.
    #[schema(exclusive_minimum = 0, maximum = 10)]
    pub tolerance: f64,
    /// Iteration cap. The deadline (`timeout_ms`), not the cap, bounds the work.
    #[schema(minimum = 1, maximum = 1000000000)]
    pub max_iterations: u64,
    /// ε of the local-minimum test: the last three steps all stayed within ε of the
    /// configuration before them, rad. 0 disables the test.
    #[schema(minimum = 0, maximum = 10)]
    pub minimum_progress: f64,
    /// Largest per-joint change of one random walk, rad.
    #[schema(exclusive_minimum = 0, maximum = 6.3)]
    pub walk_size: f64,
    /// Random walks allowed before a local minimum ends the plan.
    #[schema(maximum = 4294967295_u64)]
    pub max_random_walks: u32,
}

fn gain_value(gain: &Gain) -> GainValue {
    match gain {
        Gain::Uniform(g) => GainValue::Uniform(*g),
        Gain::PerPoint(g) => GainValue::PerPoint(g.to_vec()),
    }
}

impl From<&ApfParams> for EffectiveParams {
    fn from(p: &ApfParams) -> Self {
        EffectiveParams {
            step_size: p.step_size,
            attractive_gain: gain_value(&p.attractive_gain),
            repulsive_gain: gain_value(&p.repulsive_gain),
            influence_distance: p.influence_distance,
            conic_threshold: p.conic_threshold,
            tolerance: p.tolerance,
            max_iterations: p.max_iterations,
            minimum_progress: p.minimum_progress,
            walk_size: p.walk_size,
            max_random_walks: p.max_random_walks,
        }
    }
}

/// How the path was shortened for the response.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PathRows {
    /// Rows the planner produced.
    #[schema(minimum = 1)]
    pub total: usize,
    /// Rows in `path`.
    #[schema(minimum = 1)]
    pub returned: usize,
    /// Whether rows were dropped (the first and last are always kept).
    pub thinned: bool,
}

/// One stage of a plan and its share of the time.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct StageReport {
    #[schema(value_type = crate::schema::StageName, inline)]
    pub stage: &'static str,
    /// What ended the stage; for `shortcut`, `reached` when every attempt ran.
    #[schema(value_type = crate::schema::StageStatus)]
    pub status: &'static str,
    /// Potential-field steps, sampling rounds or shortcut attempts.
    pub iterations: u64,
    #[schema(minimum = 0)]
    pub time_ms: f64,
}

/// Wall time of each stage of the request, ms.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct StageTimesReport {
    /// Parsing and validating the request; null when the caller did not measure it.
    #[schema(required, minimum = 0)]
    pub validation_ms: Option<f64>,
    /// The planner's whole run, its own shortcutting included (`stages` splits it).
    #[schema(minimum = 0)]
    pub planning_ms: f64,
    /// The trajectory stage's path shortening.
    #[schema(minimum = 0)]
    pub shortcut_ms: f64,
    /// The time law, the 1 ms command count and the samples asked for.
    #[schema(minimum = 0)]
    pub timing_ms: f64,
    /// The final 1 ms check (also `final_check.time_ms`).
    #[schema(minimum = 0)]
    pub final_check_ms: f64,
}

/// How the plan ran: its planner and stages, and what it found.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct DiagnosticsReport {
    /// The planner that produced the path (with `auto`, `apf` when the potential field
    /// reached the goal or stopped for a reason sampling cannot fix, otherwise
    /// `rrt_connect`). The fields from `iterations` to `contact` describe that planner's
    /// run.
    #[schema(value_type = crate::schema::MethodName)]
    pub planner: &'static str,
    /// Every stage that ran, in order, and its share of the time; the times add up to at
    /// most `planning_time_ms`.
    #[schema(inline)]
    pub stages: Vec<StageReport>,
    pub iterations: u64,
    pub random_walks: u32,
    /// Joint-space distance to the goal of the planner's last own configuration, rad.
    #[schema(minimum = 0)]
    pub final_error: f64,
    /// Smallest link–box clearance over the path's rows (`kind` is `box`), with the plan's
    /// link model; null in a scene without boxes.
    #[schema(required)]
    pub min_clearance: Option<ClearanceReport>,
    /// For `collision`: the contact the refused step would have made: a box, the arm itself
    /// or the floor.
    #[schema(required)]
    pub contact: Option<ClearanceReport>,
    /// Sum of joint-space distances between consecutive rows, rad.
    #[schema(minimum = 0)]
    pub path_length: f64,
    #[schema(minimum = 0)]
    pub planning_time_ms: f64,
    pub seed: u64,
    /// The link model the plan was checked with.
    #[schema(value_type = crate::schema::LinkModelName)]
    pub link_model: &'static str,
    /// Metres added to every link's radius (with `meshes`: the distance every mesh keeps).
    #[schema(minimum = 0)]
    pub link_radius: f64,
    /// The floor's height, metres, when the plan had one.
    #[schema(required, minimum = 0)]
    pub floor: Option<f64>,
    #[schema(inline)]
    pub params: EffectiveParams,
    /// The final dense check of the trajectory; null when there is no trajectory to check
    /// (the plan did not reach, or the path could not be timed).
    #[schema(required)]
    pub final_check: Option<FinalCheckReport>,
    /// Where the request's time went, stage by stage. Serialising the answer comes after it
    /// is written; the service reports it in the `Server-Timing` header.
    #[schema(inline)]
    pub stage_times: StageTimesReport,
    /// For a request with `attempts` above 1: every attempt that ran and the winning seed
    /// (this answer's `seed`); null otherwise.
    #[schema(required)]
    pub attempts: Option<AttemptsReport>,
}

/// The answer to a plan request that ran.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PlanResponse {
    /// What ended the plan. `reached`: within the tolerance, the path ends exactly at the
    /// goal, and its trajectory passed the final check. `collision`: the next step would
    /// have touched a box, the arm itself or the floor, and the arm stopped before it.
    /// `local_minimum`: stalled far from the goal with no random walk left or able to
    /// escape. `max_iterations`, `timeout` (the deadline passed; the partial path is
    /// returned), `cancelled`. `final_check_failed`: the planner reached the goal but a 1 ms
    /// sample of the timed trajectory broke a rule (collision, self-collision, floor or a
    /// limit of the profile); `trajectory` is null, `trajectory_error` and
    /// `diagnostics.final_check.failure` say which sample, which check and by how much.
    pub status: PlanStatus,
    /// The robot profile the plan and its trajectory were made for; `panda-stream` refuses
    /// to stream it to a robot of another profile.
    #[schema(value_type = crate::schema::ProfileName)]
    pub robot: &'static str,
    /// The status in words, e.g. `stopped: local minimum after 2 random walks`.
    pub message: String,
    /// Configurations visited, start first, thinned to at most the server's row limit
    /// (first and last always kept).
    #[schema(value_type = Vec<crate::schema::JointValues>, inline, min_items = 1)]
    pub path: Vec<[f64; 7]>,
    #[schema(inline)]
    pub path_rows: PathRows,
    /// One per row of `path`: the joint-space distance to the goal ‖q − goal‖ in rad, the
    /// measure of `tolerance` and `final_error`.
    #[schema(value_type = Vec<crate::schema::NonNegative>, inline, min_items = 1)]
    pub path_distance_to_goal: Vec<f64>,
    /// One per row of `path`: the arm's clearance from the nearest box in metres with the
    /// plan's link model (≤ 0 is contact); `null` in a scene without boxes.
    #[schema(min_items = 1)]
    pub path_clearance: Vec<Option<f64>>,
    /// Present for every `reached` plan; null otherwise.
    #[schema(required)]
    pub trajectory: Option<TrajectoryReport>,
    /// Why `trajectory` is null, e.g. `no trajectory: the plan ended with status
    /// local_minimum`, or for a reached plan whose trajectory would take the robot more than
    /// 120000 commands: `no trajectory: the 150.200 s trajectory needs 150201 commands at
    /// 1 ms, more than the limit of 120000; raise the scaling factors` (and likewise for
    /// more than 120000 samples at the requested `sample_period`). Null when there is a
    /// trajectory.
    #[schema(required)]
    pub trajectory_error: Option<String>,
    #[schema(inline)]
    pub diagnostics: DiagnosticsReport,
}

impl PlanResponse {
    /// The document of `result`, the result of running `job`.
    pub fn new(job: &PlanJob, result: &PlanResult) -> Self {
        let problem = &job.problem;
        let d = &result.outcome.diagnostics;
        let (trajectory, trajectory_error) = match &result.trajectory {
            Ok(timed) => (
                Some(TrajectoryReport::new(
                    &timed.trajectory,
                    timed.sampled.as_ref(),
                )),
                None,
            ),
            Err(reason) => (None, Some(reason.clone())),
        };
        PlanResponse {
            status: result.status.into(),
            robot: problem.robot().name,
            message: result.message.clone(),
            path: result.rows.iter().map(|row| row.q.into()).collect(),
            path_rows: PathRows {
                total: result.outcome.path.len(),
                returned: result.rows.len(),
                thinned: result.rows.len() < result.outcome.path.len(),
            },
            path_distance_to_goal: result.rows.iter().map(|r| r.distance_to_goal).collect(),
            path_clearance: result.rows.iter().map(|r| r.clearance).collect(),
            trajectory,
            trajectory_error,
            diagnostics: DiagnosticsReport {
                planner: d.planner.as_str(),
                stages: d
                    .stages
                    .iter()
                    .map(|stage| StageReport {
                        stage: stage.kind.as_str(),
                        status: stage.status.as_str(),
                        iterations: stage.iterations,
                        time_ms: stage.time.as_secs_f64() * 1e3,
                    })
                    .collect(),
                iterations: d.iterations,
                random_walks: d.random_walks,
                final_error: d.final_error,
                min_clearance: d
                    .min_clearance
                    .as_ref()
                    .map(|c| ClearanceReport::at(c, problem.scene())),
                contact: d
                    .contact
                    .as_ref()
                    .map(|c| ClearanceReport::contact(c, problem.scene())),
                path_length: d.path_length,
                planning_time_ms: d.planning_time.as_secs_f64() * 1e3,
                seed: d.seed,
                link_model: problem.link_model().shape().as_str(),
                link_radius: problem.link_model().margin(),
                floor: problem.scene().floor.map(|f| f.height()),
                params: EffectiveParams::from(job.planner.apf_params()),
                final_check: result
                    .final_check
                    .as_ref()
                    .map(|run| FinalCheckReport::new(&run.check, run.time, problem)),
                stage_times: StageTimesReport {
                    validation_ms: None,
                    planning_ms: ms(result.times.planning),
                    shortcut_ms: ms(result.times.shortcut),
                    timing_ms: ms(result.times.timing),
                    final_check_ms: ms(result.times.final_check),
                },
                attempts: None,
            },
        }
    }

    /// This answer with the time its request took to parse and validate.
    pub fn with_validation_time(mut self, validation: Duration) -> Self {
        self.diagnostics.stage_times.validation_ms = Some(ms(validation));
        self
    }
}

fn ms(duration: Duration) -> f64 {
    duration.as_secs_f64() * 1e3
}
