//! The answer to `POST /v1/plan` (and `panda-planner plan`): the document a plan's result
//! ([`panda_planner_core::pipeline::PlanResult`]) becomes.

use super::clearance::ClearanceReport;
use super::final_check::FinalCheckReport;
use super::plan::GainValue;
use super::status::PlanStatus;
use super::trajectory::TrajectoryReport;
use panda_planner_core::pipeline::{PlanJob, PlanResult};
use panda_planner_core::planner::apf::{ApfParams, Gain};
use serde::Serialize;

/// The parameters a plan actually ran with.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EffectiveParams {
    pub step_size: f64,
    pub attractive_gain: GainValue,
    pub repulsive_gain: GainValue,
    pub influence_distance: f64,
    pub conic_threshold: f64,
    pub tolerance: f64,
    pub max_iterations: u64,
    pub minimum_progress: f64,
    pub walk_size: f64,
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
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathRows {
    /// Rows the planner produced.
    pub total: usize,
    /// Rows in `path`.
    pub returned: usize,
    /// Whether rows were dropped (the first and last are always kept).
    pub thinned: bool,
}

/// One stage of a plan and its share of the time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageReport {
    pub stage: &'static str,
    pub status: &'static str,
    pub iterations: u64,
    pub time_ms: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiagnosticsReport {
    /// The planner whose path this is (`apf` or `rrt_connect`).
    pub planner: &'static str,
    pub stages: Vec<StageReport>,
    pub iterations: u64,
    pub random_walks: u32,
    pub final_error: f64,
    pub min_clearance: Option<ClearanceReport>,
    pub contact: Option<ClearanceReport>,
    pub path_length: f64,
    pub planning_time_ms: f64,
    pub seed: u64,
    pub link_model: &'static str,
    pub link_radius: f64,
    /// The floor's height, metres, when the plan had one.
    pub floor: Option<f64>,
    pub params: EffectiveParams,
    /// The dense check of the trajectory's 1 ms samples; `null` when there is no
    /// trajectory to check.
    pub final_check: Option<FinalCheckReport>,
}

/// The answer to a plan request that ran.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanResponse {
    pub status: PlanStatus,
    /// The robot profile the plan and its trajectory were made for.
    pub robot: &'static str,
    /// The status in words, e.g. "stopped: local minimum after 2 random walks".
    pub message: String,
    pub path: Vec<[f64; 7]>,
    pub path_rows: PathRows,
    /// Per row of `path`: the joint-space distance to the goal, ‖q − goal‖ in rad (the
    /// measure of `tolerance` and `final_error`).
    pub path_distance_to_goal: Vec<f64>,
    /// Per row of `path`: the arm's clearance from the nearest box in metres with the plan's
    /// link model; `null` in a scene without boxes.
    pub path_clearance: Vec<Option<f64>>,
    /// The timed motion of a `reached` plan; `null` otherwise, with `trajectory_error` saying
    /// why.
    pub trajectory: Option<TrajectoryReport>,
    pub trajectory_error: Option<String>,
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
                    timed.trajectory.waypoints(),
                    &timed.sampled,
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
            },
        }
    }
}
