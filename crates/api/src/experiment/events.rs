//! The events of an experiment run, as `POST /v1/experiments` streams them (one SSE event
//! each: `experiment`, `cell`, `progress`, `summary`, `end`) and as `panda-planner
//! experiment --out` writes its cells.

use crate::map::MapSpec;
use crate::status::PlanStatus;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use utoipa::ToSchema;

/// `event: experiment`, first: the expanded experiment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ExperimentStart {
    /// Every cell of the experiment.
    pub total: usize,
    /// The first cell this stream runs.
    pub from_cell: usize,
    /// The cell this stream stops before (`total` unless `to_cell` was given).
    pub to_cell: usize,
    /// The expanded problems (random pairs drawn), by index.
    #[schema(inline)]
    pub problems: Vec<ExperimentProblem>,
    /// Each setting's grid values, by index.
    #[schema(value_type = Vec<Object>)]
    pub settings: Vec<BTreeMap<String, serde_json::Value>>,
    /// The seeds, by position.
    pub seeds: Vec<u64>,
}

/// One expanded problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ExperimentProblem {
    pub name: String,
    pub map: MapSpec,
    #[schema(value_type = crate::schema::JointValues)]
    pub start: Vec<f64>,
    #[schema(value_type = crate::schema::JointValues)]
    pub goal: Vec<f64>,
}

/// `event: cell` (`id:` the index): one finished cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct CellReport {
    pub index: usize,
    pub problem: usize,
    pub setting: usize,
    /// The seed itself, not its position.
    pub seed: u64,
    /// The setting's grid values.
    #[schema(value_type = Object)]
    pub values: BTreeMap<String, serde_json::Value>,
    pub status: PlanStatus,
    #[schema(value_type = crate::schema::MethodName)]
    pub planner: String,
    pub iterations: u64,
    pub random_walks: u32,
    #[schema(minimum = 0)]
    pub path_length: f64,
    #[schema(minimum = 0)]
    pub planning_time_ms: f64,
    #[schema(minimum = 0)]
    pub final_error: f64,
    /// `[row, ‖q − q_goal‖]` along the planner's path, at most 32 pairs.
    #[schema(value_type = Vec<Vec<f64>>)]
    pub convergence: Vec<(usize, f64)>,
    /// The cell's plan request without `map`, `start` and `goal`: with the problem's, it
    /// plans this cell again through `POST /v1/plan`.
    #[schema(value_type = Object)]
    pub request: serde_json::Value,
}

/// `event: progress`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ProgressReport {
    /// Cells before the next one to send, those skipped by `from_cell` included (`to_cell`
    /// when the stream is done).
    pub done: usize,
    pub total: usize,
    pub elapsed_ms: f64,
    /// Estimated from this stream's rate; null before its first cell.
    #[schema(required)]
    pub remaining_ms: Option<f64>,
}

/// `event: summary`: one setting over the cells of this stream.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct SettingSummary {
    pub setting: usize,
    #[schema(value_type = Object)]
    pub values: BTreeMap<String, serde_json::Value>,
    pub cells: usize,
    pub reached: usize,
    /// null without cells.
    #[schema(required)]
    pub reach_rate: Option<f64>,
    /// 95 % Wilson score interval of the reach rate; null without cells.
    #[schema(required, value_type = Option<Vec<f64>>)]
    pub reach_interval: Option<(f64, f64)>,
    /// Status → count.
    pub status_counts: BTreeMap<String, usize>,
    #[schema(required)]
    pub median_time_ms: Option<f64>,
    #[schema(required)]
    pub p95_time_ms: Option<f64>,
    /// Over the reached cells; null when none reached.
    #[schema(required)]
    pub median_path_length: Option<f64>,
    #[schema(required)]
    pub median_iterations: Option<f64>,
    #[schema(inline)]
    pub convergence: ConvergenceReport,
    #[schema(inline)]
    pub problems: Vec<ProblemReach>,
}

/// The convergence curve's median and quartiles over a setting's cells, on common rows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ConvergenceReport {
    pub rows: Vec<usize>,
    pub median: Vec<f64>,
    pub q1: Vec<f64>,
    pub q3: Vec<f64>,
}

/// A setting's reach rate on one problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ProblemReach {
    pub problem: usize,
    pub cells: usize,
    pub reached: usize,
    #[schema(required)]
    pub reach_rate: Option<f64>,
    #[schema(required, value_type = Option<Vec<f64>>)]
    pub reach_interval: Option<(f64, f64)>,
}

/// `event: end`, last.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, ToSchema)]
pub struct ExperimentEnd {
    /// The cell the stream stopped before: `to_cell`, else `total`.
    pub done: usize,
    pub total: usize,
    pub elapsed_ms: f64,
}
