//! The arm against itself: the clearance between the self-collision capsules of every checked
//! link pair, and which pair is nearest.
//!
//! # Behaviour
//! For every pair of [`SELF_COLLISION_PAIRS`] and every capsule of each of its two links,
//! the clearance is the distance between the capsules' axes less both radii, each widened by
//! the margin. A pair's clearance is the least over its capsule combinations, and the
//! nearest pair the one with the least, ties going to the earlier pair. A clearance ≤ 0 is a
//! self-collision. [`self_clearances_in`] gives every pair's clearance, which the motion
//! check carries per pair along a motion and into the next one from where it ends.
//!
//! Every combination is measured, on four lanes at a time: each capsule that is the
//! base-side one of a pair against a quad of four consecutive capsules
//! ([`segment_to_four_distances`]), for every quad holding one of its combinations. On
//! x86-64 CPUs with AVX the lanes run compiled for AVX, elsewhere for the build's target;
//! both give the bits of the scalar [`segment_segment_distance`] that
//! [`link_pair_clearance_in`] takes one combination at a time, and a test checks it.
//!
//! # Cost
//! The link frames (free from the course's forward kinematics, [`self_clearance_in`]), 24
//! capsule endpoints placed four at a time, then [`LANE_GROUPS`] groups of four
//! segment–segment distances (nine for the 29 combinations) and one comparison per
//! combination. On this project's 2-core AMD EPYC VM, over the 19,503 queries of 30 seeded
//! 5-box plans (callgrind, `PLANNERS_QUICK=1 cargo bench --bench planners -- pipeline`,
//! counting inside the queries), they took 52.6 M instructions (2,700 a query); the scalar
//! loop they replaced, which skipped combinations whose bounding spheres were farther apart
//! than the best so far (about 10 of the 29 measured, the others bounded by the spheres),
//! took 79.8 M over 19,724 (4,050 a query), with a mispredicted branch or more per
//! combination.

use super::segment_segment::{FourPoints, segment_segment_distance, segment_to_four_distances};
use super::self_capsules::{
    CAPSULE_COMBINATIONS, SELF_CAPSULES, SELF_COLLISION_PAIRS, capsules_of,
};
use crate::robot::link_frames::{FRANKA_LINK_NAMES, LinkFrames, link_frames, sweep_radii_of};
use crate::robot::{DOF, JointVector};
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

/// Every checked pair's clearance alongside the nearest pair.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SelfClearances {
    /// The smallest clearance and its pair.
    pub nearest: SelfClearance,
    /// Per pair of [`SELF_COLLISION_PAIRS`] (in that order), its clearance, metres: the
    /// least over its capsule combinations. Never below [`SelfClearances::nearest`].
    pub pairs: [f64; SELF_COLLISION_PAIRS.len()],
}

/// The self-clearance at `q` with every capsule widened by `margin`.
pub fn self_clearance(q: &JointVector, margin: f64) -> SelfClearance {
    self_clearance_in(&link_frames(q), margin)
}

/// The self-clearance of the arm whose Franka link frames are `frames` (for instance
/// [`crate::robot::ArmState::franka_frames`]), every capsule widened by `margin`.
pub fn self_clearance_in(frames: &LinkFrames, margin: f64) -> SelfClearance {
    self_clearances_in(frames, margin).nearest
}

/// Every checked pair's clearance of the arm whose link frames are `frames`, and the nearest
/// pair, as [`self_clearance_in`].
pub fn self_clearances_in(frames: &LinkFrames, margin: f64) -> SelfClearances {
    nearest_of(clearances::<true>(frames, margin, EVERY_PAIR))
}

/// The pairs a [`PairSet`] holds: bit `p` for pair `p` of [`SELF_COLLISION_PAIRS`].
pub type PairSet = u16;

/// Every checked pair.
pub const EVERY_PAIR: PairSet = (1 << SELF_COLLISION_PAIRS.len()) - 1;

/// Per pair of [`SELF_COLLISION_PAIRS`], its clearance as [`self_clearances_in`] measures it
/// (the same bits) where `pairs` holds it, infinite elsewhere. Only the lane groups that hold
/// a combination of one of `pairs` are measured, so a query for one or two pairs costs about
/// a third of one for all.
pub fn pair_clearances_in(
    frames: &LinkFrames,
    margin: f64,
    pairs: PairSet,
) -> [f64; SELF_COLLISION_PAIRS.len()] {
    clearances::<false>(frames, margin, pairs)
}

/// [`clearances_on_lanes`] on AVX where the CPU has it, else for the build's target.
fn clearances<const EVERY: bool>(
    frames: &LinkFrames,
    margin: f64,
    pairs: PairSet,
) -> [f64; SELF_COLLISION_PAIRS.len()] {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU has AVX.
        return unsafe { clearances_with_avx::<EVERY>(frames, margin, pairs) };
    }
    clearances_on_lanes::<EVERY>(frames, margin, pairs)
}

