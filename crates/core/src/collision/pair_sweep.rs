//! How far each checked self-collision pair's links can close in on each other along part
//! of a straight joint-space motion: what a motion check divides a pair's clearance by, to
//! know how far it may step without measuring the pair.
//!
//! # Behaviour
//! Take pair `(a, b)` of [`SELF_COLLISION_PAIRS`] in link `a`'s frame, where link `a`'s
//! capsules stand still and distances are those of the base frame. Along the motion
//! `q(t) = q₀ + t·Δq` only the joints `a ≤ j < b` (0-based) move link `b` there, so a point
//! `p` of link `b` moves at a speed of at most `Σ_{a≤j<b} |Δq_j| · D_j`, `D_j` its distance
//! from joint `j`'s axis, and no distance between the two links' capsules shrinks faster.
//! As [`crate::robot::link_sweep`] does for the links, two bounds on `D_j` give two bounds
//! on how far the pair closes in over a fraction `h` of the motion:
//! - anywhere, `D_j ≤ R_j` ([`pair_sweep_radii`]), so it closes at most `h · S` with
//!   `S = Σ_j |Δq_j| R_j`;
//! - from where the step starts, `D_j` as measured there grows only by what the joints
//!   `j < k < b` move `p` relative to that axis: at most `h · G_j`,
//!   `G_j = Σ_{j<k<b} |Δq_k| R_k`. So it closes at most `h · A + h² · B` with
//!   `A = Σ_j |Δq_j| D_j`, taken at the capsule endpoints of link `b` where it is largest
//!   (a sum of distances from lines is convex along each capsule's axis), and
//!   `B = Σ_j |Δq_j| G_j`.
//!
//! A pair with clearance `d` cannot touch before
//! `h = max(d / S, 2d / (A + √(A² + 4Bd)))`. The second bound is the tighter one for the
//! pairs that reach back to the shoulder: joint 1's `R_0` for the hand is the whole chain's
//! length, while the hand is seldom that far from the base's axis.
//!
//! # Cost
//! Per motion, a few multiply-adds per pair and joint. Per use of the second bound, Franka's
//! link frames, the 14 capsule endpoints of links 5, 6, 7 and the hand in the base frame,
//! and their distances from the axes of the joints that move them (88 cross products and
//! square roots), then `B` and a square root per pair: about 3,400 instructions a use on
//! 30 seeded 5-box problems (callgrind, 4,388 uses over their 18,690 motion-check steps). A
//! motion check takes it only where the static bound is what limits its step, so the
//! potential field's short motions never do.

use super::arm_arm::pair_sweep_radii;
use super::self_capsules::{SELF_COLLISION_PAIRS, capsules_of};
use crate::robot::link_frames::FRANKA_LINK_COUNT;
use crate::robot::link_sweep;
use crate::robot::{ArmState, DOF, JointVector};
use nalgebra::Vector3;

/// How many pairs [`SELF_COLLISION_PAIRS`] checks.
const PAIRS: usize = SELF_COLLISION_PAIRS.len();

/// The most capsule endpoints a link has (two capsules).
const MOST_ENDPOINTS: usize = 4;

/// Every checked pair's static sweep radii, and the capsule endpoints of the links that
/// are the far side of a pair.
#[derive(Debug, Clone, PartialEq)]
pub struct PairSweeps {
    /// Per pair, per joint, `R_j`.
    radii: [[f64; DOF]; PAIRS],
    /// Per link, its capsule endpoints in its own frame (the first `endpoint_counts`).
    endpoints: [[Vector3<f64>; MOST_ENDPOINTS]; FRANKA_LINK_COUNT],
    endpoint_counts: [usize; FRANKA_LINK_COUNT],
}

impl Default for PairSweeps {
    fn default() -> Self {
        Self::new()
    }
}

impl PairSweeps {
    pub fn new() -> Self {
        let mut endpoints = [[Vector3::zeros(); MOST_ENDPOINTS]; FRANKA_LINK_COUNT];
        let mut endpoint_counts = [0; FRANKA_LINK_COUNT];
        for (link, (ends, count)) in endpoints.iter_mut().zip(&mut endpoint_counts).enumerate() {
            for (slot, end) in ends
                .iter_mut()
                .zip(capsules_of(link).flat_map(|c| [c.a, c.b]))
            {
                *slot = end;
                *count += 1;
            }
            assert_eq!(
                *count,
                capsules_of(link).count() * 2,
                "link {link} has more than {MOST_ENDPOINTS} capsule endpoints"
            );
        }
        PairSweeps {
            radii: pair_sweep_radii(),
            endpoints,
            endpoint_counts,
        }
    }

    /// Per pair, per joint, the static radius: how far the pair closes in per radian of that
    /// joint at most.
    pub fn radii(&self) -> &[[f64; DOF]; PAIRS] {
        &self.radii
    }

