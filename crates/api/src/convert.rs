//! Wire → core: parsing a request body and validating every value into a plan job.
//!
//! Each refusal names the field and the rule, in the order a reader would fix them: the
//! map, the joint vectors' lengths, the parameters, the timeout, the link model, the
//! trajectory options, the robot profile and the floor, then the start and goal against the
//! robot's limits, the scene and the arm itself.

use super::error::{ApiError, ErrorKind};
use super::map::MapSpec;
use super::plan::{FloorSpec, GainValue, ParamsRequest, PlanRequest};
use super::scene_objects::{collision_objects_scene, objects_scene};
use panda_planner_core::catalogue::{named_scene, named_scenes};
use panda_planner_core::collision::arm_meshes::LoadedMeshes;
use panda_planner_core::collision::link_model::MAX_MARGIN;
use panda_planner_core::collision::{LinkModel, LinkModelError, LinkShape};
use panda_planner_core::pipeline::PlanJob;
use panda_planner_core::planner::apf::{ApfParams, Gain};
use panda_planner_core::planner::rrt::RrtParams;
use panda_planner_core::planner::{Planner, PlannerChoice, PlanningProblem};
use panda_planner_core::robot::{CONTROL_POINT_COUNT, DOF, JointVector, RobotProfile};
use panda_planner_core::scene::{BoxObstacle, Floor, Scene, parse_map_file};
use panda_planner_core::time_law::Scaling;
use panda_planner_core::trajectory::TrajectoryOptions;
use std::time::Duration;

/// The default of the server's `--max-attempts`: most `attempts` of one best-of-N request.
pub const DEFAULT_MAX_ATTEMPTS: u32 = 16;

/// Service-wide bounds on what one request may ask for.
#[derive(Debug, Clone, PartialEq)]
pub struct RequestLimits {
    pub max_boxes: usize,
    pub default_timeout: Duration,
    pub max_timeout: Duration,
    /// The floor of a request that does not set `floor`; `None` (no floor) by default.
    pub default_floor: Option<Floor>,
    /// Most `attempts` of one best-of-N request.
    pub max_attempts: u32,
    /// The robot's collision meshes, when the service loaded them: what `link_model:
    /// "meshes"` needs, and then the default of the planners other than `apf`.
    pub arm_meshes: Option<LoadedMeshes>,
}

impl Default for RequestLimits {
    fn default() -> Self {
        RequestLimits {
            max_boxes: 1000,
            default_timeout: Duration::from_secs(5),
            max_timeout: Duration::from_secs(60),
            default_floor: None,
            max_attempts: DEFAULT_MAX_ATTEMPTS,
            arm_meshes: None,
        }
    }
}

/// Parses a plan request's JSON body; errors name the JSON path of the offending value.
pub fn parse_plan_request(body: &[u8]) -> Result<PlanRequest, ApiError> {
    parse_json_body(body)
}

/// Parses any request's JSON body into `T`; a refusal is a malformed body naming the JSON
/// path of the offending value.
pub(crate) fn parse_json_body<T: serde::de::DeserializeOwned>(body: &[u8]) -> Result<T, ApiError> {
    let deserializer = &mut serde_json::Deserializer::from_slice(body);
    serde_path_to_error::deserialize(deserializer).map_err(|err| {
        let path = err.path().to_string();
        let detail = if path == "." {
            err.inner().to_string()
        } else {
            format!("{path}: {}", err.inner())
        };
        ApiError::new(ErrorKind::MalformedBody, detail)
    })
}

/// Validates a parsed request into the job the pipeline runs.
pub fn plan_job(request: PlanRequest, limits: &RequestLimits) -> Result<PlanJob, ApiError> {
    let scene = scene(&request.map, limits.max_boxes)?;
    let start = joint_vector("start", &request.start)?;
    let goal = joint_vector("goal", &request.goal)?;
    let choice = planner_choice(request.planner.as_deref())?;
    let planner = Planner::new(choice, apf_params(&request.params)?, RrtParams::default())
        .map_err(|e| ApiError::invalid(e.to_string()))?;
    let timeout = timeout(request.timeout_ms, limits)?;
    let link_model = link_model(
        choice,
        request.link_model.as_deref(),
        request.link_radius,
        limits.arm_meshes,
    )?;
    let trajectory = TrajectoryOptions {
        scaling: Scaling {
            velocity: request.max_velocity_scaling_factor.unwrap_or(1.0),
            acceleration: request.max_acceleration_scaling_factor.unwrap_or(1.0),
        },
        sample_period: request.sample_period,
    };
    trajectory
        .validate()
        .map_err(|e| ApiError::invalid(e.to_string()))?;
    let robot = robot_profile("robot", request.robot.as_deref())?;
    let scene = scene.with_floor(floor(request.floor.as_ref(), limits.default_floor)?);
    let problem = PlanningProblem::new(robot, scene, link_model, start, goal)
        .map_err(|e| ApiError::invalid(e.to_string()))?;
    Ok(PlanJob {
        problem,
        planner,
        seed: request.seed.unwrap_or(0),
        timeout,
        trajectory,
    })
}

