//! The experiment document as it arrives: problems, a grid of parameter values, seeds and
//! the values fixed for every cell.

use crate::map::MapSpec;
use crate::plan::{FloorSpec, GainValue, ParamsRequest};
use serde::de::Error as _;
use serde::{Deserialize, Deserializer, Serialize};
use utoipa::openapi::RefOr;
use utoipa::openapi::schema::{ArrayBuilder, ObjectBuilder, OneOfBuilder, Schema, Type};
use utoipa::{PartialSchema, ToSchema};

/// Most seeds a document may ask for.
pub const MAX_SEEDS: usize = 1000;

/// An experiment: every problem planned with every setting of the grid and every seed.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(examples(json!({
    "problems": [
        {"course_pair": "map3-demo"},
        {"map": "map2", "start": [0.0, 0.4, 0.0, -2.5, 0.0, 2.7, 0.707],
         "goal": [1.9, 1.57, -1.57, -1.57, 1.57, 1.57, 0.707]},
        {"random_pairs": 20, "map": "map1"}
    ],
    "grid": {"step_size": [0.01, 0.03], "attractive_gain": ["scalar", "increasing", "gaussian"]},
    "seeds": 5,
    "timeout_ms": 2000,
    "planner": "apf"
})))]
pub struct ExperimentRequest {
    /// The problems, each a course pair, a start and goal on a map, or seeded random pairs
    /// on a map (which expand into that many problems in place).
    #[schema(min_items = 1)]
    pub problems: Vec<ProblemSpec>,
    /// Parameter → the values to try; the settings are the product of the lists.
    pub grid: GridSpec,
    /// A count `N` (seeds 0 to N − 1) or a list of seeds. Default 1 (seed 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(inline)]
    pub seeds: Option<SeedsSpec>,
    /// Every cell's deadline in milliseconds, as in a plan request.
    #[schema(minimum = 1, maximum = 60000)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timeout_ms: Option<u64>,
    /// Potential-field parameters fixed for every cell, as in a plan request.
    #[serde(default, skip_serializing_if = "params_are_empty")]
    pub params: ParamsRequest,
    /// Fixed for every cell, as in a plan request.
    #[schema(value_type = Option<crate::schema::PlannerName>, inline)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub planner: Option<String>,
    /// Fixed for every cell, as in a plan request.
    #[schema(value_type = Option<crate::schema::LinkModelName>, inline)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link_model: Option<String>,
    /// Fixed for every cell, as in a plan request.
    #[schema(minimum = 0, maximum = 0.5)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link_radius: Option<f64>,
    /// Fixed for every cell, as in a plan request.
    #[schema(value_type = Option<crate::schema::ProfileName>, inline)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    /// Fixed for every cell, as in a plan request.
    #[schema(inline)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub floor: Option<FloorSpec>,
    /// Fixed for every cell, as in a plan request.
    #[schema(exclusive_minimum = 0, maximum = 1)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_velocity_scaling_factor: Option<f64>,
    /// Fixed for every cell, as in a plan request.
    #[schema(exclusive_minimum = 0, maximum = 1)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_acceleration_scaling_factor: Option<f64>,
    /// Fixed for every cell, as in a plan request.
    #[schema(minimum = 0.0001, maximum = 1)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_period: Option<f64>,
}

fn params_are_empty(params: &ParamsRequest) -> bool {
    *params == ParamsRequest::default()
}