    /// Per pair, how far (metres) its links can close in over the joint-space motion `delta`,
    /// by the static radii.
    pub fn travel(&self, delta: &JointVector) -> [f64; PAIRS] {
        self.radii
            .map(|radii| (0..DOF).map(|j| delta[j].abs() * radii[j]).sum())
    }

    /// The bounds along the motion `delta`.
    pub fn along(&self, delta: &JointVector) -> PairMotionSweeps<'_> {
        PairMotionSweeps {
            sweeps: self,
            rates: std::array::from_fn(|j| delta[j].abs()),
            whole: self.travel(delta),
        }
    }
}

/// [`PairSweeps`] along one motion.
#[derive(Debug, Clone, Copy)]
pub struct PairMotionSweeps<'a> {
    sweeps: &'a PairSweeps,
    rates: [f64; DOF],
    /// Per pair, `S`: how far it closes in over the whole motion at most.
    whole: [f64; PAIRS],
}

/// Per pair, the speed `A` at which it closes in at most where a step starts, and its
/// growth `B`, for the pairs they were taken for; `A` is infinite for the others, which so
/// keep the static bound alone. (`B` depends on the motion only, but is taken with `A`, so
/// that a motion whose steps the static bound alone sets, as most of the potential field's
/// short ones are, does not pay for it.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairSpeeds {
    speed: [f64; PAIRS],
    growth: [f64; PAIRS],
}

