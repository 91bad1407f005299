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
//! The links also take the bound from the configuration of [`crate::robot::link_sweep`]
//! where a link model allows it (the segments, not the meshes): taken at a sample
//! ([`SampleTravel::link_speeds`], from its forward kinematics, the distance of each control
//! point from each joint axis), no point of a link moves farther than `|Δs|·A + Δs²·B` from
//! there along the segment, `A` the larger of its ends' speeds with [`CONFIGURATION_SLACK`]
//! for the sample lying off the line, `B` their growth. A link's bound is the lesser of the
//! two. Near the base's axes the hand moves far less than the arm's static radii allow:
//! on 30 seeded 5-box problems this took the final check from 123.7 M to 113.3 M
//! instructions (callgrind, `PLANNERS_QUICK=1 cargo bench --bench planners -- pipeline`),
//! the same answers.
//!
//! A bound taken at one sample thus falls with `|Δs|` along its segment, in proportion or
//! as that quadratic, and how far it stays at or above a floor is a [`Reach`]: the quotient
//! of its margin by the segment's bound (or the larger of it and the quadratic's root),
//! shrunk by 1e-12 of itself and then confirmed by the same arithmetic as the bound at a
//! sample. That arithmetic only grows with `|Δs|`, so every sample within the reach keeps
//! the bound above the floor, and a sample asks only whether its own `s` is within it.
//!
//! # Cost
//! Per segment, the five bounds of its motion; per pair of samples on one segment, one
//! multiplication per link or pair instead of one per link or pair and joint (and a
//! multiply-add more per link with the speeds); per link speeds, about 45 cross products and
//! square roots; per reach, one division (and a square root with the speeds) and one
//! confirmation per link or pair, then one comparison per sample.

use super::timing::{PathPoint, Trajectory};
use crate::collision::link_model::LINK_COUNT;
use crate::collision::self_capsules::SELF_COLLISION_PAIRS;
use crate::planner::ValidityChecker;
use crate::robot::link_sweep::{MotionSweeps, fraction_within};
use crate::robot::{ArmState, JointVector};

/// What every bound between two samples of one segment adds (metres) for the rounding of
/// the sample positions.
pub const ROUNDING_ALLOWANCE: f64 = 1e-13;

/// What the speed bound `A` from a configuration adds (metres over a whole segment) for the
/// rounding of that configuration and of its bound: a sample lies within 1e-15 rad of its
/// segment's line per joint, which moves a control point's distance from an axis by at most
/// the arm's 10 m of radii per radian, 7e-14 m for seven joints, so `A`, a sum over at most
/// seven joints of at most 2π rad each, by at most 3e-12 m; the computed `A` is off by far
/// less.
pub const CONFIGURATION_SLACK: f64 = 1e-11;

/// `whole` (a bound over the whole segment) over the part `h` of it, with the allowance for
/// rounding: none where nothing moves (a bound of exactly zero is a sum of zero terms, each
/// a joint that does not move, whose positions are not rounded, or one this bound does not
/// depend on). Where the speed `A` and growth `B` at the sample the part starts from are
/// known (`speed`), the lesser of the two bounds.
fn part(whole: f64, speed: Option<(f64, f64)>, h: f64) -> f64 {
    if whole == 0.0 {
        return 0.0;
    }
    let static_bound = whole * h;
    match speed {
        Some((a, b)) => static_bound.min(a * h + b * h * h) + ROUNDING_ALLOWANCE,
        None => static_bound + ROUNDING_ALLOWANCE,
    }
}

/// The largest part `h` of a segment over which every bound `value` that loses
/// `part(whole, speed, h)` (one per entry of `bounds`) stays at or above `floor` and above
/// zero, if they do so at all. The least exact answer (a quotient, or where the speed is known
/// the larger of it and the quadratic's root) is shrunk a little and then confirmed by `part`
/// itself; `part` only grows with `h`, so the bounds hold over every part up to the answer.
/// An infinite value (no obstacle of its kind) never runs down.
fn reach(
    bounds: impl Iterator<Item = (f64, f64, Option<(f64, f64)>)> + Clone,
    floor: f64,
) -> Option<f64> {
    let target = floor.max(0.0);
    let least = bounds
        .clone()
        .filter(|&(value, whole, _)| whole != 0.0 && value != f64::INFINITY)
        .map(|(value, whole, speed)| {
            let margin = value - ROUNDING_ALLOWANCE - target;
            let static_bound = margin / whole;
            match speed {
                Some((a, b)) if margin > 0.0 => static_bound.max(fraction_within(a, b, margin)),
                _ => static_bound,
            }
        })
        .fold(f64::INFINITY, f64::min);
    let h = if least == f64::INFINITY {
        least
    } else {
        least * (1.0 - 1e-12)
    };
    let holds = bounds.into_iter().all(|(value, whole, speed)| {
        let left = value - part(whole, speed, h);
        value == f64::INFINITY || (left >= floor && left > 0.0)
    });
    (h >= 0.0 && holds).then_some(h)
}

