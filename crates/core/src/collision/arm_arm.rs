//! The arm against itself: the smallest clearance between the self-collision capsules of the
//! checked link pairs, and which pair it is.
//!
//! # Behaviour
//! For every pair of [`SELF_COLLISION_PAIRS`] and every capsule of each of its two links,
//! the clearance is the distance between the capsules' axes less both radii, each widened by
//! the margin. The smallest wins, ties going to the earlier pair. A clearance ≤ 0 is a
//! self-collision. [`self_clearances_in`] also gives every pair a lower bound on its own
//! clearance (exact where each of its combinations was measured), which the motion check
//! carries per pair along a motion and into the next one from where it ends.
//!
//! # Cost
//! The link frames (free from the course's forward kinematics, [`self_clearance_in`]), 12
//! capsule placements, and at most 29 segment–segment distances (the pairs' capsule
//! combinations, visited from a table, [`CAPSULE_COMBINATIONS`]); combinations whose bounding
//! spheres are farther apart than the best clearance so far are skipped. The per-pair bounds
//! cost one comparison per combination, and nothing in [`self_clearance_in`], which does not
//! keep them.

use super::segment_segment::segment_segment_distance;
use super::self_capsules::{
    CAPSULE_COMBINATIONS, SELF_CAPSULES, SELF_COLLISION_PAIRS, capsules_of,
};
use crate::robot::link_frames::{FRANKA_LINK_NAMES, LinkFrames, link_frames, sweep_radii_of};
use crate::robot::{DOF, JointVector};
use nalgebra::Vector3;
use std::sync::LazyLock;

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

/// Half of each capsule's axis, which every query's bounding spheres take: a square root
/// each, taken once.
static HALF_AXES: LazyLock<[f64; SELF_CAPSULES.len()]> =
    LazyLock::new(|| SELF_CAPSULES.map(|c| (c.b - c.a).norm() * 0.5));

/// The capsules in the base frame at one configuration, widened by `margin`.
fn placed(frames: &LinkFrames, margin: f64) -> [PlacedCapsule; SELF_CAPSULES.len()] {
    let half_axes = &*HALF_AXES;
    std::array::from_fn(|i| {
        let c = &SELF_CAPSULES[i];
        let (a, b) = (frames.to_base(c.link, &c.a), frames.to_base(c.link, &c.b));
        let radius = c.radius + margin;
        PlacedCapsule {
            a,
            b,
            centre: (a + b) * 0.5,
            bound: half_axes[i] + radius,
            radius,
        }
    })
}

/// Every checked pair's clearance, or a lower bound on it, alongside the nearest pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelfClearances {
    /// The exact smallest clearance and its pair.
    pub nearest: SelfClearance,
    /// Per pair of [`SELF_COLLISION_PAIRS`] (in that order), a lower bound on its clearance,
    /// metres: the least over its capsule combinations of the measured clearance, or of the
    /// bounding spheres' gap where the combination was skipped. Exact for the nearest pair,
    /// and never below [`SelfClearances::nearest`].
    pub pairs: [f64; SELF_COLLISION_PAIRS.len()],
}

/// The self-clearance at `q` with every capsule widened by `margin`.
pub fn self_clearance(q: &JointVector, margin: f64) -> SelfClearance {
    self_clearance_in(&link_frames(q), margin)
}

/// The self-clearance of the arm whose Franka link frames are `frames` (for instance
/// [`crate::robot::ArmState::franka_frames`]), every capsule widened by `margin`.
pub fn self_clearance_in(frames: &LinkFrames, margin: f64) -> SelfClearance {
    nearest_pair(frames, margin, |_, _| {})
}

/// The nearest pair of the arm whose link frames are `frames`, as [`self_clearance_in`], with
/// a lower bound on every pair's clearance.
pub fn self_clearances_in(frames: &LinkFrames, margin: f64) -> SelfClearances {
    let mut pairs = [f64::INFINITY; SELF_COLLISION_PAIRS.len()];
    let nearest = nearest_pair(frames, margin, |pair, bound| {
        pairs[pair] = pairs[pair].min(bound);
    });
    SelfClearances { nearest, pairs }
}