impl PairMotionSweeps<'_> {
    /// Per pair, how far it closes in over the whole motion at most.
    pub fn whole(&self) -> &[f64; PAIRS] {
        &self.whole
    }

    /// `A` at `arm` for every pair `wanted` selects (the others' stay infinite).
    pub fn speeds_at(&self, arm: &ArmState, wanted: &[bool; PAIRS]) -> PairSpeeds {
        let frames = arm.franka_frames();
        // Joint j turns link j + 1 about that link's z axis, through its origin.
        let axes: [(Vector3<f64>, Vector3<f64>); DOF] = std::array::from_fn(|j| {
            (
                frames.rotations[j + 1].column(2).into_owned(),
                frames.origins[j + 1],
            )
        });
        let mut speed = [f64::INFINITY; PAIRS];
        let mut growth = [0.0; PAIRS];
        let mut placed_link = usize::MAX;
        // Per endpoint of `placed_link`, per joint, Σ_{k≥j} |Δq_k| D_k.
        let mut from_joint = [[0.0; DOF + 1]; MOST_ENDPOINTS];
        for (pair, &(first, second)) in SELF_COLLISION_PAIRS.iter().enumerate() {
            if !wanted[pair] {
                continue;
            }
            let count = self.sweeps.endpoint_counts[second];
            if placed_link != second {
                let moved_by = second.min(DOF);
                for (end, sums) in self.sweeps.endpoints[second][..count]
                    .iter()
                    .zip(&mut from_joint)
                {
                    let p = frames.to_base(second, end);
                    sums[moved_by] = 0.0;
                    for j in (0..moved_by).rev() {
                        let (axis, origin) = &axes[j];
                        sums[j] = sums[j + 1] + self.rates[j] * axis.cross(&(p - origin)).norm();
                    }
                }
                placed_link = second;
            }
            speed[pair] = from_joint[..count]
                .iter()
                .map(|sums| sums[first])
                .fold(0.0, f64::max);
            // R_k is zero outside first ≤ k < second.
            growth[pair] = link_sweep::growth(&self.rates, &self.sweeps.radii[pair]);
        }
        PairSpeeds { speed, growth }
    }

    /// The largest fraction of the whole motion, from where `speeds` were taken, over which
    /// pair `pair` cannot close in by `distance`: at least the static bound's; infinite when
    /// its links do not move relative to each other.
    pub fn within(&self, pair: usize, distance: f64, speeds: Option<&PairSpeeds>) -> f64 {
        let whole = self.whole[pair];
        if whole <= 0.0 {
            return f64::INFINITY;
        }
        let static_bound = distance / whole;
        match speeds {
            Some(speeds) if speeds.speed[pair].is_finite() => {
                let from_here =
                    link_sweep::fraction_within(speeds.speed[pair], speeds.growth[pair], distance);
                static_bound.max(from_here)
            }
            _ => static_bound,
        }
    }

    /// How far pair `pair` can close in over a fraction `h` of the motion, from where
    /// `speeds` were taken: the lesser of the two bounds.
    pub fn closing(&self, pair: usize, h: f64, speeds: Option<&PairSpeeds>) -> f64 {
        let static_bound = self.whole[pair] * h;
        match speeds {
            Some(speeds) if speeds.speed[pair].is_finite() => {
                static_bound.min(speeds.speed[pair] * h + speeds.growth[pair] * h * h)
            }
            _ => static_bound,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::arm_arm::link_pair_clearance_in;
    use crate::robot::link_frames::link_frames;
    use crate::robot::{RobotProfile, forward_kinematics};
    use rand::{RngExt, SeedableRng};

    fn random_panda_configuration(rng: &mut rand_chacha::ChaCha8Rng) -> JointVector {
        let limits = RobotProfile::panda().limits;
        JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]))
    }

    /// Along random motions (every other one turning a single joint), from a random point on
    /// them, no pair's clearance falls by more than `closing` says, with the configuration's
    /// speeds or without; so none falls by its bound's distance within `within`. The
    /// configuration's bound is often the longer one.
    #[test]
    fn no_pair_closes_in_faster_than_its_bounds_say() {
        let sweeps = PairSweeps::new();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let (mut longer, mut tried, mut informative) = (0, 0, 0);
        for motion in 0..300 {
            let from = random_panda_configuration(&mut rng);
            let mut delta =
                (random_panda_configuration(&mut rng) - from) * rng.random_range(0.02..=1.0);
            if motion % 2 == 1 {
                let joint = rng.random_range(0..DOF);
                delta = JointVector::from_fn(|j, _| if j == joint { delta[j] } else { 0.0 });
            }
            let along = sweeps.along(&delta);
            let t0 = rng.random_range(0.0..0.9);
            let start_q = from + delta * t0;
            let start_frames = link_frames(&start_q);
            let speeds = along.speeds_at(&forward_kinematics(&start_q), &[true; PAIRS]);
            let start: [f64; PAIRS] = std::array::from_fn(|p| {
                link_pair_clearance_in(&start_frames, 0.03, SELF_COLLISION_PAIRS[p])
            });
            for (p, pair) in SELF_COLLISION_PAIRS.into_iter().enumerate() {
                let distance = rng.random_range(0.0005..0.2);
                let static_h = along.within(p, distance, None);
                let h = along.within(p, distance, Some(&speeds));
                assert!(h >= static_h, "{pair:?}: {h} < {static_h}");
                if h.is_finite() {
                    tried += 1;
                    longer += usize::from(h > 1.2 * static_h);
                    let closing = along.closing(p, h, Some(&speeds));
                    assert!(closing <= distance * (1.0 + 1e-12), "{pair:?}: {closing}");
                }
            }
            for k in 1..=100 {
                let h = 1.2 * k as f64 / 100.0;
                let frames = link_frames(&(start_q + delta * h));
                for (p, pair) in SELF_COLLISION_PAIRS.into_iter().enumerate() {
                    let now = link_pair_clearance_in(&frames, 0.03, pair);
                    for speeds in [None, Some(&speeds)] {
                        let fallen = start[p] - now;
                        assert!(
                            fallen <= along.closing(p, h, speeds) + 1e-12,
                            "{pair:?} fell {fallen} in {h} from {start_q:?} by {delta:?}"
                        );
                    }
                    informative += usize::from(start[p] - now > 0.5 * along.closing(p, h, None));
                }
            }
        }
        assert!(
            longer * 4 >= tried,
            "the configuration's bound was longer in {longer} of {tried}"
        );
        assert!(informative > 10_000, "{informative} informative samples");
    }

    /// Without the configuration's speeds, and for the pairs they were not taken for, the
    /// static bound is the answer; the pairs they were taken for get a bound at least as long.
    #[test]
    fn without_the_configuration_the_static_bound_stands() {
        let sweeps = PairSweeps::new();
        let delta = JointVector::from([0.3, -0.2, 0.1, 0.4, -0.5, 0.2, 0.1]);
        let along = sweeps.along(&delta);
        let ready = JointVector::from([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
        let wanted: [bool; PAIRS] = std::array::from_fn(|p| p % 3 == 0);
        let speeds = along.speeds_at(&forward_kinematics(&ready), &wanted);
        for (p, &taken) in wanted.iter().enumerate() {
            let whole: f64 = (0..DOF)
                .map(|j| delta[j].abs() * sweeps.radii()[p][j])
                .sum();
            assert_eq!(along.whole()[p], whole);
            assert_eq!(along.within(p, 0.01, None), 0.01 / whole);
            assert_eq!(along.closing(p, 0.5, None), 0.5 * whole);
            if taken {
                assert!(along.within(p, 0.01, Some(&speeds)) >= 0.01 / whole);
                assert!(along.closing(p, 0.5, Some(&speeds)) <= 0.5 * whole);
            } else {
                assert_eq!(along.within(p, 0.01, Some(&speeds)), 0.01 / whole);
                assert_eq!(along.closing(p, 0.5, Some(&speeds)), 0.5 * whole);
            }
        }
    }
}
