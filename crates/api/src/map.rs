//! The `map` field of a plan request and the map documents of `GET /v1/maps`.

use super::objects::{InlineCollisionObjects, InlineObjects};
use panda_planner_core::scene::{BUILTIN_MAPS, BuiltinMap};
use serde::{Deserialize, Serialize};

/// Which obstacles to plan among: a built-in map's name, inline boxes, course map text, posed
/// objects, or MoveIt collision objects.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(
    untagged,
    expecting = "a built-in map name, {\"boxes\": [...]}, {\"text\": \"...\"}, {\"objects\": [...]} or {\"collision_objects\": [...]}"
)]
pub enum MapSpec {
    Name(String),
    Boxes(InlineBoxes),
    Text(InlineText),
    Objects(InlineObjects),
    CollisionObjects(InlineCollisionObjects),
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InlineBoxes {
    pub boxes: Vec<Vec<f64>>,
}

#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct InlineText {
    pub text: String,
}

/// One entry of `GET /v1/maps`.
#[derive(Debug, Clone, Serialize)]
pub struct MapSummary {
    pub name: &'static str,
    pub description: &'static str,
    pub box_count: usize,
}

/// `GET /v1/maps/{name}`: the boxes and the original text.
#[derive(Debug, Clone, Serialize)]
pub struct MapDocument {
    pub name: &'static str,
    pub description: &'static str,
    pub boxes: Vec<[f64; 6]>,
    pub text: &'static str,
}

/// `GET /v1/maps`.
#[derive(Debug, Clone, Serialize)]
pub struct MapList {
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
