//! The arm's links against the floor: the height of the lowest link surface above it.
//!
//! # Behaviour
//! Every link of [`LINKS`] ends at two control points, so a link's lowest surface point is
//! its lower end less the link's radius in the selected [`LinkModel`] (the end itself with
//! the course's segments). The clearance is the least of those heights above the floor,
//! ties going to the lower link index; ≤ 0 means a control point or a capsule surface is on
//! or below the floor. The base column (`joint1-joint2`, link 0) is exempt: no joint moves
//! it, it stands on the robot's own mounting plane, and a floor above its bottom would
//! otherwise refuse every configuration. In the sphere model the lowest surface point of a
//! sphere is its centre less its radius, and the spheres of `link0` (the base) are exempt
//! likewise.
//!
//! # Cost
//! Eight comparisons; in the sphere model one sphere placement and comparison per sphere.

use super::LinkModel;
use super::link_model::{LINK_NAMES, LinkShape};
use super::link_spheres::{SPHERE_COUNT, sphere_centre, sphere_link, sphere_part, sphere_radius};
use crate::robot::{ArmState, LINKS};
use crate::scene::Floor;

/// The first link a joint moves (the base column before it is exempt).
const FIRST_MOVING_LINK: usize = 1;

/// The lowest link and its height above the floor, metres, and the floor's height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorClearance {
    pub distance: f64,
    /// The volume's index in its model (see [`super::Clearance::link`]).
    pub link: usize,
    /// The part of the arm it covers, as messages name it.
    pub part: &'static str,
    pub floor_height: f64,
}

/// The arm's clearance above `floor`.
pub fn floor_clearance(arm: &ArmState, model: LinkModel, floor: Floor) -> FloorClearance {
    let mut best = FloorClearance {
        distance: f64::INFINITY,
        link: FIRST_MOVING_LINK,
        part: LINK_NAMES[FIRST_MOVING_LINK],
        floor_height: floor.height(),
    };
    let mut offer = |distance: f64, link: usize, part: &'static str| {
        if distance < best.distance {
            best = FloorClearance {
                distance,
                link,
                part,
                floor_height: floor.height(),
            };
        }
    };
    if model.shape() == LinkShape::Spheres {
        let frames = arm.franka_frames();
        for index in (0..SPHERE_COUNT).filter(|&i| sphere_link(i) >= FIRST_MOVING_LINK) {
            let radius = sphere_radius(index) + model.margin();
            let lowest = sphere_centre(&frames, index).z - radius;
            offer(lowest - floor.height(), index, sphere_part(index));
        }
        return best;
    }
    for (index, link) in LINKS.iter().enumerate().skip(FIRST_MOVING_LINK) {
        let lowest = arm.points[link.from].z.min(arm.points[link.to].z);
        offer(
            lowest - model.radius(index) - floor.height(),
            index,
            LINK_NAMES[index],
        );
    }
    best
}