/// Resolves the `map` field into a scene of at most `max_boxes` obstacles (boxes, objects or
/// primitives of collision objects; the object count is checked before, the primitive count
/// after conversion).
pub fn scene(map: &MapSpec, max_boxes: usize) -> Result<Scene, ApiError> {
    let scene = match map {
        MapSpec::Name(name) => match named_scene(name) {
            Some(named) => named.scene(),
            None => {
                let known: Vec<&str> = named_scenes().map(|named| named.name()).collect();
                return Err(ApiError::invalid(format!(
                    "map: unknown built-in map {name:?} (built-in maps: {})",
                    known.join(", ")
                )));
            }
        },
        MapSpec::Text(text) => {
            parse_map_file(&text.text).map_err(|e| ApiError::invalid(format!("map.text: {e}")))?
        }
        MapSpec::Boxes(inline) => {
            check_box_count(inline.boxes.len(), max_boxes, "boxes")?;
            let boxes = inline
                .boxes
                .iter()
                .enumerate()
                .map(|(i, values)| inline_box(i, values));
            Scene::new(boxes.collect::<Result<_, _>>()?)
        }
        MapSpec::Objects(inline) => {
            check_box_count(inline.objects.len(), max_boxes, "objects")?;
            objects_scene(&inline.objects)?
        }
        MapSpec::CollisionObjects(inline) => {
            check_box_count(
                inline.collision_objects.len(),
                max_boxes,
                "collision objects",
            )?;
            collision_objects_scene(&inline.collision_objects)?
        }
    };
    let noun = match map {
        MapSpec::CollisionObjects(_) => "primitives",
        MapSpec::Objects(_) => "objects",
        _ => "boxes",
    };
    check_box_count(scene.obstacles.len(), max_boxes, noun)?;
    Ok(scene)
}

fn check_box_count(count: usize, max_boxes: usize, noun: &str) -> Result<(), ApiError> {
    if count > max_boxes {
        return Err(ApiError::invalid(format!(
            "map: {count} {noun} is more than the limit of {max_boxes}"
        )));
    }
    Ok(())
}

fn inline_box(index: usize, values: &[f64]) -> Result<BoxObstacle, ApiError> {
    let bounds: [f64; 6] = values.try_into().map_err(|_| {
        ApiError::invalid(format!(
            "map.boxes[{index}]: expected 6 values [x_min, y_min, z_min, x_max, y_max, z_max], got {}",
            values.len()
        ))
    })?;
    BoxObstacle::from_bounds(bounds)
        .map_err(|e| ApiError::invalid(format!("map.boxes[{index}]: {e}")))
}

/// Seven joint values, or an error naming the field and the count.
pub fn joint_vector(field: &str, values: &[f64]) -> Result<JointVector, ApiError> {
    if values.len() != DOF {
        return Err(ApiError::invalid(format!(
            "{field}: expected {DOF} joint values, got {}",
            values.len()
        )));
    }
    Ok(JointVector::from_column_slice(values))
}

fn gain(field: &str, value: &Option<GainValue>, default: Gain) -> Result<Gain, ApiError> {
    match value {
        None => Ok(default),
        Some(GainValue::Uniform(g)) => Ok(Gain::Uniform(*g)),
        Some(GainValue::PerPoint(values)) => {
            let per_point: [f64; CONTROL_POINT_COUNT] = values.as_slice().try_into().map_err(|_| {
                ApiError::invalid(format!(
                    "params.{field}: expected {CONTROL_POINT_COUNT} values (one per control point), got {}",
                    values.len()
                ))
            })?;
            Ok(Gain::PerPoint(per_point))
        }
    }
}

