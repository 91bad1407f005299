//! The arm's links against the floor: the height of the lowest link surface above it.
//!
//! # Behaviour
//! Every link of [`LINKS`] ends at two control points, so a link's lowest surface point is
//! its lower end less the link's radius in the selected [`LinkModel`] (the end itself with
//! the course's segments). The clearance is the least of those heights above the floor,
//! ties going to the lower link index; ≤ 0 means a control point or a capsule surface is on
//! or below the floor. The base column (`joint1-joint2`, link 0) is exempt: no joint moves
//! it, it stands on the robot's own mounting plane, and a floor above its bottom would
//! otherwise refuse every configuration.
//!
//! With the meshes model the lowest surface point is the lowest hull vertex of the parts a
//! joint lifts ([`ArmMeshes::lowest`](super::arm_meshes::ArmMeshes::lowest): `link2` onwards,
//! `link0` and `link1` exempt for the same reason), less the model's margin.
//!
//! # Cost
//! Eight comparisons; with the meshes, one height per hull vertex (a few hundred).

use super::{ArmPart, LinkModel};
use crate::robot::{ArmState, LINKS};
use crate::scene::Floor;

/// The first link a joint moves (the base column before it is exempt).
const FIRST_MOVING_LINK: usize = 1;

/// The lowest link (or mesh part) and its height above the floor, metres, and the floor's
/// height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorClearance {
    pub distance: f64,
    pub part: ArmPart,
    pub floor_height: f64,
}

/// The arm's clearance above `floor`.
pub fn floor_clearance(arm: &ArmState, model: LinkModel, floor: Floor) -> FloorClearance {
    if let Some(meshes) = model.meshes() {
        let (lowest, part) = meshes.lowest(&arm.franka_frames());
        return FloorClearance {
            distance: lowest - model.margin() - floor.height(),
            part: ArmPart::Mesh(part),
            floor_height: floor.height(),
        };
    }
    let heights = link_floor_clearances(arm, model, floor);
    let mut best = FloorClearance {
        distance: f64::INFINITY,
        part: ArmPart::Link(FIRST_MOVING_LINK),
        floor_height: floor.height(),
    };
    for (index, &distance) in heights.iter().enumerate().skip(FIRST_MOVING_LINK) {
        if distance < best.distance {
            best = FloorClearance {
                distance,
                part: ArmPart::Link(index),
                floor_height: floor.height(),
            };
        }
    }
    best
}

/// Per link of [`LINKS`], its lowest surface point's height above `floor`, of which
/// [`floor_clearance`] takes the least; infinite for the exempt base column. With the meshes,
/// whose parts are not the links, every link gets the meshes' clearance.
pub fn link_floor_clearances(arm: &ArmState, model: LinkModel, floor: Floor) -> [f64; LINKS.len()] {
    if model.meshes().is_some() {
        return [floor_clearance(arm, model, floor).distance; LINKS.len()];
    }
    std::array::from_fn(|index| {
        if index < FIRST_MOVING_LINK {
            return f64::INFINITY;
        }
        let link = &LINKS[index];
        let lowest = arm.points[link.from].z.min(arm.points[link.to].z);
        lowest - model.radius(index) - floor.height()
    })
}
