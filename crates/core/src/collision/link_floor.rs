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
//! # Cost
//! Eight comparisons.

use super::LinkModel;
use crate::robot::{ArmState, LINKS};
use crate::scene::Floor;

/// The first link a joint moves (the base column before it is exempt).
const FIRST_MOVING_LINK: usize = 1;

/// The lowest link and its height above the floor, metres, and the floor's height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorClearance {
    pub distance: f64,
    pub link: usize,
    pub floor_height: f64,
}

/// The arm's clearance above `floor`.
pub fn floor_clearance(arm: &ArmState, model: LinkModel, floor: Floor) -> FloorClearance {
    let mut best = FloorClearance {
        distance: f64::INFINITY,
        link: FIRST_MOVING_LINK,
        floor_height: floor.height(),
    };
    for (index, link) in LINKS.iter().enumerate().skip(FIRST_MOVING_LINK) {
        let lowest = arm.points[link.from].z.min(arm.points[link.to].z);
        let distance = lowest - model.radius(index) - floor.height();
        if distance < best.distance {
            best = FloorClearance {
                distance,
                link: index,
                floor_height: floor.height(),
            };
        }
    }
    best
}
