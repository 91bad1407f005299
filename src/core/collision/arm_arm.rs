//! The arm against itself: the smallest clearance between the self-collision capsules of the
//! checked link pairs, and which pair it is.
//!
//! # Behaviour
//! For every pair of [`SELF_COLLISION_PAIRS`] and every capsule of each of its two links,
//! the clearance is the distance between the capsules' axes less both radii, each widened by
//! the margin. The smallest wins, ties going to the earlier pair. A clearance ≤ 0 is a
//! self-collision.
//!
//! # Cost
//! One [`link_frames`] and 25 segment–segment distances (the pairs' capsule combinations).

use super::segment_segment::segment_segment_distance;
use super::self_capsules::{SELF_CAPSULES, SELF_COLLISION_PAIRS};
use crate::core::robot::JointVector;
use crate::core::robot::link_frames::{FRANKA_LINK_NAMES, LinkFrames, link_frames};
use nalgebra::Vector3;

/// The closest checked pair of links and their clearance, metres (≤ 0: in self-collision).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelfClearance {
    pub distance: f64,
    /// The base-side link, an index into [`FRANKA_LINK_NAMES`].
    pub first: usize,
    /// The other link.
    pub second: usize,
}

impl SelfClearance {
    /// The two links' names, base side first, e.g. `("link1", "hand")`.
    pub fn names(&self) -> (&'static str, &'static str) {
        (
            FRANKA_LINK_NAMES[self.first],
            FRANKA_LINK_NAMES[self.second],
        )
    }
}

/// The capsules' axes in the base frame at one configuration.
fn axes(frames: &LinkFrames) -> [(Vector3<f64>, Vector3<f64>); SELF_CAPSULES.len()] {
    std::array::from_fn(|i| {
        let c = &SELF_CAPSULES[i];
        (frames.to_base(c.link, &c.a), frames.to_base(c.link, &c.b))
    })
}

/// The self-clearance at `q` with every capsule widened by `margin`.
pub fn self_clearance(q: &JointVector, margin: f64) -> SelfClearance {
    let axes = axes(&link_frames(q));
    let mut best = SelfClearance {
        distance: f64::INFINITY,
        first: 0,
        second: 0,
    };
    for (first, second) in SELF_COLLISION_PAIRS {
        for (i, a) in SELF_CAPSULES
            .iter()
            .enumerate()
            .filter(|(_, c)| c.link == first)
        {
            for (k, b) in SELF_CAPSULES
                .iter()
                .enumerate()
                .filter(|(_, c)| c.link == second)
            {
                let axis = segment_segment_distance(&axes[i].0, &axes[i].1, &axes[k].0, &axes[k].1);
                let distance = axis - (a.radius + margin) - (b.radius + margin);
                if distance < best.distance {
                    best = SelfClearance {
                        distance,
                        first,
                        second,
                    };
                }
            }
        }
    }
    best
}

/// For each joint, a bound on how far any capsule axis point moves per radian of that joint
/// (see [`crate::core::robot::link_frames::sweep_radii_of`]).
pub fn self_sweep_radii() -> [f64; crate::core::robot::DOF] {
    let endpoints: Vec<(usize, Vector3<f64>)> = SELF_CAPSULES
        .iter()
        .flat_map(|c| [(c.link, c.a), (c.link, c.b)])
        .collect();
    crate::core::robot::link_frames::sweep_radii_of(&endpoints)
}
