//! Wire → core for the posed-primitive map forms: `objects` and MoveIt's
//! `collision_objects`, both into the same core [`Scene`] of named obstacles.
//!
//! Each refusal names the object (`map.objects[2] ("shelf")`, or its index alone when it has
//! no id) and the field and rule, e.g. `map.objects[2] ("shelf").orientation: quaternion norm
//! 0.5 is not within 1e-3 of 1`.
//!
//! MoveIt's form is composed as MoveIt's planning scene composes it: each primitive's pose in
//! the base frame is the object's `pose` ∘ the primitive's pose (an absent pose is the
//! identity; an all-zero quaternion is the identity, as MoveIt reads it; otherwise the
//! quaternion must be within 1e-3 of unit length, and is normalised by the same constructor
//! as an `objects` entry's). Composing with an object pose that only translates leaves the
//! primitive's rotation untouched and adds the translations, so a MoveIt document and the
//! `objects` document that lists the composed positions and the same quaternions are the same
//! scene bit for bit.

use super::error::ApiError;
use super::objects::{CollisionObjectMsg, ObjectSpec, PoseMsg, PrimitiveType, SolidPrimitiveMsg};
use super::schema::FRAMES;
use nalgebra::Isometry3;
use panda_planner_core::scene::{Cylinder, Obstacle, Pose, Scene, Sphere, pose};

const IDENTITY: [f64; 4] = [0.0, 0.0, 0.0, 1.0];

/// How a refusal names object `index`: `map.objects[2] ("shelf")` or `map.objects[2]`.
fn name(form: &str, index: usize, id: Option<&str>) -> String {
    match id {
        Some(id) => format!("map.{form}[{index}] ({id:?})"),
        None => format!("map.{form}[{index}]"),
    }
}

fn three(field: &str, values: &[f64], what: &str) -> Result<[f64; 3], String> {
    values
        .try_into()
        .map_err(|_| format!("{field}: expected 3 values {what}, got {}", values.len()))
}

/// `map.objects`: one obstacle per entry.
pub fn objects_scene(objects: &[ObjectSpec]) -> Result<Scene, ApiError> {
    let obstacles = objects
        .iter()
        .enumerate()
        .map(|(index, spec)| {
            object(spec)
                .map(|obstacle| (spec.id.clone(), obstacle))
                .map_err(|rule| {
                    ApiError::invalid(format!(
                        "{}.{rule}",
                        name("objects", index, spec.id.as_deref())
                    ))
                })
        })
        .collect::<Result<_, _>>()?;
    Ok(Scene::objects(obstacles))
}

/// One `objects` entry; the error is `field: rule`.
fn object(spec: &ObjectSpec) -> Result<Obstacle, String> {
    let position = three("position", &spec.position, "[x, y, z]")?;
    let orientation: [f64; 4] = match &spec.orientation {
        None => IDENTITY,
        Some(values) => values.as_slice().try_into().map_err(|_| {
            format!(
                "orientation: expected 4 values [x, y, z, w], got {}",
                values.len()
            )
        })?,
    };
    let at = pose(position, orientation).map_err(|e| e.to_string())?;
    let unexpected = |field: &str, present: bool| {
        if present {
            Err(format!(
                "{field}: a {} takes {}, not {field}",
                spec.kind,
                match spec.kind.as_str() {
                    "box" => "size",
                    "cylinder" => "height and radius",
                    _ => "radius",
                }
            ))
        } else {
            Ok(())
        }
    };
    let required = |field: &str, value: Option<f64>| {
        value.ok_or_else(|| format!("{field}: a {} needs {field}", spec.kind))
    };
    let obstacle = match spec.kind.as_str() {
        "box" => {
            unexpected("height", spec.height.is_some())?;
            unexpected("radius", spec.radius.is_some())?;
            let size = spec
                .size
                .as_deref()
                .ok_or_else(|| "size: a box needs size [x, y, z]".to_string())?;
            Obstacle::posed_box(three("size", size, "[x, y, z]")?, at)
        }
        "cylinder" => {
            unexpected("size", spec.size.is_some())?;
            let (height, radius) = (
                required("height", spec.height)?,
                required("radius", spec.radius)?,
            );
            Cylinder::new(height, radius, at).map(Obstacle::Cylinder)
        }
        "sphere" => {
            unexpected("size", spec.size.is_some())?;
            unexpected("height", spec.height.is_some())?;
            Sphere::new(required("radius", spec.radius)?, position).map(Obstacle::Sphere)
        }
        other => {
            return Err(format!(
                "type: unknown type {other:?} (expected one of box, cylinder, sphere)"
            ));
        }
    };
    obstacle.map_err(|e| e.to_string())
}

