//! `POST /v1/plan` (and `panda-planner plan`): the request as it arrives, before
//! [`crate::convert`] validates it into a job.

use super::map::MapSpec;
use serde::{Deserialize, Serialize};

/// A plan request as it arrives.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanRequest {
    pub map: MapSpec,
    pub start: Vec<f64>,
    pub goal: Vec<f64>,
    #[serde(default)]
    pub params: ParamsRequest,
    pub seed: Option<u64>,
    pub timeout_ms: Option<u64>,
    /// `apf`, `rrt_connect` or `auto` (the default).
    pub planner: Option<String>,
    /// `segments` (the course's, default for `apf`) or `capsules` (the real arm's, default
    /// otherwise).
    pub link_model: Option<String>,
    /// Metres added to the radius of every link of the link model; 0 by default.
    pub link_radius: Option<f64>,
    /// Fraction of the velocity limits the trajectory uses, in (0, 1]; default 1.
    pub max_velocity_scaling_factor: Option<f64>,
    /// Fraction of the acceleration and jerk limits the trajectory uses, in (0, 1]; default 1.
    pub max_acceleration_scaling_factor: Option<f64>,
    /// Seconds between trajectory samples; default 0.001.
    pub sample_period: Option<f64>,
    /// The robot profile: `panda` (the default) or `fr3`.
    pub robot: Option<String>,
    /// The floor: `true` (at 0.05 m), `false` (none), or `{"height": metres}`; the server's
    /// setting when absent.
    pub floor: Option<FloorSpec>,
}

/// The `floor` of a request.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged, expecting = "true, false or an object {\"height\": metres}")]
pub enum FloorSpec {
    Enabled(bool),
    At(FloorHeight),
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FloorHeight {
    pub height: f64,
}

/// A field strength on the wire: one number, or one per control point.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(
    untagged,
    expecting = "a number or an array of 10 numbers (one per control point)"
)]
pub enum GainValue {
    Uniform(f64),
    PerPoint(Vec<f64>),
}

/// The planner parameters a request may override; every one has a default.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParamsRequest {
    pub step_size: Option<f64>,
    pub attractive_gain: Option<GainValue>,
    pub repulsive_gain: Option<GainValue>,
    pub influence_distance: Option<f64>,
    pub conic_threshold: Option<f64>,
    pub tolerance: Option<f64>,
    pub max_iterations: Option<u64>,
    pub minimum_progress: Option<f64>,
    pub walk_size: Option<f64>,
    pub max_random_walks: Option<u32>,
}
