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
//! The link frames (free from the course's forward kinematics, [`self_clearance_in`]), 12
//! capsule placements, and at most 25 segment–segment distances
//! (the pairs' capsule combinations); pairs whose bounding spheres are farther apart than
//! the best clearance so far are skipped.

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

/// One capsule's axis in the base frame, its midpoint, and the radius of a sphere around
/// the whole capsule (half the axis plus the radius) as a cheap lower bound.
#[derive(Debug, Clone, Copy)]
struct PlacedCapsule {
    a: Vector3<f64>,
    b: Vector3<f64>,
    centre: Vector3<f64>,
    bound: f64,
    radius: f64,
}

/// The capsules in the base frame at one configuration, widened by `margin`.
fn placed(frames: &LinkFrames, margin: f64) -> [PlacedCapsule; SELF_CAPSULES.len()] {
    std::array::from_fn(|i| {
        let c = &SELF_CAPSULES[i];
        let (a, b) = (frames.to_base(c.link, &c.a), frames.to_base(c.link, &c.b));
        let radius = c.radius + margin;
        PlacedCapsule {
            a,
            b,
            centre: (a + b) * 0.5,
            bound: (c.b - c.a).norm() * 0.5 + radius,
            radius,
        }
    })
}

/// The self-clearance at `q` with every capsule widened by `margin`.
pub fn self_clearance(q: &JointVector, margin: f64) -> SelfClearance {
    self_clearance_in(&link_frames(q), margin)
}

/// The self-clearance of the arm whose Franka link frames are `frames` (for instance
/// [`crate::core::robot::ArmState::franka_frames`]), every capsule widened by `margin`.
///
/// A capsule pair whose bounding spheres are already farther apart than the best clearance
/// so far cannot beat it and is skipped, so the answer is the exhaustive one.
pub fn self_clearance_in(frames: &LinkFrames, margin: f64) -> SelfClearance {
    let capsules = placed(frames, margin);
    let mut best = SelfClearance {
        distance: f64::INFINITY,
        first: 0,
        second: 0,
    };
    for (first, second) in SELF_COLLISION_PAIRS {
        for (i, _) in SELF_CAPSULES
            .iter()
            .enumerate()
            .filter(|(_, c)| c.link == first)
        {
            for (k, _) in SELF_CAPSULES
                .iter()
                .enumerate()
                .filter(|(_, c)| c.link == second)
            {
                let (a, b) = (&capsules[i], &capsules[k]);
                let lower = (a.centre - b.centre).norm() - a.bound - b.bound;
                if lower >= best.distance {
                    continue;
                }
                let axis = segment_segment_distance(&a.a, &a.b, &b.a, &b.b);
                let distance = axis - a.radius - b.radius;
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::robot::RobotProfile;
    use rand::{RngExt, SeedableRng};

    /// Every capsule combination of every pair, without the sphere bound.
    fn exhaustive(q: &JointVector, margin: f64) -> SelfClearance {
        let capsules = placed(&link_frames(q), margin);
        let mut best = SelfClearance {
            distance: f64::INFINITY,
            first: 0,
            second: 0,
        };
        for (first, second) in SELF_COLLISION_PAIRS {
            for (i, a) in capsules.iter().enumerate() {
                for (k, b) in capsules.iter().enumerate() {
                    if SELF_CAPSULES[i].link != first || SELF_CAPSULES[k].link != second {
                        continue;
                    }
                    let axis = segment_segment_distance(&a.a, &a.b, &b.a, &b.b);
                    let distance = axis - a.radius - b.radius;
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

    #[test]
    fn skipping_by_bounding_spheres_gives_the_exhaustive_answer() {
        let limits = RobotProfile::panda().limits;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        for _ in 0..2000 {
            let q =
                JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]));
            assert_eq!(self_clearance(&q, 0.03), exhaustive(&q, 0.03));
        }
    }

    #[test]
    fn the_margin_widens_every_capsule() {
        let q = JointVector::from([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
        let (bare, padded) = (self_clearance(&q, 0.0), self_clearance(&q, 0.03));
        assert!((bare.distance - padded.distance - 0.06).abs() < 1e-12);
    }
}