/// Per link, the speed `A` (with [`CONFIGURATION_SLACK`]) and growth `B` of
/// [`MotionSweeps::link_speeds`] at one sample, over its segment's whole motion: bounds for
/// the samples of that segment, from that sample.
#[derive(Debug, Clone, Copy)]
pub struct LinkSpeeds {
    segment: usize,
    links: [(f64, f64); LINK_COUNT],
}

impl LinkSpeeds {
    /// Link `link`'s speed and growth where `segment` is theirs.
    fn on(speeds: Option<&LinkSpeeds>, segment: usize, link: usize) -> Option<(f64, f64)> {
        speeds
            .filter(|speeds| speeds.segment == segment)
            .map(|speeds| speeds.links[link])
    }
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
struct SegmentSweeps<'a> {
    /// The links' bounds, static (`motion.whole()`) and from a configuration.
    motion: MotionSweeps<'a>,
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
    segments: Vec<SegmentSweeps<'a>>,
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
                    motion: checker.link_sweeps_along(&delta),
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
    fn along(&self, from: usize, to: usize) -> Option<(usize, &SegmentSweeps<'a>, f64)> {
        match (self.on_path[from], self.on_path[to]) {
            (Some(a), Some(b)) if a.segment == b.segment => {
                Some((a.segment, &self.segments[a.segment], (b.s - a.s).abs()))
            }
            _ => None,
        }
    }

    fn delta(&self, from: usize, to: usize) -> JointVector {
        self.positions[to] - self.positions[from]
    }

    /// Per link, its speed and growth at sample `from`, the arm `arm` there: `None` where
    /// `from` lies on no segment or the link model takes the static bound alone.
    pub fn link_speeds(&self, from: usize, arm: &ArmState) -> Option<LinkSpeeds> {
        let (segment, sweeps, _) = self.segment_of(from)?;
        let links = sweeps.motion.link_speeds(arm)?;
        Some(LinkSpeeds {
            segment,
            links: links.map(|(speed, growth)| (speed + CONFIGURATION_SLACK, growth)),
        })
    }

    /// Per link, how far it can have moved from sample `from` to sample `to`, with the
    /// speeds `speeds` taken at `from` where they are its segment's.
    pub fn links(&self, from: usize, to: usize, speeds: Option<&LinkSpeeds>) -> [f64; LINK_COUNT] {
        match self.along(from, to) {
            Some((segment, _, h)) => self.link_parts(segment, speeds, h),
            None => self.checker.link_travel(&self.delta(from, to)),
        }
    }

    /// Per link, how far it can move over the part `h` of segment `segment`, with `speeds`
    /// where they are that segment's.
    fn link_parts(&self, segment: usize, speeds: Option<&LinkSpeeds>, h: f64) -> [f64; LINK_COUNT] {
        let whole = self.segments[segment].motion.whole();
        std::array::from_fn(|link| part(whole[link], LinkSpeeds::on(speeds, segment, link), h))
    }

    /// How far any checked pair can have closed in from sample `from` to sample `to`.
    pub fn itself(&self, from: usize, to: usize) -> f64 {
        match self.along(from, to) {
            Some((_, segment, h)) => part(segment.itself, None, h),
            None => self.checker.self_sweep(&self.delta(from, to)),
        }
    }

    /// Per checked pair, how far its links can have closed in from sample `from` to `to`.
    pub fn pairs(&self, from: usize, to: usize) -> [f64; PAIRS] {
        match self.along(from, to) {
            Some((_, segment, h)) => segment.pairs.map(|whole| part(whole, None, h)),
            None => self.checker.pair_sweeps(&self.delta(from, to)),
        }
    }

    /// The segment sample `from` lies on, its bounds and the sample's place on it.
    fn segment_of(&self, from: usize) -> Option<(usize, &SegmentSweeps<'a>, f64)> {
        self.on_path[from].map(|point| (point.segment, &self.segments[point.segment], point.s))
    }

    /// Where the links' bounds taken at sample `from` (each of `values`, per link, less how
    /// far that link can have moved: [`SampleTravel::links`], with `speeds` taken at `from`)
    /// all stay at or above `floor` and above zero; `None` where that is at no other sample,
    /// or where `from` lies on no segment.
    pub fn links_reach(
        &self,
        from: usize,
        values: &[&[f64; LINK_COUNT]],
        speeds: Option<&LinkSpeeds>,
        floor: f64,
    ) -> Option<Reach> {
        let (segment, sweeps, s) = self.segment_of(from)?;
        let bounds = values.iter().flat_map(|values| {
            (0..LINK_COUNT).map(move |link| {
                (
                    values[link],
                    sweeps.motion.whole()[link],
                    LinkSpeeds::on(speeds, segment, link),
                )
            })
        });
        reach(bounds, floor).map(|h| Reach { segment, s, h })
    }

