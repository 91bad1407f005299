//! What the arm is nearest to, or touches, as plan responses report it: a box, another link
//! of the arm, or the floor (`Clearance` in `openapi/openapi.json`).

use panda_planner_core::collision::{Clearance, FloorClearance, SelfClearance};
use panda_planner_core::planner::{ClearanceAt, Hazard};
use panda_planner_core::scene::Scene;
use serde::Serialize;
use utoipa::ToSchema;

/// What a link is nearest to, or touches, and the distance: a box, another link of the arm
/// (self-collision) or the floor.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
#[schema(as = Clearance)]
pub struct ClearanceReport {
    /// What the link is near: a box, another link of the arm (self-collision, Franka's
    /// capsules with a 0.03 m margin) or the floor.
    #[schema(value_type = crate::schema::ClearanceKind)]
    pub kind: &'static str,
    /// Metres between the surfaces; ≤ 0 is contact.
    pub distance: f64,
    /// For `box` and `floor`: the link, named by its two control points, e.g.
    /// `joint5-joint6`; with the `meshes` link model, the mesh part: a Franka link (`link4`,
    /// `hand`) or a finger box (`leftfinger0` … `rightfinger3`). For `self`: the base-side
    /// Franka link, e.g. `link1`.
    pub link: String,
    /// For `box`: 0-based index of the obstacle in the map (its box, object, or
    /// collision-object primitive).
    #[serde(rename = "box", skip_serializing_if = "Option::is_none")]
    #[schema(value_type = usize)]
    pub obstacle: Option<usize>,
    /// For `box`: the object's `id`, when the map gave it one.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = String)]
    pub id: Option<String>,
    /// For `self`: the other Franka link, e.g. `hand`.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = String)]
    pub other_link: Option<&'static str>,
    /// For `floor`: the floor's height, metres.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = f64, minimum = 0)]
    pub floor_height: Option<f64>,
    /// Row of the full (unthinned) path where the clearance occurred; absent for a contact.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = usize)]
    pub path_index: Option<usize>,
}

impl ClearanceReport {
    pub fn at(c: &ClearanceAt, scene: &Scene) -> Self {
        ClearanceReport {
            path_index: Some(c.path_index),
            ..Self::of_box(&c.clearance, scene)
        }
    }

    /// The clearance from an obstacle of `scene`, named by its index and id.
    pub fn of_box(c: &Clearance, scene: &Scene) -> Self {
        ClearanceReport {
            kind: "box",
            distance: c.distance,
            link: c.part.name(),
            obstacle: Some(c.obstacle),
            id: scene.id(c.obstacle).map(str::to_string),
            other_link: None,
            floor_height: None,
            path_index: None,
        }
    }

    pub fn of_self(c: &SelfClearance) -> Self {
        let (first, second) = c.names();
        ClearanceReport {
            kind: "self",
            distance: c.distance,
            link: first.to_string(),
            obstacle: None,
            id: None,
            other_link: Some(second),
            floor_height: None,
            path_index: None,
        }
    }

    pub fn of_floor(c: &FloorClearance) -> Self {
        ClearanceReport {
            kind: "floor",
            distance: c.distance,
            link: c.part.name(),
            obstacle: None,
            id: None,
            other_link: None,
            floor_height: Some(c.floor_height),
            path_index: None,
        }
    }

    pub fn contact(hazard: &Hazard, scene: &Scene) -> Self {
        match hazard {
            Hazard::Box(c) => Self::of_box(c, scene),
            Hazard::SelfCollision(c) => Self::of_self(c),
            Hazard::Floor(c) => Self::of_floor(c),
        }
    }
}