/// [`clearances_on_lanes`] compiled for AVX.
///
/// # Safety
/// The CPU must have AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn clearances_with_avx<const EVERY: bool>(
    frames: &LinkFrames,
    margin: f64,
    pairs: PairSet,
) -> [f64; SELF_COLLISION_PAIRS.len()] {
    clearances_on_lanes::<EVERY>(frames, margin, pairs)
}

/// [`pair_clearances_in`] for the target its caller is compiled for: loops and inlined
/// functions only, since a closure passed to a library function (`array::map`) would be
/// compiled apart from the caller and its target features. With `EVERY`, every pair, and
/// no test of `wanted` is compiled in (the motion checks' queries measure every pair).
#[inline(always)]
fn clearances_on_lanes<const EVERY: bool>(
    frames: &LinkFrames,
    margin: f64,
    wanted: PairSet,
) -> [f64; SELF_COLLISION_PAIRS.len()] {
    let axes = PlacedAxes::new(frames, margin);
    let mut groups = [[f64::INFINITY; 4]; LANE_GROUPS];
    for ((group, &(capsule, quad)), &holds) in groups.iter_mut().zip(&GROUPS).zip(&GROUP_PAIRS) {
        if !EVERY && holds & wanted == 0 {
            continue;
        }
        let (start, end) = axes.axis(capsule);
        let (starts, ends, radii) = axes.quad(quad);
        let distances = segment_to_four_distances(start, end, &starts, &ends);
        for lane in 0..4 {
            group[lane] = distances[lane] - axes.radii[capsule] - radii[lane];
        }
    }
    let mut pairs = [f64::INFINITY; SELF_COLLISION_PAIRS.len()];
    for (&(pair, _, _), &(group, lane)) in CAPSULE_COMBINATIONS.iter().zip(&COMBINATION_LANES) {
        if (EVERY || wanted & (1 << pair) != 0) && groups[group][lane] < pairs[pair] {
            pairs[pair] = groups[group][lane];
        }
    }
    pairs
}

/// The nearest of the pairs' clearances `pairs`, ties going to the earlier pair.
pub fn nearest_of(pairs: [f64; SELF_COLLISION_PAIRS.len()]) -> SelfClearances {
    let mut nearest = SelfClearance {
        distance: f64::INFINITY,
        first: 0,
        second: 0,
    };
    for (&distance, &(first, second)) in pairs.iter().zip(&SELF_COLLISION_PAIRS) {
        if distance < nearest.distance {
            nearest = SelfClearance {
                distance,
                first,
                second,
            };
        }
    }
    SelfClearances { nearest, pairs }
}

/// Capsule slots, [`SELF_CAPSULES`] padded to whole quads of four.
const SLOTS: usize = SELF_CAPSULES.len().div_ceil(4) * 4;

/// The capsules slot by slot, as the lanes take them: each slot's link, its radius without
/// the margin, and its axis in the link's frame coordinate by coordinate. A padding slot is
/// a point of radius 0 at link 0's origin.
struct SlotTable {
    links: [usize; SLOTS],
    radii: [f64; SLOTS],
    starts: [[f64; SLOTS]; 3],
    ends: [[f64; SLOTS]; 3],
}

const SLOT_TABLE: SlotTable = {
    let mut table = SlotTable {
        links: [0; SLOTS],
        radii: [0.0; SLOTS],
        starts: [[0.0; SLOTS]; 3],
        ends: [[0.0; SLOTS]; 3],
    };
    let mut slot = 0;
    while slot < SELF_CAPSULES.len() {
        let capsule = &SELF_CAPSULES[slot];
        table.links[slot] = capsule.link;
        table.radii[slot] = capsule.radius;
        let mut axis = 0;
        while axis < 3 {
            table.starts[axis][slot] = capsule.a.data.0[0][axis];
            table.ends[axis][slot] = capsule.b.data.0[0][axis];
            axis += 1;
        }
        slot += 1;
    }
    table
};

/// The capsules' axes in the base frame at one configuration, coordinate by coordinate, and
/// their radii widened by the margin.
struct PlacedAxes {
    starts: [[f64; SLOTS]; 3],
    ends: [[f64; SLOTS]; 3],
    radii: [f64; SLOTS],
}

