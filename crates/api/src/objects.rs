//! The two posed-primitive forms of `map`: `{"objects": [...]}` (this service's own) and
//! `{"collision_objects": [...]}` (`moveit_msgs/CollisionObject` as rosbridge writes it), as
//! they arrive. [`crate::scene_objects`] validates both into the same core scene.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// `{"objects": [...]}`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct InlineObjects {
    /// The obstacles; the count shares the server's box limit.
    pub objects: Vec<ObjectSpec>,
}

/// One object: a `box` (`size`), a `cylinder` (`height`, `radius`, axis along the object's
/// z) or a `sphere` (`radius`), centred at `position`, turned by `orientation` (x, y, z, w;
/// identity when absent); metres, robot base frame. Written (by `GET /v1/maps/{name}`)
/// without the fields its type does not use.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    /// What messages and diagnostics call the object; its index when absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub id: Option<String>,
    #[serde(rename = "type")]
    #[schema(value_type = crate::schema::ObjectType, inline)]
    pub kind: String,
    /// For `box`: edge lengths along the object's x, y, z, each > 0.
    #[schema(value_type = Option<crate::schema::Vector3>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub size: Option<Vec<f64>>,
    /// For `cylinder`: its length along the object's z, > 0.
    #[schema(exclusive_minimum = 0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    /// For `cylinder` and `sphere`, > 0.
    #[schema(exclusive_minimum = 0)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radius: Option<f64>,
    /// The centre, metres, robot base frame.
    #[schema(value_type = crate::schema::Vector3)]
    pub position: Vec<f64>,
    /// A quaternion `[x, y, z, w]`, the identity when absent; refused when zero, not finite or
    /// its norm is farther than 1e-3 from 1, normalised otherwise.
    #[schema(value_type = Option<crate::schema::Quaternion>)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orientation: Option<Vec<f64>>,
}

/// `{"collision_objects": [...]}`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct InlineCollisionObjects {
    /// The objects; their primitives share the server's box limit.
    pub collision_objects: Vec<CollisionObjectMsg>,
}

/// `moveit_msgs/CollisionObject`, field for field. Geometry comes from `pose`, `primitives`
/// and `primitive_poses`; `meshes` and `planes` must be empty; `type` (the object-recognition
/// key), `header.stamp` and the subframes do not change the geometry and are accepted as
/// they are.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct CollisionObjectMsg {
    #[serde(default)]
    pub header: Header,
    pub pose: Option<PoseMsg>,
    #[serde(default)]
    pub id: String,
    /// `object_recognition_msgs/ObjectType`; ignored.
    #[serde(rename = "type", default)]
    pub object_type: Option<ObjectTypeMsg>,
    #[serde(default)]
    pub primitives: Vec<SolidPrimitiveMsg>,
    #[serde(default)]
    pub primitive_poses: Vec<PoseMsg>,
    /// Must be empty: meshes are not supported.
    #[serde(default)]
    #[schema(value_type = Vec<Object>, max_items = 0)]
    pub meshes: Vec<serde_json::Value>,
    #[serde(default)]
    pub mesh_poses: Vec<PoseMsg>,
    /// Must be empty: planes are not supported.
    #[serde(default)]
    #[schema(value_type = Vec<Object>, max_items = 0)]
    pub planes: Vec<serde_json::Value>,
    #[serde(default)]
    pub plane_poses: Vec<PoseMsg>,
    #[serde(default)]
    pub subframe_names: Vec<String>,
    #[serde(default)]
    pub subframe_poses: Vec<PoseMsg>,
    /// `ADD` (0), the only operation a scene document can mean; absent is `ADD`.
    pub operation: Option<i64>,
}

/// `object_recognition_msgs/ObjectType`: a database key, which does not change the geometry.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ObjectTypeMsg {
    #[serde(default)]
    pub key: String,
    #[serde(default)]
    pub db: String,
}

/// `std_msgs/Header`.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// The planning frame or the robot's base: empty, `world` or `panda_link0`.
    #[serde(default)]
    #[schema(value_type = crate::schema::FrameName)]
    pub frame_id: String,
    /// Ignored.
    pub stamp: Option<Stamp>,
    /// ROS 1's sequence number, a `uint32` as in the message.
    #[schema(value_type = Option<i64>, minimum = 0, maximum = 4294967295_u64)]
    pub seq: Option<u32>,
}

/// A header's time, as ROS 2's `builtin_interfaces/Time` (`sec`, `nanosec`) or ROS 1's
/// `time` (`secs`, `nsecs`) is written; read and ignored.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Stamp {
    /// ROS 2's seconds, an `int32`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sec: Option<i32>,
    /// ROS 2's nanoseconds, a `uint32`.
    #[schema(value_type = Option<i64>, minimum = 0, maximum = 4294967295_u64)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nanosec: Option<u32>,
    /// ROS 1's seconds, a `uint32`.
    #[schema(value_type = Option<i64>, minimum = 0, maximum = 4294967295_u64)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub secs: Option<u32>,
    /// ROS 1's nanoseconds, a `uint32`.
    #[schema(value_type = Option<i64>, minimum = 0, maximum = 4294967295_u64)]
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nsecs: Option<u32>,
}

/// `geometry_msgs/Pose`; a missing part is the origin or the identity.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PoseMsg {
    #[serde(default)]
    pub position: PointMsg,
    pub orientation: Option<QuaternionMsg>,
}

/// `geometry_msgs/Point`.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct PointMsg {
    #[serde(default)]
    pub x: f64,
    #[serde(default)]
    pub y: f64,
    #[serde(default)]
    pub z: f64,
}

/// `geometry_msgs/Quaternion`.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct QuaternionMsg {
    #[serde(default)]
    pub x: f64,
    #[serde(default)]
    pub y: f64,
    #[serde(default)]
    pub z: f64,
    #[serde(default)]
    pub w: f64,
}

/// `shape_msgs/SolidPrimitive`: `type` as the constant's number (BOX = 1, SPHERE = 2,
/// CYLINDER = 3, CONE = 4) or its name, `dimensions` in the message's order.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SolidPrimitiveMsg {
    #[serde(rename = "type")]
    pub kind: PrimitiveType,
    #[serde(default)]
    pub dimensions: Vec<f64>,
    /// ROS 2's polygon of a prism; ignored (prisms are refused by `type`).
    #[serde(default)]
    #[schema(value_type = Option<Object>)]
    pub polygon: Option<serde_json::Value>,
}

/// A `SolidPrimitive.type`: the number or the constant's name.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(
    untagged,
    expecting = "a SolidPrimitive type: 1 to 5 or BOX, SPHERE, CYLINDER, CONE"
)]
pub enum PrimitiveType {
    Number(i64),
    Name(String),
}