/// One entry of `problems`: told apart by its key (`course_pair`, `random_pairs`, or
/// neither for a start and goal on a map).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(untagged)]
pub enum ProblemSpec {
    CoursePair(#[schema(inline)] CoursePairProblem),
    RandomPairs(#[schema(inline)] RandomPairsProblem),
    Pair(#[schema(inline)] PairProblem),
}

/// A course pair of `GET /v1/course-pairs`, on its map.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CoursePairProblem {
    /// The pair's name, e.g. `map3-demo`.
    pub course_pair: String,
}

/// `random_pairs` seeded random valid start/goal pairs on `map`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RandomPairsProblem {
    /// How many pairs to draw.
    #[schema(minimum = 1, maximum = 1000)]
    pub random_pairs: u32,
    /// The map, in any form a plan request's `map` takes.
    pub map: MapSpec,
    /// Seed of the pair sampler (not of the plans). Default 0.
    #[schema(maximum = 18446744073709551615_u64)]
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

/// A start and goal on a map.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PairProblem {
    /// A label for tables; default `problems[i]`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The map, in any form a plan request's `map` takes.
    pub map: MapSpec,
    #[schema(value_type = crate::schema::JointConfiguration)]
    pub start: Vec<f64>,
    #[schema(value_type = crate::schema::JointConfiguration)]
    pub goal: Vec<f64>,
}

enum Form {
    CoursePair,
    RandomPairs,
    Pair,
}

impl<'de> Deserialize<'de> for ProblemSpec {
    /// Picks the form by its key, so an error speaks of that form's fields rather than
    /// saying no form matched.
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let value = serde_json::Value::deserialize(deserializer)?;
        let Some(object) = value.as_object() else {
            return Err(D::Error::custom(
                "expected an object: {\"course_pair\": ...}, {\"map\", \"start\", \"goal\"} or {\"random_pairs\": N, \"map\": ...}",
            ));
        };
        let form = if object.contains_key("course_pair") {
            Form::CoursePair
        } else if object.contains_key("random_pairs") {
            Form::RandomPairs
        } else {
            Form::Pair
        };
        let parsed = match form {
            Form::CoursePair => {
                serde_path_to_error::deserialize(value).map(ProblemSpec::CoursePair)
            }
            Form::RandomPairs => {
                serde_path_to_error::deserialize(value).map(ProblemSpec::RandomPairs)
            }
            Form::Pair => serde_path_to_error::deserialize(value).map(ProblemSpec::Pair),
        };
        parsed.map_err(|e| {
            let path = e.path().to_string();
            if path == "." {
                D::Error::custom(e.inner())
            } else {
                D::Error::custom(format!("{path}: {}", e.inner()))
            }
        })
    }
}

/// `seeds`: a count or a list.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(
    untagged,
    expecting = "a count of seeds (1 to 1000) or a list of seeds"
)]
pub enum SeedsSpec {
    /// Seeds 0 to N − 1.
    Count(u64),
    /// These seeds, in this order.
    List(Vec<u64>),
}

/// A count of seeds (1 to 1000), or a list of 1 to 1000 seeds.
impl PartialSchema for SeedsSpec {
    fn schema() -> RefOr<Schema> {
        let seed = || {
            ObjectBuilder::new()
                .schema_type(Type::Integer)
                .minimum(Some(0.0))
                .maximum(Some(u64::MAX as f64))
        };
        let count = seed().minimum(Some(1.0)).maximum(Some(MAX_SEEDS as f64));
        let list = ArrayBuilder::new()
            .items(seed())
            .min_items(Some(1))
            .max_items(Some(MAX_SEEDS));
        OneOfBuilder::new().item(count).item(list).into()
    }
}

impl ToSchema for SeedsSpec {}

/// A gain shape of the report's §3.1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum ShapeName {
    Scalar,
    Increasing,
    Gaussian,
}

/// A shape with its own base strength.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ScaledShape {
    pub shape: ShapeName,
    /// The base strength `b` of the shape.
    #[schema(minimum = 0)]
    pub scale: f64,
}

/// One value of a gain in the grid: as in a plan request (a number or 10), or a shape
/// (`scalar`, `increasing`, `gaussian`) of the default strength or of `scale`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(
    untagged,
    expecting = "a number, 10 numbers, \"scalar\", \"increasing\", \"gaussian\" or {\"shape\": ..., \"scale\": number}"
)]
pub enum GainChoice {
    Value(#[schema(inline)] GainValue),
    Shape(#[schema(inline)] ShapeName),
    Scaled(#[schema(inline)] ScaledShape),
}

/// The grid: each key a parameter (a `params` key without `params.`, or a plan request's
/// option), each value a non-empty list. Settings are numbered in the product's order, the
/// keys in this order, the last varying fastest.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1)]
    pub step_size: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1, inline)]
    pub attractive_gain: Option<Vec<GainChoice>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1, inline)]
    pub repulsive_gain: Option<Vec<GainChoice>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1)]
    pub influence_distance: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1)]
    pub conic_threshold: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1)]
    pub tolerance: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1)]
    pub max_iterations: Option<Vec<u64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1)]
    pub minimum_progress: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1)]
    pub walk_size: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1)]
    pub max_random_walks: Option<Vec<u32>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1, value_type = Option<Vec<crate::schema::PlannerName>>)]
    pub planner: Option<Vec<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1, value_type = Option<Vec<crate::schema::LinkModelName>>)]
    pub link_model: Option<Vec<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1)]
    pub link_radius: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1, value_type = Option<Vec<crate::schema::ProfileName>>)]
    pub robot: Option<Vec<String>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1, inline)]
    pub floor: Option<Vec<FloorSpec>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1)]
    pub max_velocity_scaling_factor: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1)]
    pub max_acceleration_scaling_factor: Option<Vec<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schema(min_items = 1)]
    pub sample_period: Option<Vec<f64>>,
}