/// The nearest pair, telling `bound` for each capsule combination its pair's index and a
/// lower bound on its clearance (the clearance itself where it was measured).
///
/// A capsule combination whose bounding spheres are already farther apart than the best
/// clearance so far cannot beat it and is skipped, so the answer is the exhaustive one; the
/// spheres' gap, which the skip computes anyway, bounds the skipped combination's clearance
/// from below. A caller that wants no bounds passes a closure that does nothing, and its
/// copy of this function compiles to the query without them.
fn nearest_pair(
    frames: &LinkFrames,
    margin: f64,
    mut bound: impl FnMut(usize, f64),
) -> SelfClearance {
    let capsules = placed(frames, margin);
    let mut nearest = SelfClearance {
        distance: f64::INFINITY,
        first: 0,
        second: 0,
    };
    for (pair, i, k) in CAPSULE_COMBINATIONS {
        let (a, b) = (&capsules[i], &capsules[k]);
        let lower = (a.centre - b.centre).norm() - a.bound - b.bound;
        if lower >= nearest.distance {
            bound(pair, lower);
            continue;
        }
        let axis = segment_segment_distance(&a.a, &a.b, &b.a, &b.b);
        let distance = axis - a.radius - b.radius;
        bound(pair, distance);
        if distance < nearest.distance {
            let (first, second) = SELF_COLLISION_PAIRS[pair];
            nearest = SelfClearance {
                distance,
                first,
                second,
            };
        }
    }
    nearest
}

/// For each pair of [`SELF_COLLISION_PAIRS`] (in that order) and each joint, a bound on how
/// fast the pair's clearance can shrink per radian of that joint: a straight joint motion
/// `Δq` brings the pair's capsules no more than `Σ_j |Δq_j| · radii[pair][j]` closer.
///
/// For a pair `(a, b)`, `a < b`, take the motion in link `a`'s frame, where link `a`'s
/// capsules stand still and the clearance is the same as in the base frame (a rigid change
/// of frame keeps distances). Joint `j + 1` (0-based `j`) moves link `L` iff `L > j`, so
/// joints `j < a` move both links rigidly together and leave link `b`'s pose in link `a`'s
/// frame unchanged; only joints `a ≤ j < b` move it. Each of them turns link `b` about an
/// axis through link `j + 1`'s origin, so a point `p` of link `b` moves at most
/// `|q̇_j| · |p − o_{j+1}|`, and `|p − o_{j+1}|` is at most `radii[pair][j]` =
/// [`sweep_radii_of`]`(link b's capsule endpoints)[j]` at the endpoints, hence (the distance
/// from a point being convex) along the whole axis. Every axis point of link `b` thus moves,
/// relative to link `a`, at most `Σ_{a≤j<b} |Δq_j| · radii[pair][j]` per unit of the
/// motion, and no distance between the two links' axes (nor the least, less the fixed radii)
/// can shrink faster. Link `a` is the frame, so unlike a bound on both links' displacements
/// in the base frame, no factor 2 is needed.
pub fn pair_sweep_radii() -> [[f64; DOF]; SELF_COLLISION_PAIRS.len()] {
    SELF_COLLISION_PAIRS.map(|(first, second)| {
        let endpoints: Vec<(usize, Vector3<f64>)> = capsules_of(second)
            .flat_map(|c| [(c.link, c.a), (c.link, c.b)])
            .collect();
        let mut radii = sweep_radii_of(&endpoints);
        radii[..first].fill(0.0);
        radii
    })
}

