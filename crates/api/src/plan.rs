//! `POST /v1/plan` (and `panda-planner plan`): the request as it arrives, before
//! [`crate::convert`] validates it into a job. The robot client serialises the same types
//! to ask for a plan; an absent optional field stays absent.

use super::map::MapSpec;
use panda_planner_core::robot::CONTROL_POINT_COUNT;
use serde::{Deserialize, Serialize};
use utoipa::openapi::RefOr;
use utoipa::openapi::schema::{Array, ArrayBuilder, ObjectBuilder, OneOfBuilder, Schema, Type};
use utoipa::{PartialSchema, ToSchema};

/// A plan request as it arrives.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(examples(json!({
    "map": "map3",
    "start": [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707],
    "goal": [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707]
})))]
pub struct PlanRequest {
    /// The obstacles: a built-in map name (`GET /v1/maps`), inline boxes, the text of a
    /// course map file, posed objects (boxes, cylinders, spheres), or MoveIt collision
    /// objects. The object count (for collision objects, the primitive count) shares the box
    /// limit.
    pub map: MapSpec,
    /// Start configuration. Seven joint angles in radians, joint 1 first; each must lie
    /// inside the joint limits of `GET /v1/robot`.
    #[schema(value_type = crate::schema::JointConfiguration)]
    pub start: Vec<f64>,
    /// Goal configuration. Seven joint angles in radians, joint 1 first; each must lie
    /// inside the joint limits of `GET /v1/robot`.
    #[schema(value_type = crate::schema::JointConfiguration)]
    pub goal: Vec<f64>,
    /// Potential-field parameters (the lab report's symbols in brackets). Every one is
    /// optional; the defaults are listed and echoed in `diagnostics.params`.
    #[serde(default)]
    pub params: ParamsRequest,
    /// Seed of the random walks and of the sampling planner; the same seed and input give
    /// the same path. Default 0. `null` is the same as leaving it out.
    #[schema(maximum = 18446744073709551615_u64)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Best-of-N: plan this many seeds (`seed`, `seed + 1`, …) and answer the best plan
    /// that reached, by `best_by`; when none reached, the one that ended closest to the
    /// goal. `diagnostics.attempts` lists every attempt and the winning seed, which
    /// reproduces the answer when sent alone as `seed` with `attempts` 1. The attempts run
    /// at once on at most half the planning workers and share `timeout_ms`. At most the
    /// server's maximum (`PANDA_PLANNER_MAX_ATTEMPTS`, 16 by default); out of range: 422,
    /// detail `attempts = 0: must be between 1 and 16`. Default 1 (one plan, no
    /// `diagnostics.attempts`). `null` is the same as leaving it out.
    #[schema(minimum = 1, maximum = 16, default = 1)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attempts: Option<u32>,
    /// What makes one attempt's reached plan better than another's: `path_length` (the
    /// shorter `diagnostics.path_length`) or `duration` (the shorter trajectory, s). Ties
    /// go to the earlier attempt. Unknown names: 422, detail `best_by: unknown criterion
    /// "time" (expected one of path_length, duration)`. `null` is the same as leaving it
    /// out.
    #[schema(value_type = Option<crate::schema::BestByName>, inline, default = "path_length")]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub best_by: Option<String>,
    /// Deadline of the plan in milliseconds, counted from admission; at most the server's
    /// maximum (60000 by default). Default: the server's default (5000). `null` is the same
    /// as leaving it out.
    #[schema(minimum = 1, maximum = 60000)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub timeout_ms: Option<u64>,
    /// The planner. `apf`: the lab report's artificial potential field, unchanged.
    /// `rrt_connect`: RRT-Connect in joint space (seeded by `seed`), then random
    /// shortcutting. `auto`: the potential field first, handing over at its first local
    /// minimum instead of taking random walks; when it ends in `collision` or
    /// `local_minimum`, RRT-Connect from the start under the same deadline, then
    /// shortcutting. Unknown names: 422, detail `planner: unknown planner "rrt" (expected
    /// one of apf, rrt_connect, auto)`. `null` is the same as leaving it out.
    #[schema(value_type = Option<crate::schema::PlannerName>, inline, default = "auto")]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub planner: Option<String>,
    /// The arm's collision volumes. `segments`: the course's zero-thickness link segments
    /// (the default for `apf`). `capsules`: capsules around the segments sized from
    /// Franka's collision capsules in franka_description: 0.06 m on links 1 to 5, 0.05 m at
    /// the wrist, 0.04 m at the flange and across the hand. `meshes`: the Panda's collision
    /// meshes (example-robot-data's, as exact convex solids, fingers open), which contain
    /// the real arm and accept every pose they leave free; available when the service has
    /// loaded them from its assets directory, and then the default for `rrt_connect` and
    /// `auto` (else `capsules` is). Collision checks and every clearance in `diagnostics`
    /// use it; self-collision always uses Franka's capsules. Unknown names: 422, detail
    /// `link_model: unknown link model "capsule" (expected one of segments, capsules,
    /// meshes)`; `meshes` on a service without them: 422, detail `link_model: "meshes"
    /// needs the robot's collision meshes, which this service has not loaded (…)`. `null`
    /// is the same as leaving it out.
    #[schema(value_type = Option<crate::schema::LinkModelName>, inline)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub link_model: Option<String>,
    /// Metres added to the radius of every link of `link_model` (a safety margin, like
    /// franka_description's `safety_distance`); with `segments` it is the capsule radius of
    /// every link; with `meshes`, the distance every mesh must keep from obstacles and the
    /// floor (a pose is refused when a mesh comes within it). Default 0. Out of range: 422, detail `link_radius = 0.6: must be >= 0
    /// and <= 0.5`. `null` is the same as leaving it out.
    #[schema(minimum = 0, maximum = 0.5)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub link_radius: Option<f64>,
    /// Fraction of every joint's velocity limit the trajectory may use (MoveIt's
    /// max_velocity_scaling_factor). Out of range: 422, detail
    /// `max_velocity_scaling_factor = 0: must be > 0 and <= 1`. `null` is the same as
    /// leaving it out.
    #[schema(exclusive_minimum = 0, maximum = 1, default = 1)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_velocity_scaling_factor: Option<f64>,
    /// Fraction of every joint's acceleration and jerk limits the trajectory may use
    /// (MoveIt's max_acceleration_scaling_factor). Out of range: 422. `null` is the same as
    /// leaving it out.
    #[schema(exclusive_minimum = 0, maximum = 1, default = 1)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_acceleration_scaling_factor: Option<f64>,
    /// Seconds between the trajectory samples to include (`trajectory.samples`). Left out
    /// or `null`: no samples; the trajectory's waypoints and segments define it exactly.
    /// Out of range: 422, detail `sample_period = 0: must be between 0.0001 and 1
    /// (seconds)`.
    #[schema(minimum = 0.0001, maximum = 1)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample_period: Option<f64>,
    /// The robot profile to plan for: its joint ranges validate `start` and `goal` and bound
    /// the planners, and its velocity, acceleration and jerk limits time the trajectory and
    /// the final check. `panda`: Franka's FCI table for the Panda (joint 6 in [-0.0175,
    /// 3.7525]). `fr3`: Franka Research 3 with Franka's position-independent, conservative
    /// table (joint 6 in [0.8521, 4.2094], velocities 2, 1, 1.5, 1.25, 3, 1.5, 3 rad/s,
    /// acceleration 10 and jerk 5000 on every joint). Both share the Panda's kinematics.
    /// Unknown names: 422, detail `robot: unknown robot profile "ur5" (expected one of
    /// panda, fr3)`. `null` is the same as leaving it out.
    #[schema(value_type = Option<crate::schema::ProfileName>, inline, default = "panda")]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub robot: Option<String>,
    /// A ground plane below which no link may reach (no control point, and with `capsules`
    /// no capsule surface): `true` for the course's 0.05 m, `{"height": h}` for another
    /// height in [0, 0.14] m (up to just below the base column's fixed control point at
    /// 0.141 m), `false` for none. Absent or `null`: the server's setting
    /// (`PANDA_PLANNER_FLOOR`, no floor unless set). A start or goal that reaches it is
    /// refused (422, e.g. `start is below the floor: link joint7-end_effector reaches
    /// 0.0345 m below the floor at z = 0.05 m`), and planning avoids it like an obstacle.
    /// Out of range: 422, detail `floor.height: floor height -0.1 m: must be a finite
    /// number >= 0 and <= 0.14`.
    #[schema(inline)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub floor: Option<FloorSpec>,
}

