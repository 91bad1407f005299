//! How far the arm can have moved between two samples of a trajectory: what the final check
//! takes off a clearance it carries from one sample to a later one.
//!
//! # Behaviour
//! Every bound is the validity checker's ([`ValidityChecker::link_travel`] per link,
//! [`ValidityChecker::sweep`] for the whole arm, [`ValidityChecker::self_sweep`] and
//! [`ValidityChecker::pair_sweeps`] for the self-collision pairs): a sum over the joints of
//! `|Δq_j|` times a radius, so it scales with the motion. Two samples on one straight segment
//! differ by `Δs` times the segment's motion, so their bound is `|Δs|` times the segment's,
//! which is taken once per segment. The sample positions are rounded off the exact line:
//! each joint by at most 2⁻⁵³ of `|from| + |Δ|` (below 1e-15 rad in the joints' ranges) per
//! sample, and a link or pair moves at most the sum of its radii over the joints (below
//! 10 m) per radian, so two samples can be up to 2e-14 m farther apart than the line says;
//! every such bound adds [`ROUNDING_ALLOWANCE`], five times that. A bound of exactly zero
//! adds nothing: it depends on no joint that moves, and a joint that does not move is not
//! rounded. So a pair whose links the segment does not move keeps its clearance bound to the
//! bit, as the final check's search for the least clearance needs where that pair is the
//! nearest all along. Samples on different segments take the bound of their difference in
//! joint space.
//!
//! A bound taken at one sample thus falls in proportion to `|Δs|` along its segment, and how
//! far it stays at or above a floor is a [`Reach`]: the quotient of its margin by the
//! segment's bound, shrunk by 1e-12 of itself and then confirmed by the same arithmetic as
//! the bound at a sample. That arithmetic only grows with `|Δs|`, so every sample within the
//! reach keeps the bound above the floor, and a sample asks only whether its own `s` is
//! within it.
//!
//! # Cost
//! Per segment, the four bounds of its motion; per pair of samples on one segment, one
//! multiplication per link or pair instead of one per link or pair and joint; per reach, one
//! division and one confirmation per link or pair, then one comparison per sample.

use super::timing::{PathPoint, Trajectory};
use crate::collision::link_model::LINK_COUNT;
use crate::collision::self_capsules::SELF_COLLISION_PAIRS;
use crate::planner::ValidityChecker;
use crate::robot::JointVector;

/// What every bound between two samples of one segment adds (metres) for the rounding of
/// the sample positions.
pub const ROUNDING_ALLOWANCE: f64 = 1e-13;

/// `whole` (a bound over the whole segment) over the part `h` of it, with the allowance for
/// rounding: none where nothing moves (a bound of exactly zero is a sum of zero terms, each
/// a joint that does not move, whose positions are not rounded, or one this bound does not
/// depend on).
fn part(whole: f64, h: f64) -> f64 {
    if whole == 0.0 {
        0.0
    } else {
        whole * h + ROUNDING_ALLOWANCE
    }
}

/// The largest part `h` of a segment over which every bound `value` that loses
/// `part(whole, h)` (one per pair of `bounds`) stays at or above `floor` and above zero, if
/// they do so at all. The least exact quotient is shrunk a little and then confirmed by
/// `part` itself; `part` only grows with `h`, so the bounds hold over every part up to the
/// answer. An infinite value (no obstacle of its kind) never runs down.
fn reach(bounds: impl Iterator<Item = (f64, f64)> + Clone, floor: f64) -> Option<f64> {
    let target = floor.max(0.0);
    let quotient = bounds
        .clone()
        .filter(|&(value, whole)| whole != 0.0 && value != f64::INFINITY)
        .map(|(value, whole)| (value - ROUNDING_ALLOWANCE - target) / whole)
        .fold(f64::INFINITY, f64::min);
    let h = if quotient == f64::INFINITY {
        quotient
    } else {
        quotient * (1.0 - 1e-12)
    };
    let holds = bounds.into_iter().all(|(value, whole)| {
        let left = value - part(whole, h);
        value == f64::INFINITY || (left >= floor && left > 0.0)
    });
    (h >= 0.0 && holds).then_some(h)
}

/// The samples where a bound taken at one sample still holds: those on the same segment
/// no farther from it in `s` than `h`.
#[derive(Debug, Clone, Copy)]
pub struct Reach {
    segment: usize,
    s: f64,
    h: f64,
}

const PAIRS: usize = SELF_COLLISION_PAIRS.len();

