//! The `map` field of a plan request and the map documents of `GET /v1/maps`.

use super::objects::{InlineCollisionObjects, InlineObjects};
use panda_planner_core::scene::{BUILTIN_MAPS, BuiltinMap};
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
    /// A built-in map name, e.g. `map3`. Unknown names are refused with 422.
    #[schema(examples("map3"))]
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

/// One entry of `GET /v1/maps`.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MapSummary {
    pub name: &'static str,
    pub description: &'static str,
    pub box_count: usize,
}

/// `GET /v1/maps/{name}`: the boxes and the original text.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MapDocument {
    pub name: &'static str,
    pub description: &'static str,
    #[schema(value_type = Vec<crate::schema::BoxBounds>, inline)]
    pub boxes: Vec<[f64; 6]>,
    /// The map in the course's text format.
    pub text: &'static str,
}

/// `GET /v1/maps`.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct MapList {
    #[schema(inline)]
    pub maps: Vec<MapSummary>,
}

pub fn map_list() -> MapList {
    let maps = BUILTIN_MAPS
        .iter()
        .map(|m| MapSummary {
            name: m.name,
            description: m.description,
            box_count: m.scene().obstacles.len(),
        })
        .collect();
    MapList { maps }
}

pub fn map_document(map: &BuiltinMap) -> MapDocument {
    MapDocument {
        name: map.name,
        description: map.description,
        boxes: map.scene().boxes().map(|b| b.bounds()).collect(),
        text: map.text,
    }
}