/// The clearance between links `first` and `second` (indices into [`FRANKA_LINK_NAMES`],
/// any two links, checked pair or not) of the arm whose link frames are `frames`, every
/// capsule widened by `margin`: the least over their capsule combinations, each one
/// measured. What the per-pair bounds and the sphere-skipping query are tested against, and
/// how a pair outside [`SELF_COLLISION_PAIRS`] is examined.
pub fn link_pair_clearance_in(
    frames: &LinkFrames,
    margin: f64,
    (first, second): (usize, usize),
) -> f64 {
    let capsules = placed(frames, margin);
    let of = |link: usize| {
        let capsules = &capsules;
        (0..SELF_CAPSULES.len())
            .filter(move |&i| SELF_CAPSULES[i].link == link)
            .map(move |i| capsules[i])
    };
    of(first)
        .flat_map(|a| of(second).map(move |b| (a, b)))
        .map(|(a, b)| segment_segment_distance(&a.a, &a.b, &b.a, &b.b) - a.radius - b.radius)
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::RobotProfile;
    use rand::{RngExt, SeedableRng};

    /// Every capsule combination of every pair, without the sphere bound.
    fn exhaustive(q: &JointVector, margin: f64) -> SelfClearance {
        let frames = link_frames(q);
        let mut best = SelfClearance {
            distance: f64::INFINITY,
            first: 0,
            second: 0,
        };
        for (first, second) in SELF_COLLISION_PAIRS {
            let distance = link_pair_clearance_in(&frames, margin, (first, second));
            if distance < best.distance {
                best = SelfClearance {
                    distance,
                    first,
                    second,
                };
            }
        }
        best
    }

    /// A configuration drawn uniformly inside the Panda's joint ranges.
    fn random_panda_configuration(rng: &mut rand_chacha::ChaCha8Rng) -> JointVector {
        let limits = RobotProfile::panda().limits;
        JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]))
    }

    #[test]
    fn skipping_by_bounding_spheres_gives_the_exhaustive_answer() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        for _ in 0..2000 {
            let q = random_panda_configuration(&mut rng);
            assert_eq!(self_clearance(&q, 0.03), exhaustive(&q, 0.03));
        }
    }

    #[test]
    fn every_pair_bound_is_at_most_its_clearance_and_the_nearest_is_exact() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..2000 {
            let q = random_panda_configuration(&mut rng);
            let clearances = self_clearances_in(&link_frames(&q), 0.03);
            for (p, pair) in SELF_COLLISION_PAIRS.into_iter().enumerate() {
                let bound = clearances.pairs[p];
                assert!(
                    bound <= link_pair_clearance_in(&link_frames(&q), 0.03, pair),
                    "{pair:?} at {q:?}"
                );
                assert!(bound >= clearances.nearest.distance);
                if pair == (clearances.nearest.first, clearances.nearest.second) {
                    assert_eq!(bound, clearances.nearest.distance);
                }
            }
        }
    }

    #[test]
    fn no_pair_closes_in_faster_than_its_sweep_bound() {
        let radii = pair_sweep_radii();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
        let random = random_panda_configuration;
        let mut informative = 0;
        for motion in 0..300 {
            let from = random(&mut rng);
            let mut delta = (random(&mut rng) - from) * rng.random_range(0.02..=1.0);
            // Every other motion turns one joint alone, so a joint the bound leaves out shows.
            if motion % 2 == 1 {
                let joint = rng.random_range(0..DOF);
                delta = JointVector::from_fn(|j, _| if j == joint { delta[j] } else { 0.0 });
            }
            let start = self_clearances_in(&link_frames(&from), 0.03);
            for k in 1..=400 {
                let t = k as f64 / 400.0;
                let q = from + delta * t;
                for (p, pair) in SELF_COLLISION_PAIRS.into_iter().enumerate() {
                    let sweep: f64 = (0..DOF).map(|j| delta[j].abs() * radii[p][j]).sum();
                    let bound = start.pairs[p] - sweep * t;
                    assert!(
                        link_pair_clearance_in(&link_frames(&q), 0.03, pair) >= bound - 1e-12,
                        "{pair:?} from {from:?} by {delta:?} at t = {t}"
                    );
                    informative += usize::from(bound > 0.0);
                }
            }
        }
        assert!(informative > 100_000, "{informative} positive bounds");
    }

    #[test]
    fn pair_radii_are_never_larger_than_the_arm_wide_ones() {
        let endpoints: Vec<(usize, Vector3<f64>)> = SELF_CAPSULES
            .iter()
            .flat_map(|c| [(c.link, c.a), (c.link, c.b)])
            .collect();
        // The arm-wide bound took twice these: both links' displacements in the base frame.
        let arm_wide = sweep_radii_of(&endpoints);
        for ((first, second), radii) in SELF_COLLISION_PAIRS.into_iter().zip(pair_sweep_radii()) {
            for j in 0..DOF {
                assert!(radii[j] <= arm_wide[j], "{first}-{second}, joint {}", j + 1);
                if j < first || j >= second {
                    assert_eq!(radii[j], 0.0, "{first}-{second}, joint {}", j + 1);
                }
            }
        }
    }

    #[test]
    fn the_margin_widens_every_capsule() {
        let q = JointVector::from([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
        let (bare, padded) = (self_clearance(&q, 0.0), self_clearance(&q, 0.03));
        assert!((bare.distance - padded.distance - 0.06).abs() < 1e-12);
    }
}