/// The bounds over one segment's whole motion.
#[derive(Debug, Clone, Copy)]
struct SegmentSweeps {
    links: [f64; LINK_COUNT],
    arm: f64,
    itself: f64,
    pairs: [f64; PAIRS],
}

/// The samples of one trajectory, where each lies on its path, and how far the arm can move
/// between any two of them.
pub struct SampleTravel<'a> {
    checker: &'a ValidityChecker,
    positions: Vec<JointVector>,
    on_path: Vec<Option<PathPoint>>,
    segments: Vec<SegmentSweeps>,
}

impl<'a> SampleTravel<'a> {
    /// The positions the robot is commanded, one per `period` from 0
    /// ([`Trajectory::positions_on_path`], to the bit [`Trajectory::samples`]'), and the
    /// bounds of each segment by `checker`.
    pub fn new(trajectory: &Trajectory, period: f64, checker: &'a ValidityChecker) -> Self {
        let (positions, on_path) = trajectory.positions_on_path(period).unzip();
        let segments = trajectory
            .waypoints()
            .windows(2)
            .map(|pair| {
                let delta = pair[1] - pair[0];
                SegmentSweeps {
                    links: checker.link_travel(&delta),
                    arm: checker.sweep(&delta),
                    itself: checker.self_sweep(&delta),
                    pairs: checker.pair_sweeps(&delta),
                }
            })
            .collect();
        SampleTravel {
            checker,
            positions,
            on_path,
            segments,
        }
    }