impl PlacedAxes {
    /// Every slot's axis placed by its link's frame, `origin + rotation · local` as
    /// [`LinkFrames::to_base`] computes it (the rotation's columns scaled and summed in
    /// order), four slots at a time: each quad's frames are gathered lane by lane, so that the
    /// compiler places the four slots with one instruction per operation.
    #[inline(always)]
    fn new(frames: &LinkFrames, margin: f64) -> PlacedAxes {
        let mut placed = PlacedAxes {
            starts: [[0.0; SLOTS]; 3],
            ends: [[0.0; SLOTS]; 3],
            radii: [0.0; SLOTS],
        };
        let table = &SLOT_TABLE;
        for quad in 0..SLOTS / 4 {
            let slots = 4 * quad..4 * quad + 4;
            let (mut rotation, mut origin) = ([[[0.0; 4]; 3]; 3], [[0.0; 4]; 3]);
            for (lane, slot) in slots.clone().enumerate() {
                let link = table.links[slot];
                for (row, entries) in rotation.iter_mut().enumerate() {
                    origin[row][lane] = frames.origins[link][row];
                    for (column, entry) in entries.iter_mut().enumerate() {
                        entry[lane] = frames.rotations[link][(row, column)];
                    }
                }
            }
            for axis in 0..3 {
                for (lane, slot) in slots.clone().enumerate() {
                    let r = &rotation[axis];
                    let place = |local: &[[f64; SLOTS]; 3]| {
                        origin[axis][lane]
                            + (r[0][lane] * local[0][slot]
                                + r[1][lane] * local[1][slot]
                                + r[2][lane] * local[2][slot])
                    };
                    placed.starts[axis][slot] = place(&table.starts);
                    placed.ends[axis][slot] = place(&table.ends);
                }
            }
            for slot in slots {
                placed.radii[slot] = table.radii[slot] + margin;
            }
        }
        placed
    }

    /// Capsule `slot`'s axis.
    #[inline(always)]
    fn axis(&self, slot: usize) -> ([f64; 3], [f64; 3]) {
        let (mut start, mut end) = ([0.0; 3], [0.0; 3]);
        for axis in 0..3 {
            start[axis] = self.starts[axis][slot];
            end[axis] = self.ends[axis][slot];
        }
        (start, end)
    }

    /// The four axes of quad `quad`, slots `4 · quad` to `4 · quad + 3`, and their radii.
    #[inline(always)]
    fn quad(&self, quad: usize) -> (FourPoints, FourPoints, [f64; 4]) {
        let (mut starts, mut ends, mut radii) = ([[0.0; 4]; 3], [[0.0; 4]; 3], [0.0; 4]);
        for lane in 0..4 {
            for axis in 0..3 {
                starts[axis][lane] = self.starts[axis][4 * quad + lane];
                ends[axis][lane] = self.ends[axis][4 * quad + lane];
            }
            radii[lane] = self.radii[4 * quad + lane];
        }
        (starts, ends, radii)
    }
}

/// How many (capsule, quad) groups hold the capsule combinations: each base-side capsule
/// with every quad of four slots that holds one of its partners.
pub const LANE_GROUPS: usize = lane_groups().1;

/// The groups, as `(capsule, quad)`, in the order of their first combination in
/// [`CAPSULE_COMBINATIONS`].
const GROUPS: [(usize, usize); LANE_GROUPS] = {
    let (groups, count) = lane_groups();
    let mut table = [(0, 0); LANE_GROUPS];
    let mut i = 0;
    while i < count {
        table[i] = groups[i];
        i += 1;
    }
    table
};

/// Every distinct `(first capsule, quad of the second)` of the combinations, and how many.
const fn lane_groups() -> ([(usize, usize); CAPSULE_COMBINATIONS.len()], usize) {
    let mut groups = [(0, 0); CAPSULE_COMBINATIONS.len()];
    let (mut count, mut c) = (0, 0);
    while c < CAPSULE_COMBINATIONS.len() {
        let (_, first, second) = CAPSULE_COMBINATIONS[c];
        let group = (first, second / 4);
        let mut seen = false;
        let mut g = 0;
        while g < count {
            seen |= groups[g].0 == group.0 && groups[g].1 == group.1;
            g += 1;
        }
        if !seen {
            groups[count] = group;
            count += 1;
        }
        c += 1;
    }
    (groups, count)
}

/// Per lane group, the pairs it holds a combination of.
const GROUP_PAIRS: [PairSet; LANE_GROUPS] = {
    let mut holds = [0; LANE_GROUPS];
    let mut c = 0;
    while c < CAPSULE_COMBINATIONS.len() {
        holds[COMBINATION_LANES[c].0] |= 1 << CAPSULE_COMBINATIONS[c].0;
        c += 1;
    }
    holds
};