/// The request's parameters over the defaults (ranges are checked by the planner).
pub fn apf_params(request: &ParamsRequest) -> Result<ApfParams, ApiError> {
    let d = ApfParams::default();
    Ok(ApfParams {
        step_size: request.step_size.unwrap_or(d.step_size),
        attractive_gain: gain(
            "attractive_gain",
            &request.attractive_gain,
            d.attractive_gain,
        )?,
        repulsive_gain: gain("repulsive_gain", &request.repulsive_gain, d.repulsive_gain)?,
        influence_distance: request.influence_distance.unwrap_or(d.influence_distance),
        conic_threshold: request.conic_threshold.unwrap_or(d.conic_threshold),
        tolerance: request.tolerance.unwrap_or(d.tolerance),
        max_iterations: request.max_iterations.unwrap_or(d.max_iterations),
        minimum_progress: request.minimum_progress.unwrap_or(d.minimum_progress),
        walk_size: request.walk_size.unwrap_or(d.walk_size),
        max_random_walks: request.max_random_walks.unwrap_or(d.max_random_walks),
    })
}

fn timeout(timeout_ms: Option<u64>, limits: &RequestLimits) -> Result<Duration, ApiError> {
    let Some(ms) = timeout_ms else {
        return Ok(limits.default_timeout);
    };
    let max_ms = limits.max_timeout.as_millis();
    if ms == 0 || u128::from(ms) > max_ms {
        return Err(ApiError::invalid(format!(
            "timeout_ms = {ms}: must be between 1 and {max_ms}"
        )));
    }
    Ok(Duration::from_millis(ms))
}

fn planner_choice(name: Option<&str>) -> Result<PlannerChoice, ApiError> {
    let Some(name) = name else {
        return Ok(PlannerChoice::default());
    };
    PlannerChoice::from_name(name).ok_or_else(|| {
        let known: Vec<&str> = PlannerChoice::ALL.iter().map(|c| c.as_str()).collect();
        ApiError::invalid(format!(
            "planner: unknown planner {name:?} (expected one of {})",
            known.join(", ")
        ))
    })
}

/// The named link shape (by default the planner's), widened by `link_radius`; the meshes
/// only when the service loaded them.
fn link_model(
    choice: PlannerChoice,
    name: Option<&str>,
    radius: Option<f64>,
    meshes: Option<LoadedMeshes>,
) -> Result<LinkModel, ApiError> {
    let shape = match name {
        None => choice.default_link_shape(meshes.is_some()),
        Some(name) => LinkShape::from_name(name).ok_or_else(|| {
            let known: Vec<&str> = LinkShape::ALL.iter().map(|s| s.as_str()).collect();
            ApiError::invalid(format!(
                "link_model: unknown link model {name:?} (expected one of {})",
                known.join(", ")
            ))
        })?,
    };
    let radius = radius.unwrap_or(0.0);
    let model = match (shape, meshes) {
        (LinkShape::Meshes, Some(meshes)) => LinkModel::with_meshes(meshes, radius),
        _ => LinkModel::new(shape, radius),
    };
    model.map_err(|error| match error {
        LinkModelError::Margin(_) => ApiError::invalid(format!(
            "link_radius = {radius}: must be >= 0 and <= {MAX_MARGIN}"
        )),
        LinkModelError::MeshesNotLoaded => ApiError::invalid(
            "link_model: \"meshes\" needs the robot's collision meshes, which this service has \
             not loaded (install them with scripts/dashboard-assets.sh into its assets \
             directory); use \"capsules\"",
        ),
    })
}

/// The robot profile named in `field`, `panda` when it names none.
pub fn robot_profile(field: &str, name: Option<&str>) -> Result<RobotProfile, ApiError> {
    let Some(name) = name else {
        return Ok(RobotProfile::panda());
    };
    RobotProfile::from_name(name).ok_or_else(|| {
        ApiError::invalid(format!(
            "{field}: unknown robot profile {name:?} (expected one of {})",
            RobotProfile::NAMES.join(", ")
        ))
    })
}

/// The request's floor, or the server's when the request does not say.
pub(crate) fn floor(
    spec: Option<&FloorSpec>,
    default: Option<Floor>,
) -> Result<Option<Floor>, ApiError> {
    match spec {
        None => Ok(default),
        Some(FloorSpec::Enabled(false)) => Ok(None),
        Some(FloorSpec::Enabled(true)) => Ok(Some(Floor::COURSE)),
        Some(FloorSpec::At(at)) => Floor::new(at.height)
            .map(Some)
            .map_err(|e| ApiError::invalid(format!("floor.height: {e}"))),
    }
}