    /// The checker the bounds are its own.
    pub fn checker(&self) -> &'a ValidityChecker {
        self.checker
    }

    /// The commanded positions, one per sample.
    pub fn positions(&self) -> &[JointVector] {
        &self.positions
    }

    /// The segment both samples lie on and how far apart they are on it, if they share one.
    fn along(&self, from: usize, to: usize) -> Option<(&SegmentSweeps, f64)> {
        match (self.on_path[from], self.on_path[to]) {
            (Some(a), Some(b)) if a.segment == b.segment => {
                Some((&self.segments[a.segment], (b.s - a.s).abs()))
            }
            _ => None,
        }
    }

    fn delta(&self, from: usize, to: usize) -> JointVector {
        self.positions[to] - self.positions[from]
    }

    /// Per link, how far it can have moved from sample `from` to sample `to`.
    pub fn links(&self, from: usize, to: usize) -> [f64; LINK_COUNT] {
        match self.along(from, to) {
            Some((segment, h)) => segment.links.map(|whole| part(whole, h)),
            None => self.checker.link_travel(&self.delta(from, to)),
        }
    }

    /// How far any checked pair can have closed in from sample `from` to sample `to`.
    pub fn itself(&self, from: usize, to: usize) -> f64 {
        match self.along(from, to) {
            Some((segment, h)) => part(segment.itself, h),
            None => self.checker.self_sweep(&self.delta(from, to)),
        }
    }

    /// Per checked pair, how far its links can have closed in from sample `from` to `to`.
    pub fn pairs(&self, from: usize, to: usize) -> [f64; PAIRS] {
        match self.along(from, to) {
            Some((segment, h)) => segment.pairs.map(|whole| part(whole, h)),
            None => self.checker.pair_sweeps(&self.delta(from, to)),
        }
    }

    /// The segment sample `from` lies on, its bounds and the sample's place on it.
    fn segment_of(&self, from: usize) -> Option<(usize, &SegmentSweeps, f64)> {
        self.on_path[from].map(|point| (point.segment, &self.segments[point.segment], point.s))
    }

    /// Where the links' bounds taken at sample `from` (each of `values`, per link, less how
    /// far that link can have moved: [`SampleTravel::links`]) all stay at or above `floor` and
    /// above zero; `None` where that is at no other sample, or where `from` lies on no segment.
    pub fn links_reach(
        &self,
        from: usize,
        values: &[&[f64; LINK_COUNT]],
        floor: f64,
    ) -> Option<Reach> {
        let (segment, sweeps, s) = self.segment_of(from)?;
        let bounds = values
            .iter()
            .flat_map(|values| values.iter().copied().zip(sweeps.links));
        reach(bounds, floor).map(|h| Reach { segment, s, h })
    }

    /// Where a bound `value` on every arm point's clearance taken at sample `from`, less how
    /// far any arm point can have moved (the segment's [`ValidityChecker::sweep`], in part),
    /// stays at or above `floor` and above zero.
    pub fn arm_reach(&self, from: usize, value: f64, floor: f64) -> Option<Reach> {
        let (segment, sweeps, s) = self.segment_of(from)?;
        reach(std::iter::once((value, sweeps.arm)), floor).map(|h| Reach { segment, s, h })
    }

    /// Where the self-clearance bound taken at sample `from` stays at or above `floor` and
    /// above zero: the nearest pair's `value` less the most any pair can have closed in
    /// ([`SampleTravel::itself`]), or else each pair's `pairs` bound less its own approach
    /// ([`SampleTravel::pairs`]), whichever holds farther.
    pub fn self_reach(
        &self,
        from: usize,
        value: f64,
        pairs: &[f64; PAIRS],
        floor: f64,
    ) -> Option<Reach> {
        let (segment, sweeps, s) = self.segment_of(from)?;
        let whole = reach(std::iter::once((value, sweeps.itself)), floor);
        let per_pair = reach(pairs.iter().copied().zip(sweeps.pairs), floor);
        let h = match (whole, per_pair) {
            (Some(a), Some(b)) => Some(a.max(b)),
            (a, b) => a.or(b),
        };
        h.map(|h| Reach { segment, s, h })
    }

    /// Whether `sample` is within `reach`.
    pub fn within(&self, reach: &Reach, sample: usize) -> bool {
        self.on_path[sample].is_some_and(|point| {
            point.segment == reach.segment && (point.s - reach.s).abs() <= reach.h
        })
    }

    /// Per link, the most it can move between a reach's sample and any sample within it.
    pub fn links_within(&self, reach: &Reach) -> [f64; LINK_COUNT] {
        self.segments[reach.segment]
            .links
            .map(|whole| part(whole, reach.h))
    }

    /// The most any checked pair can close in between a reach's sample and any sample
    /// within it.
    pub fn itself_within(&self, reach: &Reach) -> f64 {
        part(self.segments[reach.segment].itself, reach.h)
    }

    /// Per checked pair, the most its links can close in between a reach's sample and any
    /// sample within it.
    pub fn pairs_within(&self, reach: &Reach) -> [f64; PAIRS] {
        self.segments[reach.segment]
            .pairs
            .map(|whole| part(whole, reach.h))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::RobotProfile;
    use crate::scene::cluttered::cluttered;
    use crate::time_law::{CONTROL_PERIOD, MotionLimits};
    use rand::{RngExt, SeedableRng};

    /// A trajectory through three random configurations in the Panda's joint ranges, timed
    /// for streaming.
    fn random_trajectory(rng: &mut rand_chacha::ChaCha8Rng) -> Trajectory {
        let profile = RobotProfile::panda();
        let waypoints: Vec<JointVector> = (0..3)
            .map(|_| {
                let mut q = JointVector::from_fn(|_, _| rng.random_range(-2.5..=2.5));
                profile.limits.clamp(&mut q);
                q
            })
            .collect();
        Trajectory::new(&waypoints, &MotionLimits::streaming(&profile.limits))
    }

    /// The positions are the command stream's to the bit, and between any two samples of a
    /// trajectory, on one segment or not, each bound is at least the checker's bound of their
    /// difference in joint space, and within the allowance of it.
    #[test]
    fn the_bounds_along_a_segment_hold_the_checkers_bounds_of_the_samples_difference() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let checker =
            ValidityChecker::new(&cluttered(&mut rng), crate::collision::LinkModel::CAPSULES);
        let (mut on_one_segment, mut across) = (0, 0);
        for _ in 0..20 {
            let trajectory = random_trajectory(&mut rng);
            let travel = SampleTravel::new(&trajectory, CONTROL_PERIOD, &checker);
            let commanded: Vec<JointVector> = trajectory
                .samples(CONTROL_PERIOD)
                .map(|sample| sample.position)
                .collect();
            assert_eq!(travel.positions(), &commanded[..]);
            let count = commanded.len();
            for _ in 0..200 {
                let from = rng.random_range(0..count);
                let to = rng.random_range(from..count);
                let delta = commanded[to] - commanded[from];
                let within = |bound: f64, exact: f64| {
                    assert!(
                        bound >= exact,
                        "{bound} below {exact}, samples {from} to {to}"
                    );
                    assert!(bound <= exact + 2.0 * ROUNDING_ALLOWANCE);
                };
                let links = travel.links(from, to);
                for (bound, exact) in links.iter().zip(checker.link_travel(&delta)) {
                    within(*bound, exact);
                }
                within(travel.itself(from, to), checker.self_sweep(&delta));
                for (bound, exact) in travel
                    .pairs(from, to)
                    .iter()
                    .zip(checker.pair_sweeps(&delta))
                {
                    within(*bound, exact);
                }
                if travel.along(from, to).is_some() {
                    on_one_segment += 1;
                } else {
                    across += 1;
                }
            }
        }
        assert!(
            on_one_segment > 1000 && across > 500,
            "{on_one_segment}, {across}"
        );
    }

    /// Turning the base alone moves no checked pair's links against each other but the base
    /// link's pairs: the others' bounds stay exactly zero, with no allowance, so a clearance
    /// carried along such a motion keeps its value to the bit.
    #[test]
    fn what_the_segment_does_not_move_keeps_its_bound_exactly() {
        let profile = RobotProfile::panda();
        let motion = MotionLimits::streaming(&profile.limits);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(6);
        let checker =
            ValidityChecker::new(&cluttered(&mut rng), crate::collision::LinkModel::CAPSULES);
        let start = JointVector::from([-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707]);
        let mut goal = start;
        goal[0] = 1.2;
        let trajectory = Trajectory::new(&[start, goal], &motion);
        let travel = SampleTravel::new(&trajectory, CONTROL_PERIOD, &checker);
        let last = travel.positions().len() - 1;
        for (from, to) in [(0, 1), (0, last), (last / 3, last / 2), (last - 1, last)] {
            let pairs = travel.pairs(from, to);
            for (pair, &(first, _)) in SELF_COLLISION_PAIRS.iter().enumerate() {
                if first == 0 {
                    assert!(pairs[pair] > 0.0, "pair {pair} with the base link");
                } else {
                    assert_eq!(pairs[pair], 0.0, "pair {pair}, samples {from} to {to}");
                }
            }
            assert!(travel.links(from, to)[LINK_COUNT - 1] > 0.0);
        }
    }

    /// Within a reach every bound it was taken for stays at or above its floor, measured by
    /// the checker's own bounds of the samples' difference in joint space; the first sample
    /// of the segment past the reach is within a hair of running below it; and a reach is
    /// not empty where the bound starts well above its floor.
    #[test]
    fn within_a_reach_the_bounds_stay_above_their_floor() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let checker =
            ValidityChecker::new(&cluttered(&mut rng), crate::collision::LinkModel::CAPSULES);
        let (mut inside, mut past) = (0, 0);
        for _ in 0..20 {
            let trajectory = random_trajectory(&mut rng);
            let travel = SampleTravel::new(&trajectory, CONTROL_PERIOD, &checker);
            let positions = travel.positions();
            for _ in 0..50 {
                let from = rng.random_range(0..positions.len());
                let links: [f64; LINK_COUNT] = std::array::from_fn(|_| rng.random_range(0.05..0.5));
                let pairs: [f64; PAIRS] = std::array::from_fn(|_| rng.random_range(0.05..0.5));
                let value = pairs.iter().copied().fold(f64::INFINITY, f64::min);
                let floor = rng.random_range(0.0..0.04);
                let reaches = [
                    travel.links_reach(from, &[&links], floor),
                    travel.self_reach(from, value, &pairs, floor),
                    travel.arm_reach(from, value, floor),
                ];
                let bounds = |to: usize| {
                    let delta = positions[to] - positions[from];
                    let per_link = links
                        .iter()
                        .zip(checker.link_travel(&delta))
                        .map(|(value, moved)| value - moved)
                        .fold(f64::INFINITY, f64::min);
                    let per_pair = pairs
                        .iter()
                        .zip(checker.pair_sweeps(&delta))
                        .map(|(value, moved)| value - moved)
                        .fold(f64::INFINITY, f64::min);
                    let itself = (value - checker.self_sweep(&delta)).max(per_pair);
                    [per_link, itself, value - checker.sweep(&delta)]
                };
                for (kind, reach) in reaches.iter().enumerate() {
                    let reach = reach.expect("every bound starts above its floor");
                    let segment = |to: usize| travel.on_path[to].map(|point| point.segment);
                    let mut to = from;
                    while to + 1 < positions.len() && travel.within(&reach, to + 1) {
                        to += 1;
                        let bound = bounds(to)[kind];
                        assert!(
                            bound >= floor && bound > 0.0,
                            "{kind}: {bound} below {floor}"
                        );
                        inside += 1;
                    }
                    if to + 1 < positions.len() && segment(to + 1) == segment(from) {
                        let bound = bounds(to + 1)[kind];
                        assert!(bound < floor + 1e-9, "{kind}: past the reach at {bound}");
                        past += 1;
                    }
                }
            }
        }
        assert!(
            inside > 10_000 && past > 500,
            "{inside} inside, {past} past"
        );
    }
}