    /// Where a bound `value` on every arm point's clearance taken at sample `from`, less how
    /// far any arm point can have moved (the segment's [`ValidityChecker::sweep`], in part),
    /// stays at or above `floor` and above zero.
    pub fn arm_reach(&self, from: usize, value: f64, floor: f64) -> Option<Reach> {
        let (segment, sweeps, s) = self.segment_of(from)?;
        reach(std::iter::once((value, sweeps.arm, None)), floor).map(|h| Reach { segment, s, h })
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
        let whole = reach(std::iter::once((value, sweeps.itself, None)), floor);
        let per_pair = reach(
            pairs
                .iter()
                .zip(sweeps.pairs)
                .map(|(&value, whole)| (value, whole, None)),
            floor,
        );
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

    /// Per link, the most it can move between a reach's sample and any sample within it, with
    /// `speeds` taken at that sample.
    pub fn links_within(&self, reach: &Reach, speeds: Option<&LinkSpeeds>) -> [f64; LINK_COUNT] {
        self.link_parts(reach.segment, speeds, reach.h)
    }

    /// The most any checked pair can close in between a reach's sample and any sample
    /// within it.
    pub fn itself_within(&self, reach: &Reach) -> f64 {
        part(self.segments[reach.segment].itself, None, reach.h)
    }

    /// Per checked pair, the most its links can close in between a reach's sample and any
    /// sample within it.
    pub fn pairs_within(&self, reach: &Reach) -> [f64; PAIRS] {
        self.segments[reach.segment]
            .pairs
            .map(|whole| part(whole, None, reach.h))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::{LINKS, RobotProfile, forward_kinematics};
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
                let links = travel.links(from, to, None);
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

    /// With the speeds taken at a sample, no point of a link moves farther between that
    /// sample and a later one on its segment than the bound says, and no link within a reach
    /// comes nearer than its value less the floor; the bound is often well below the static
    /// one, and with the speeds left out it is the static one.
    #[test]
    fn the_bounds_from_a_samples_speeds_hold_the_links_displacements() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let checker =
            ValidityChecker::new(&cluttered(&mut rng), crate::collision::LinkModel::CAPSULES);
        let (mut compared, mut tighter) = (0, 0);
        for _ in 0..20 {
            let trajectory = random_trajectory(&mut rng);
            let travel = SampleTravel::new(&trajectory, CONTROL_PERIOD, &checker);
            let positions = travel.positions();
            let point_on = |arm: &ArmState, link: usize, u: f64| {
                arm.points[LINKS[link].from] * (1.0 - u) + arm.points[LINKS[link].to] * u
            };
            for _ in 0..30 {
                let from = rng.random_range(0..positions.len());
                let start = forward_kinematics(&positions[from]);
                let Some(speeds) = travel.link_speeds(from, &start) else {
                    continue;
                };
                let values: [f64; LINK_COUNT] =
                    std::array::from_fn(|_| rng.random_range(0.02..0.3));
                let floor = rng.random_range(0.0..0.01);
                let reach = travel.links_reach(from, &[&values], Some(&speeds), floor);
                let segment = travel.on_path[from].map(|point| point.segment);
                let later = positions.iter().enumerate().skip(from).take(400);
                for (to, position) in later {
                    if travel.on_path[to].map(|point| point.segment) != segment {
                        break;
                    }
                    let arm = forward_kinematics(position);
                    let bound = travel.links(from, to, Some(&speeds));
                    let static_bound = travel.links(from, to, None);
                    let in_reach = reach.is_some_and(|reach| travel.within(&reach, to));
                    for link in 0..LINK_COUNT {
                        assert!(bound[link] <= static_bound[link]);
                        tighter += usize::from(bound[link] < 0.7 * static_bound[link]);
                        compared += 1;
                        for u in [0.0, 0.4, 1.0] {
                            let moved =
                                (point_on(&arm, link, u) - point_on(&start, link, u)).norm();
                            assert!(
                                moved <= bound[link],
                                "link {link} moved {moved} > {} from {from} to {to}",
                                bound[link]
                            );
                            if in_reach {
                                assert!(values[link] - moved >= floor, "link {link} at {to}");
                            }
                        }
                    }
                }
            }
        }
        assert!(
            compared > 50_000 && tighter * 4 > compared,
            "{tighter} of {compared}"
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
            assert!(travel.links(from, to, None)[LINK_COUNT - 1] > 0.0);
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
                    travel.links_reach(from, &[&links], None, floor),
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