/// `map.collision_objects`: one obstacle per primitive, each named by its object's id.
pub fn collision_objects_scene(objects: &[CollisionObjectMsg]) -> Result<Scene, ApiError> {
    let mut obstacles = Vec::new();
    for (index, message) in objects.iter().enumerate() {
        let id = (!message.id.is_empty()).then_some(message.id.as_str());
        let refuse = |rule: String| {
            ApiError::invalid(format!("{}.{rule}", name("collision_objects", index, id)))
        };
        for primitive in collision_object(message).map_err(refuse)? {
            obstacles.push((id.map(str::to_string), primitive));
        }
    }
    Ok(Scene::objects(obstacles))
}

/// One `CollisionObject`'s primitives; the error is `field: rule`.
fn collision_object(message: &CollisionObjectMsg) -> Result<Vec<Obstacle>, String> {
    let frame = message.header.frame_id.as_str();
    if !FRAMES.contains(&frame) {
        return Err(format!(
            "header.frame_id: frame {frame:?} is not the robot's base (expected \"\", \"world\" or \"panda_link0\")"
        ));
    }
    if let Some(operation) = message.operation
        && operation != 0
    {
        return Err(format!(
            "operation: {operation} is not ADD (0); a scene lists the objects to add"
        ));
    }
    for (field, count) in [
        ("meshes", message.meshes.len()),
        ("planes", message.planes.len()),
    ] {
        if count > 0 {
            return Err(format!(
                "{field}: meshes are not supported; approximate with primitives"
            ));
        }
    }
    if message.primitive_poses.len() != message.primitives.len() {
        return Err(format!(
            "primitive_poses: {} poses for {} primitives (MoveIt needs one pose per primitive)",
            message.primitive_poses.len(),
            message.primitives.len()
        ));
    }
    let object_pose = match &message.pose {
        None => Isometry3::identity(),
        Some(p) => pose_msg(p).map_err(|rule| format!("pose.{rule}"))?,
    };
    message
        .primitives
        .iter()
        .zip(&message.primitive_poses)
        .enumerate()
        .map(|(k, (primitive, primitive_pose))| {
            let local =
                pose_msg(primitive_pose).map_err(|rule| format!("primitive_poses[{k}].{rule}"))?;
            solid_primitive(primitive, &(object_pose * local))
                .map_err(|rule| format!("primitives[{k}].{rule}"))
        })
        .collect()
}

/// A `geometry_msgs/Pose` as MoveIt reads it: the all-zero quaternion is the identity; any
/// other must be within 1e-3 of unit length (MoveIt normalises any; a far-off one is refused
/// here as a likely mistake).
fn pose_msg(message: &PoseMsg) -> Result<Pose, String> {
    let p = &message.position;
    let orientation = match &message.orientation {
        None => IDENTITY,
        Some(q) if [q.x, q.y, q.z, q.w] == [0.0; 4] => IDENTITY,
        Some(q) => [q.x, q.y, q.z, q.w],
    };
    pose([p.x, p.y, p.z], orientation).map_err(|e| e.to_string())
}

/// One `SolidPrimitive` at `at` (base frame); the error is `field: rule`.
fn solid_primitive(primitive: &SolidPrimitiveMsg, at: &Pose) -> Result<Obstacle, String> {
    let kind = match &primitive.kind {
        PrimitiveType::Number(n) => *n,
        PrimitiveType::Name(name) => match name.to_ascii_uppercase().as_str() {
            "BOX" => 1,
            "SPHERE" => 2,
            "CYLINDER" => 3,
            "CONE" => 4,
            "PRISM" => 5,
            _ => {
                return Err(format!(
                    "type: unknown SolidPrimitive type {name:?} (expected BOX, SPHERE, CYLINDER or CONE)"
                ));
            }
        },
    };
    let (name, count, order) = match kind {
        1 => ("BOX", 3, "[x, y, z]"),
        2 => ("SPHERE", 1, "[radius]"),
        3 => ("CYLINDER", 2, "[height, radius]"),
        4 | 5 => {
            return Err(format!(
                "type: {} is not supported; approximate with primitives (box, sphere, cylinder)",
                if kind == 4 { "CONE" } else { "PRISM" }
            ));
        }
        other => {
            return Err(format!(
                "type: unknown SolidPrimitive type {other} (expected 1 BOX, 2 SPHERE or 3 CYLINDER)"
            ));
        }
    };
    let d = &primitive.dimensions;
    if d.len() != count {
        return Err(format!(
            "dimensions: a {name} takes {count} dimensions {order}, got {}",
            d.len()
        ));
    }
    let obstacle = match kind {
        1 => Obstacle::posed_box([d[0], d[1], d[2]], *at),
        2 => Sphere::new(d[0], at.translation.vector.into()).map(Obstacle::Sphere),
        _ => Cylinder::new(d[0], d[1], *at).map(Obstacle::Cylinder),
    };
    obstacle.map_err(|e| format!("dimensions: {e}"))
}
