//! `POST /v1/plan` (and `panda-planner plan`): the request as it arrives, before
//! [`crate::convert`] validates it into a job. The robot client serialises the same types
//! to ask for a plan; an absent optional field stays absent.

use super::map::MapSpec;
use serde::{Deserialize, Serialize};

/// A plan request as it arrives.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct PlanRequest {
    pub map: MapSpec,
    pub start: Vec<f64>,
    pub goal: Vec<f64>,
    #[serde(default)]
    pub params: ParamsRequest,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timeout_ms: Option<u64>,
    /// `apf`, `rrt_connect` or `auto` (the default).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planner: Option<String>,
    /// `segments` (the course's, default for `apf`) or `capsules` (the real arm's, default
    /// otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub link_model: Option<String>,
    /// Metres added to the radius of every link of the link model; 0 by default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub link_radius: Option<f64>,
    /// Fraction of the velocity limits the trajectory uses, in (0, 1]; default 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_velocity_scaling_factor: Option<f64>,
    /// Fraction of the acceleration and jerk limits the trajectory uses, in (0, 1]; default 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_acceleration_scaling_factor: Option<f64>,
    /// Seconds between trajectory samples; default 0.001.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample_period: Option<f64>,
    /// The robot profile: `panda` (the default) or `fr3`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    /// The floor: `true` (at 0.05 m), `false` (none), or `{"height": metres}`; the server's
    /// setting when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floor: Option<FloorSpec>,
}

/// The `floor` of a request.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged, expecting = "true, false or an object {\"height\": metres}")]
pub enum FloorSpec {
    Enabled(bool),
    At(FloorHeight),
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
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
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ParamsRequest {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step_size: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attractive_gain: Option<GainValue>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub repulsive_gain: Option<GainValue>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub influence_distance: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub conic_threshold: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_iterations: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub minimum_progress: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub walk_size: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_random_walks: Option<u32>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    /// Parses `document` as a request, serialises it, and parses that again.
    fn round_trip(document: serde_json::Value) -> (PlanRequest, serde_json::Value, PlanRequest) {
        let parsed: PlanRequest = serde_json::from_value(document).unwrap();
        let serialised = serde_json::to_value(&parsed).unwrap();
        let reparsed = serde_json::from_value(serialised.clone()).unwrap();
        (parsed, serialised, reparsed)
    }

    #[test]
    fn a_minimal_request_serialises_without_its_absent_fields() {
        let q = [0.0, -1.0, 0.0, -2.0, 0.0, 1.57, 0.0];
        let (parsed, serialised, reparsed) =
            round_trip(json!({"map": "map1", "start": q, "goal": q}));
        assert_eq!(reparsed, parsed);
        assert_eq!(
            serialised,
            json!({"map": "map1", "start": q, "goal": q, "params": {}})
        );
    }

    #[test]
    fn every_field_and_form_survives_a_round_trip() {
        let q = [0.1, -1.0, 0.2, -2.0, 0.3, 1.57, 0.785];
        let gains = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0];
        let documents = [
            json!({
                "map": {"boxes": [[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]]},
                "start": q, "goal": q,
                "params": {"step_size": 0.02, "attractive_gain": gains, "repulsive_gain": 0.5,
                           "influence_distance": 0.1, "conic_threshold": 0.2,
                           "tolerance": 0.01, "max_iterations": 5000,
                           "minimum_progress": 1e-4, "walk_size": 0.3, "max_random_walks": 4},
                "seed": 7, "timeout_ms": 2000, "planner": "apf", "link_model": "capsules",
                "link_radius": 0.01, "max_velocity_scaling_factor": 0.5,
                "max_acceleration_scaling_factor": 0.25, "sample_period": 0.004,
                "robot": "fr3", "floor": {"height": 0.05},
            }),
            json!({"map": {"text": "block 0 0 0 1 1 1\n"}, "start": q, "goal": q,
                   "params": {}, "floor": false}),
            json!({"map": "map2", "start": q, "goal": q, "params": {}, "floor": true}),
        ];
        for document in documents {
            let (parsed, serialised, reparsed) = round_trip(document.clone());
            assert_eq!(reparsed, parsed, "{document}");
            assert_eq!(serialised, document, "the same JSON back");
        }
    }
}
