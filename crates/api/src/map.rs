//! The `map` field of a plan request and the map documents of `GET /v1/maps`.

use super::object_documents::object_specs;
use super::objects::{InlineCollisionObjects, InlineObjects, ObjectSpec};
use panda_planner_core::catalogue::{NamedScene, named_scenes};
use serde::de::{DeserializeOwned, Error as _};
use serde::{Deserialize, Deserializer, Serialize};
use serde_json::Value;
use utoipa::ToSchema;

/// Which obstacles to plan among: a built-in map's name, inline boxes, course map text, posed
/// objects, or MoveIt collision objects.
///
/// A map object's form is the one of `boxes`, `text`, `objects` and `collision_objects` it
/// holds, so an error inside it names its path (`map: objects[2].radius: invalid type`)
/// instead of only saying that no form matched.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(untagged)]
pub enum MapSpec {
    /// A built-in map name (`GET /v1/maps`): a course map such as `map3` or a lab example such
    /// as `lab-shelf`. Unknown names are refused with 422.
    #[schema(examples("map3", "lab-shelf"))]
    Name(String),
    Boxes(#[schema(inline)] InlineBoxes),
    Text(#[schema(inline)] InlineText),
    Objects(#[schema(inline)] InlineObjects),
    CollisionObjects(#[schema(inline)] InlineCollisionObjects),
}

const MAP_FORMS: &str = "a built-in map name, {\"boxes\": [...]}, {\"text\": \"...\"}, \
                         {\"objects\": [...]} or {\"collision_objects\": [...]}";

impl<'de> Deserialize<'de> for MapSpec {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        match Value::deserialize(deserializer)? {
            Value::String(name) => Ok(MapSpec::Name(name)),
            Value::Object(fields) => {
                let form = ["boxes", "text", "objects", "collision_objects"]
                    .into_iter()
                    .find(|key| fields.contains_key(*key))
                    .ok_or_else(|| D::Error::custom(format!("expected {MAP_FORMS}")))?;
                let document = Value::Object(fields);
                match form {
                    "boxes" => map_form(document, MapSpec::Boxes),
                    "text" => map_form(document, MapSpec::Text),
                    "objects" => map_form(document, MapSpec::Objects),
                    _ => map_form(document, MapSpec::CollisionObjects),
                }
                .map_err(D::Error::custom)
            }
            other => Err(D::Error::custom(format!(
                "invalid type: {}, expected {MAP_FORMS}",
                json_kind(&other)
            ))),
        }
    }
}

/// Reads one map form, naming the path inside the map of a value it refuses.
fn map_form<T: DeserializeOwned>(
    document: Value,
    wrap: fn(T) -> MapSpec,
) -> Result<MapSpec, String> {
    serde_path_to_error::deserialize(document)
        .map(wrap)
        .map_err(|error| format!("{}: {}", error.path(), error.inner()))
}

fn json_kind(value: &Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "boolean",
        Value::Number(_) => "number",
        Value::String(_) => "string",
        Value::Array(_) => "array",
        Value::Object(_) => "object",
    }
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct InlineBoxes {
    /// Axis-aligned boxes `[x_min, y_min, z_min, x_max, y_max, z_max]` in metres in the
    /// robot base frame; min ≤ max on every axis; at most the server's box limit (1000 by
    /// default). Errors name the box as `map.boxes[i]`.
    #[schema(value_type = Vec<crate::schema::BoxBounds>, inline)]
    pub boxes: Vec<Vec<f64>>,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct InlineText {
    /// Course map text: `block x_min y_min z_min x_max y_max z_max` lines; `#` comments,
    /// blank lines and `boundary` lines are skipped; anything else is refused naming the
    /// line.
    pub text: String,
}

/// One entry of `GET /v1/maps`: a course map or a lab example.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MapSummary {
    pub name: &'static str,
    pub description: &'static str,
    /// `course` for the course's box maps; for a generated lab scene its kind.
    #[schema(value_type = crate::schema::MapKind)]
    pub kind: &'static str,
    /// How many obstacles the scene has (boxes, or posed objects).
    pub object_count: usize,
    /// For a course map: its box count (equal to `object_count`); absent for a lab scene,
    /// whose objects are not all boxes.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = usize)]
    pub box_count: Option<usize>,
}

/// `GET /v1/maps/{name}`: the scene in the map form a plan request may post back. A course map
/// has `boxes` and `text`; a lab scene has `objects`.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MapDocument {
    pub name: &'static str,
    pub description: &'static str,
    /// As in `GET /v1/maps`.
    #[schema(value_type = crate::schema::MapKind)]
    pub kind: &'static str,
    /// For a course map: its axis-aligned boxes, as `map.boxes` takes them.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Vec<crate::schema::BoxBounds>, inline)]
    pub boxes: Option<Vec<[f64; 6]>>,
    /// For a course map: the map in the course's text format, as `map.text` takes it.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = String)]
    pub text: Option<&'static str>,
    /// For a lab scene: its posed boxes and cylinders with their ids, as `map.objects` takes
    /// them.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Vec<ObjectSpec>)]
    pub objects: Option<Vec<ObjectSpec>>,
}

/// `GET /v1/maps`.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MapList {
    #[schema(inline)]
    pub maps: Vec<MapSummary>,
}

/// Every named scene: the course maps, then the lab examples.
pub fn map_list() -> MapList {
    let maps = named_scenes()
        .map(|named| {
            let object_count = named.scene().obstacles.len();
            MapSummary {
                name: named.name(),
                description: named.description(),
                kind: named.kind(),
                object_count,
                box_count: matches!(named, NamedScene::Course(_)).then_some(object_count),
            }
        })
        .collect();
    MapList { maps }
}

pub fn map_document(named: NamedScene) -> MapDocument {
    let document = MapDocument {
        name: named.name(),
        description: named.description(),
        kind: named.kind(),
        boxes: None,
        text: None,
        objects: None,
    };
    match named {
        NamedScene::Course(map) => MapDocument {
            boxes: Some(map.scene().boxes().map(|b| b.bounds()).collect()),
            text: Some(map.text),
            ..document
        },
        NamedScene::Lab(example) => MapDocument {
            objects: Some(object_specs(&example.scene())),
            ..document
        },
    }
}