/// Where each combination of [`CAPSULE_COMBINATIONS`] is measured: its group and lane.
const COMBINATION_LANES: [(usize, usize); CAPSULE_COMBINATIONS.len()] = {
    let mut lanes = [(0, 0); CAPSULE_COMBINATIONS.len()];
    let mut c = 0;
    while c < CAPSULE_COMBINATIONS.len() {
        let (_, first, second) = CAPSULE_COMBINATIONS[c];
        let mut g = 0;
        while GROUPS[g].0 != first || GROUPS[g].1 != second / 4 {
            g += 1;
        }
        lanes[c] = (g, second % 4);
        c += 1;
    }
    lanes
};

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
/// measured one at a time by the scalar [`segment_segment_distance`]. What the lanes are
/// tested against, and how a pair outside [`SELF_COLLISION_PAIRS`] is examined.
pub fn link_pair_clearance_in(
    frames: &LinkFrames,
    margin: f64,
    (first, second): (usize, usize),
) -> f64 {
    let placed = |link: usize| {
        capsules_of(link).map(move |c| {
            let (a, b) = (frames.to_base(c.link, &c.a), frames.to_base(c.link, &c.b));
            (a, b, c.radius + margin)
        })
    };
    placed(first)
        .flat_map(|one| placed(second).map(move |other| (one, other)))
        .map(|((a1, b1, r1), (a2, b2, r2))| segment_segment_distance(&a1, &b1, &a2, &b2) - r1 - r2)
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::RobotProfile;
    use rand::{RngExt, SeedableRng};

    /// Every capsule combination of every pair, one at a time.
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
    fn the_lanes_give_the_exhaustive_answer() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        for _ in 0..2000 {
            let q = random_panda_configuration(&mut rng);
            assert_eq!(self_clearance(&q, 0.03), exhaustive(&q, 0.03));
        }
    }

    #[test]
    fn every_pair_clearance_has_the_bits_of_the_scalar_one_on_both_backends() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for _ in 0..2000 {
            let q = random_panda_configuration(&mut rng);
            let frames = link_frames(&q);
            let clearances = self_clearances_in(&frames, 0.03);
            assert_eq!(
                clearances,
                nearest_of(clearances_on_lanes::<true>(&frames, 0.03, EVERY_PAIR))
            );
            for (p, pair) in SELF_COLLISION_PAIRS.into_iter().enumerate() {
                let scalar = link_pair_clearance_in(&frames, 0.03, pair);
                assert_eq!(
                    clearances.pairs[p].to_bits(),
                    scalar.to_bits(),
                    "{pair:?} at {q:?}"
                );
                assert!(clearances.pairs[p] >= clearances.nearest.distance);
            }
        }
    }

    /// A query for some pairs gives those pairs the bits of the query for all, on both
    /// backends, and the others no value; each pair's combinations lie in one to three of the
    /// groups it measures.
    #[test]
    fn a_query_for_some_pairs_gives_them_the_bits_of_the_whole_query() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
        for _ in 0..2000 {
            let q = random_panda_configuration(&mut rng);
            let frames = link_frames(&q);
            let every = self_clearances_in(&frames, 0.03).pairs;
            let wanted: PairSet = rng.random_range(0..=EVERY_PAIR);
            let some = pair_clearances_in(&frames, 0.03, wanted);
            assert_eq!(some, clearances_on_lanes::<false>(&frames, 0.03, wanted));
            for p in 0..SELF_COLLISION_PAIRS.len() {
                if wanted & (1 << p) != 0 {
                    assert_eq!(some[p].to_bits(), every[p].to_bits(), "pair {p} at {q:?}");
                } else {
                    assert_eq!(some[p], f64::INFINITY, "pair {p} at {q:?}");
                }
            }
        }
        assert_eq!(
            pair_clearances_in(&link_frames(&JointVector::zeros()), 0.03, 0),
            [f64::INFINITY; SELF_COLLISION_PAIRS.len()]
        );
        for p in 0..SELF_COLLISION_PAIRS.len() {
            let groups = GROUP_PAIRS.iter().filter(|&&holds| holds & (1 << p) != 0);
            assert!((1..=3).contains(&groups.count()), "pair {p}");
        }
    }

    #[test]
    fn every_combination_has_one_lane_and_the_groups_are_those_in_use() {
        let mut lanes: Vec<(usize, usize)> = COMBINATION_LANES.to_vec();
        for (&(_, first, second), &(group, lane)) in CAPSULE_COMBINATIONS.iter().zip(&lanes) {
            assert_eq!(GROUPS[group], (first, second / 4));
            assert_eq!(lane, second % 4);
        }
        lanes.sort();
        lanes.dedup();
        assert_eq!(lanes.len(), CAPSULE_COMBINATIONS.len());
        for g in 0..LANE_GROUPS {
            assert!(COMBINATION_LANES.iter().any(|&(group, _)| group == g));
        }
        assert_eq!(LANE_GROUPS, 9);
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