/// The `floor` of a request.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[schema(examples(json!(true), json!({"height": 0.1})))]
#[serde(untagged, expecting = "true, false or an object {\"height\": metres}")]
pub enum FloorSpec {
    Enabled(bool),
    At(#[schema(inline)] FloorHeight),
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FloorHeight {
    /// Metres above the robot's base.
    #[schema(minimum = 0, maximum = 0.14)]
    pub height: f64,
}

/// A field strength on the wire: one number, or one per control point (its schema is in
/// [`crate::schema`]).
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
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ParamsRequest {
    /// α: joint-space length of one normalised gradient step, rad. Default 0.03. `null` is
    /// the same as leaving it out.
    #[schema(exclusive_minimum = 0, maximum = 1)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step_size: Option<f64>,
    /// ζ: attractive field strength. Default 1. One number for every control point, or 10
    /// numbers in the order of `GET /v1/robot` `control_points`. `null` is the same as
    /// leaving it out.
    #[schema(inline)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attractive_gain: Option<GainValue>,
    /// η: repulsive field strength. Default 0.001. One number for every control point, or
    /// 10 numbers in the order of `GET /v1/robot` `control_points`. `null` is the same as
    /// leaving it out.
    #[schema(inline)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub repulsive_gain: Option<GainValue>,
    /// ρ0: distance from a box within which it repels, m. Default 0.1. `null` is the same
    /// as leaving it out.
    #[schema(exclusive_minimum = 0, maximum = 10)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub influence_distance: Option<f64>,
    /// d: distance to a control point's goal position beyond which attraction is conic
    /// rather than parabolic, m. Default 0.2. `null` is the same as leaving it out.
    #[schema(exclusive_minimum = 0, maximum = 10)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub conic_threshold: Option<f64>,
    /// Joint-space distance to the goal that counts as reached, rad. Default 0.05. `null`
    /// is the same as leaving it out.
    #[schema(exclusive_minimum = 0, maximum = 10)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// Iteration cap. The deadline (`timeout_ms`), not the cap, bounds the work. Default
    /// 5000. `null` is the same as leaving it out.
    #[schema(minimum = 1, maximum = 1000000000)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_iterations: Option<u64>,
    /// ε of the local-minimum test: the last three steps all stayed within ε of the
    /// configuration before them, rad. 0 disables the test. Default 0.005. `null` is the
    /// same as leaving it out.
    #[schema(minimum = 0, maximum = 10)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub minimum_progress: Option<f64>,
    /// Largest per-joint change of one random walk, rad. Default 1. `null` is the same as
    /// leaving it out.
    #[schema(exclusive_minimum = 0, maximum = 6.3)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub walk_size: Option<f64>,
    /// Random walks allowed before a local minimum ends the plan. Default 50. `null` is the
    /// same as leaving it out.
    #[schema(maximum = 4294967295_u64)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_random_walks: Option<u32>,
}

/// A field strength ([`GainValue`]): one number ≥ 0 for every control point, or one per
/// control point in the order of `GET /v1/robot` `control_points`.
impl PartialSchema for GainValue {
    fn schema() -> RefOr<Schema> {
        let non_negative = || {
            ObjectBuilder::new()
                .schema_type(Type::Number)
                .minimum(Some(0.0))
                .build()
        };
        let per_point: Array = ArrayBuilder::new()
            .items(non_negative())
            .min_items(Some(CONTROL_POINT_COUNT))
            .max_items(Some(CONTROL_POINT_COUNT))
            .build();
        OneOfBuilder::new()
            .item(non_negative())
            .item(per_point)
            .into()
    }
}

impl ToSchema for GainValue {}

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
                "seed": 7, "attempts": 3, "best_by": "duration",
                "timeout_ms": 2000, "planner": "apf", "link_model": "capsules",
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
