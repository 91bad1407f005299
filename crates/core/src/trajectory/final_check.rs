//! The final dense check of a timed trajectory, the last thing that runs before it is
//! returned: every 1 ms sample against the scene, the arm itself, the floor and every limit
//! of the robot profile, exactly as the robot will receive it.
//!
//! # Behaviour
//! The trajectory is sampled at the robot's control period ([`CONTROL_PERIOD`]), whatever
//! period the response uses, from 0 to the first sample at or after its end. Each sample is
//! checked with the plan's [`ValidityChecker`] (the selected link model against the boxes
//! and the floor, and Franka's self-collision capsules), and against the profile's joint
//! ranges. Velocity, acceleration and jerk are the robot's own estimates, by the rules of
//! [`super::command_stream`] that the simulated Panda enforces too: backward differences of
//! the positions at 1 ms, with the robot at rest at the first sample before the motion and
//! holding the last one after it. The first sample that breaks a rule is reported with its
//! index, time, the rule and by how much. The check also keeps the smallest clearance from a
//! box, from the floor and between the self-collision capsules over every sample, so it runs
//! to the end even after a failure: the closest pairs it reports are those of the whole
//! trajectory.
//!
//! Every sample is checked, but not every sample needs a query. A clearance measured at one
//! sample, less how far any arm point can have moved since ([`ValidityChecker::link_travel`]
//! per link, or along one segment the lesser of `|Δs|` times the segment's and the bound
//! from the links' speeds where the clearance was measured, [`SampleTravel::link_speeds`];
//! for itself [`ValidityChecker::self_sweep`] and, where that runs down,
//! [`ValidityChecker::pair_sweeps`] per checked pair, `|Δs|` times the segment's), bounds it
//! at every later sample; the
//! box, floor and self-clearances are measured again only where their bound falls to half
//! its last value or to zero, the boxes through the sphere cover's SIMD bound
//! ([`ValidityChecker::box_bound`]). A sample whose bounds stay above zero is free; every
//! other sample is measured exactly ([`ValidityChecker::check_state`]), so each sample in
//! contact is found and reported as an exhaustive check would. The closest pairs are exact
//! too: each sample whose bound does not exceed the least value found so far gets a fresh
//! bound and, where that does not prove it larger, the exact query (for the self-clearance,
//! only of the pairs whose own bound does not exceed it: [`ValidityChecker::self_clearances_below`]);
//! no sample passed over can hold the least. A test compares the whole answer with measuring
//! every sample, bit for bit.
//!
//! Along one segment every bound falls in proportion to `|Δs|`, so how far a bound carries
//! before it runs down is worked out once, where it is taken: a reach in `s`
//! ([`SampleTravel::links_reach`], [`SampleTravel::self_reach`],
//! [`SampleTravel::arm_reach`]), confirmed by the same arithmetic that bounds each sample.
//! Every later sample only compares its own `s` with it. A sample on another segment than
//! the bound's takes the bound again.
//!
//! The planner's checks and the time law make a failure impossible by construction (the arm
//! moves only on motion-checked segments, under limits with Franka's margins below the
//! robot's); this check is there so that a broken assumption is never returned as success.
//!
//! # Cost
//! Per 1 ms sample, a position on the path, the robot's rules and one comparison of `s` per
//! pass; where a bound runs down (every few samples far from obstacles, every sample in
//! contact), a forward kinematics, a bound and its reach (a division per link or pair);
//! an exact state check where the bounds prove nothing; the closest pairs add a handful of
//! exact queries near each closest approach.

pub use super::command_stream::Quantity;
use super::command_stream::{CommandStream, HOLD_CYCLES, LimitBreach};
use super::sample_travel::{LinkSpeeds, Reach, SampleTravel};
use super::timing::Trajectory;
use crate::collision::arm_clearance;
use crate::collision::link_model::{LINK_COUNT, least_of_links};
use crate::collision::self_capsules::SELF_COLLISION_PAIRS;
use crate::collision::{Clearance, FloorClearance, Obstacles, SelfClearance, SelfClearances};
use crate::planner::{Hazard, ValidityChecker};
use crate::robot::{ArmState, JointLimits, JointVector, forward_kinematics};
use crate::time_law::CONTROL_PERIOD;
use std::collections::BTreeMap;

/// A clearance and the sample where it was smallest.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AtSample<T> {
    pub value: T,
    pub sample: usize,
}

impl<T> AtSample<T> {
    /// The sample's time, s.
    pub fn t(&self) -> f64 {
        self.sample as f64 * CONTROL_PERIOD
    }
}

/// Which rule a sample broke.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Violation {
    /// The arm touches a box, itself or the floor.
    Collision(Hazard),
    /// A joint outside its range, or moving faster, accelerating or jerking more than its
    /// limit (1-based joint number, the value, the limit it breaks).
    Limit {
        quantity: Quantity,
        joint: usize,
        value: f64,
        limit: f64,
    },
}

impl From<LimitBreach> for Violation {
    fn from(breach: LimitBreach) -> Self {
        Violation::Limit {
            quantity: breach.quantity,
            joint: breach.joint,
            value: breach.value,
            limit: breach.limit,
        }
    }
}

/// The first sample that broke a rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Failure {
    /// Index of the 1 ms sample; samples past the end are the robot holding the goal.
    pub sample: usize,
    pub violation: Violation,
}

impl Failure {
    /// The sample's time, s.
    pub fn t(&self) -> f64 {
        self.sample as f64 * CONTROL_PERIOD
    }

    /// The check's name on the wire: `collision`, `self_collision`, `floor`, `position`,
    /// `velocity`, `acceleration` or `jerk`.
    pub fn check(&self) -> &'static str {
        match self.violation {
            Violation::Collision(Hazard::Box(_)) => "collision",
            Violation::Collision(Hazard::SelfCollision(_)) => "self_collision",
            Violation::Collision(Hazard::Floor(_)) => "floor",
            Violation::Limit { quantity, .. } => quantity.as_str(),
        }
    }

    /// By how much the rule is broken: the penetration depth (m) of a contact, or how far
    /// the value lies beyond its limit.
    pub fn excess(&self) -> f64 {
        match self.violation {
            Violation::Collision(hazard) => -hazard.distance(),
            // A range is broken on one side, a rate limit by its magnitude.
            Violation::Limit {
                quantity: Quantity::Position,
                value,
                limit,
                ..
            } => (value - limit).abs(),
            Violation::Limit { value, limit, .. } => value.abs() - limit,
        }
    }
}

impl Failure {
    /// The failure in words, naming obstacles as `obstacles` does.
    pub fn describe<'a>(&'a self, obstacles: &'a Obstacles) -> DescribedFailure<'a> {
        DescribedFailure {
            failure: self,
            obstacles,
        }
    }
}

/// A failure with the names of its scene's obstacles ([`Failure::describe`]).
pub struct DescribedFailure<'a> {
    failure: &'a Failure,
    obstacles: &'a Obstacles,
}

impl std::fmt::Display for DescribedFailure<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let failure = self.failure;
        write!(f, "sample {} (t = {:.3} s): ", failure.sample, failure.t())?;
        match failure.violation {
            Violation::Collision(hazard) => write!(
                f,
                "the arm touches {}, {:.6} m deep",
                hazard.describe(self.obstacles),
                failure.excess()
            ),
            Violation::Limit {
                quantity,
                joint,
                value,
                limit,
            } => write!(
                f,
                "joint {joint} {} {value} {unit} is beyond the limit {limit} {unit} by {:.6}",
                quantity.as_str(),
                failure.excess(),
                unit = quantity.unit()
            ),
        }
    }
}

/// What the final check found.
#[derive(Debug, Clone, PartialEq)]
pub struct FinalCheck {
    /// 1 ms samples of the motion checked (the hold samples not counted).
    pub samples: usize,
    /// The closest link–box pair over the checked samples; `None` without boxes.
    pub min_clearance: Option<AtSample<Clearance>>,
    /// The closest pair of self-collision capsules.
    pub min_self_clearance: Option<AtSample<SelfClearance>>,
    /// The lowest link above the floor; `None` without a floor.
    pub min_floor_clearance: Option<AtSample<FloorClearance>>,
    /// The first sample that broke a rule; `None` when every sample passed.
    pub failure: Option<Failure>,
}

impl FinalCheck {
    pub fn passed(&self) -> bool {
        self.failure.is_none()
    }
}

/// Checks every 1 ms sample of `trajectory` ([`Trajectory::samples`] at the control period,
/// the command stream the robot client streams) with `checker` and against `limits`. The
/// caller bounds the count ([`Trajectory::commands`]).
pub fn final_check(
    trajectory: &Trajectory,
    checker: &ValidityChecker,
    limits: &JointLimits,
) -> FinalCheck {
    let travel = SampleTravel::new(trajectory, CONTROL_PERIOD, checker);
    let positions = travel.positions();
    let bounds = SampleBounds::measure(&travel);
    let collision = bounds.first_contact();
    let limit = first_limit_breach(positions, trajectory.start(), limits);
    let failure = match (collision, limit) {
        (Some(c), Some(l)) => Some(if c.sample <= l.sample { c } else { l }),
        (c, l) => c.or(l),
    };
    FinalCheck {
        samples: positions.len(),
        min_clearance: bounds.least(
            ClearanceKind::Boxes,
            |e| e.clearance,
            |checker, arm, _, _| {
                arm_clearance(arm, checker.obstacles(), checker.link_model()).map(|c| (c, None))
            },
            |c| c.distance,
        ),
        min_self_clearance: bounds.least(
            ClearanceKind::SelfCollision,
            |e| Some(e.self_clearance),
            |checker, arm, bounds, least| {
                let clearances = checker.self_clearances_below(arm, bounds, least);
                Some((clearances.nearest, Some(clearances)))
            },
            |c| c.distance,
        ),
        min_floor_clearance: bounds.least(
            ClearanceKind::Floor,
            |e| e.floor,
            |checker, arm, _, _| checker.floor_clearance(arm).map(|c| (c, None)),
            |c| c.distance,
        ),
        failure,
    }
}

/// The first sample whose command the robot would refuse: out of range, or moving faster,
/// accelerating or jerking more than the limits by its own 1 ms differences, with the robot at
/// rest at the start before the motion and holding the last command after it.
fn first_limit_breach(
    positions: &[JointVector],
    start: JointVector,
    limits: &JointLimits,
) -> Option<Failure> {
    let mut stream = CommandStream::at_rest(start, limits);
    let motion = positions.iter().copied().enumerate();
    for (sample, q) in motion {
        if let Err(breach) = stream.command(&q) {
            return Some(Failure {
                sample,
                violation: breach.into(),
            });
        }
    }
    (positions.len()..positions.len() + HOLD_CYCLES).find_map(|sample| {
        stream.command(&stream.last()).err().map(|breach| Failure {
            sample,
            violation: breach.into(),
        })
    })
}

/// The three clearances the check keeps the least of.
#[derive(Debug, Clone, Copy)]
enum ClearanceKind {
    Boxes,
    Floor,
    SelfCollision,
}

/// A sample's exact clearances, as [`ValidityChecker::check_state`] measures them.
#[derive(Debug, Clone, Copy)]
struct Exact {
    clearance: Option<Clearance>,
    self_clearance: SelfClearance,
    floor: Option<FloorClearance>,
    contact: Option<Hazard>,
}

impl Exact {
    /// The clearances as bounds: box, floor, self (infinite where the scene has no boxes or
    /// no floor).
    fn bounds(&self) -> [f64; 3] {
        [
            self.clearance.map_or(f64::INFINITY, |c| c.distance),
            self.floor.map_or(f64::INFINITY, |c| c.distance),
            self.self_clearance.distance,
        ]
    }
}

/// Per link, its value less how far it can have moved: the least over the links.
fn least_less_moved(values: &[f64; LINK_COUNT], moved: &[f64; LINK_COUNT]) -> f64 {
    (0..LINK_COUNT)
        .map(|link| values[link] - moved[link])
        .fold(f64::INFINITY, f64::min)
}

/// Where the box and floor bounds were taken, their values there per link, and the samples
/// they carry to without running down to half their least value or to zero.
#[derive(Debug, Clone, Copy)]
struct EnvironmentAnchor {
    sample: usize,
    boxes: [f64; LINK_COUNT],
    floor: [f64; LINK_COUNT],
    /// How fast each link moves here, where the link model allows the bound.
    speeds: Option<LinkSpeeds>,
    reach: Option<Reach>,
    /// Lower bounds on the box and floor clearance at every sample within `reach`.
    within: [f64; 2],
}

impl EnvironmentAnchor {
    fn new(
        travel: &SampleTravel,
        sample: usize,
        arm: &ArmState,
        boxes: [f64; LINK_COUNT],
        floor: [f64; LINK_COUNT],
    ) -> Self {
        let least = least_of_links(&boxes).min(least_of_links(&floor));
        let speeds = travel.link_speeds(sample, arm);
        let reach = travel.links_reach(sample, &[&boxes, &floor], speeds.as_ref(), 0.5 * least);
        let within = reach.map_or([f64::NEG_INFINITY; 2], |reach| {
            let moved = travel.links_within(&reach, speeds.as_ref());
            [
                least_less_moved(&boxes, &moved),
                least_less_moved(&floor, &moved),
            ]
        });
        EnvironmentAnchor {
            sample,
            boxes,
            floor,
            speeds,
            reach,
            within,
        }
    }

    /// Whether `sample` is within the bounds' reach.
    fn holds_at(&self, travel: &SampleTravel, sample: usize) -> bool {
        self.reach
            .is_some_and(|reach| travel.within(&reach, sample))
    }

    /// Lower bounds on the box and floor clearance at `sample`: per link, its value here less
    /// how far it can have moved since, the least over the links.
    fn moved(&self, travel: &SampleTravel, sample: usize) -> [f64; 2] {
        let moved = travel.links(self.sample, sample, self.speeds.as_ref());
        [
            least_less_moved(&self.boxes, &moved),
            least_less_moved(&self.floor, &moved),
        ]
    }
}

/// Where the self-clearance bounds were last taken: the nearest pair's clearance there, and
/// a lower bound on every checked pair's.
#[derive(Debug, Clone, Copy)]
struct SelfAnchor {
    sample: usize,
    value: f64,
    pairs: [f64; PAIRS],
}

/// How many pairs the self-collision check measures.
const PAIRS: usize = SELF_COLLISION_PAIRS.len();

impl SelfAnchor {
    fn new(sample: usize, clearances: &SelfClearances) -> Self {
        SelfAnchor {
            sample,
            value: clearances.nearest.distance,
            pairs: clearances.pairs,
        }
    }

    /// An anchor where only the nearest pair's clearance is known: it bounds every pair.
    fn nearest_only(sample: usize, value: f64) -> Self {
        SelfAnchor {
            sample,
            value,
            pairs: [value; PAIRS],
        }
    }

    /// A lower bound on the self-clearance at `sample`: the nearest pair's value here less
    /// the most any pair can have closed in since ([`SampleTravel::itself`]), and where that
    /// is not above `wanted`, the least over the pairs of each one's bound less its own
    /// approach ([`SampleTravel::pairs`]), which is seldom as near.
    fn moved(&self, travel: &SampleTravel, sample: usize, wanted: f64) -> f64 {
        let whole = self.value - travel.itself(self.sample, sample);
        if whole > wanted {
            return whole;
        }
        self.pair_bounds(travel, sample)
            .into_iter()
            .fold(f64::INFINITY, f64::min)
    }

    /// Per checked pair, a lower bound on its clearance at `sample`: the larger of the nearest
    /// pair's value here less the most any pair can have closed in since, and the pair's own
    /// bound less its own approach.
    fn pair_bounds(&self, travel: &SampleTravel, sample: usize) -> [f64; PAIRS] {
        let whole = self.value - travel.itself(self.sample, sample);
        let approach = travel.pairs(self.sample, sample);
        std::array::from_fn(|pair| whole.max(self.pairs[pair] - approach[pair]))
    }

    /// The samples the bounds carry to without running down to half the nearest pair's
    /// value or to zero, and a lower bound on the self-clearance at every one of them.
    fn hold(self, travel: &SampleTravel) -> HeldSelf {
        let reach = travel.self_reach(self.sample, self.value, &self.pairs, 0.5 * self.value);
        let within = reach.map_or(f64::NEG_INFINITY, |reach| {
            let per_pair = travel
                .pairs_within(&reach)
                .iter()
                .zip(&self.pairs)
                .map(|(approach, bound)| bound - approach)
                .fold(f64::INFINITY, f64::min);
            (self.value - travel.itself_within(&reach)).max(per_pair)
        });
        HeldSelf {
            anchor: self,
            reach,
            within,
        }
    }
}

/// A self-clearance anchor with where its bounds hold ([`SelfAnchor::hold`]).
#[derive(Debug, Clone, Copy)]
struct HeldSelf {
    anchor: SelfAnchor,
    reach: Option<Reach>,
    within: f64,
}

impl HeldSelf {
    fn holds_at(&self, travel: &SampleTravel, sample: usize) -> bool {
        self.reach
            .is_some_and(|reach| travel.within(&reach, sample))
    }

    /// The bound at `sample`, per pair where the whole arm's runs below half the value.
    fn moved(&self, travel: &SampleTravel, sample: usize) -> f64 {
        self.anchor.moved(travel, sample, 0.5 * self.anchor.value)
    }
}

/// A run of samples whose bounds come from the same two anchors: its first sample, where
/// at least one of them was taken, and every later sample up to the next stretch, each within
/// both anchors' reach.
#[derive(Debug, Clone, Copy)]
struct Stretch {
    first: usize,
    /// The first sample's lower bounds on the box, floor and self-clearance.
    at_first: [f64; 3],
    /// Lower bounds on the same at every later sample of the stretch: the anchors' own
    /// `within`, copied here because the closest-pair search reads them at every sample (read
    /// through the anchors, the final check took 138.1 M instructions instead of 137.6 M on
    /// the quick 5-box pipeline, callgrind).
    within: [f64; 3],
    /// The anchors: indices into [`SampleBounds`]' environments and selves.
    environment: usize,
    itself: usize,
}

/// Lower bounds on every sample's clearances, as stretches of samples carried from their
/// anchors, and the exact clearances of the samples that were measured.
struct SampleBounds<'a> {
    travel: &'a SampleTravel<'a>,
    positions: &'a [JointVector],
    checker: &'a ValidityChecker,
    stretches: Vec<Stretch>,
    environments: Vec<EnvironmentAnchor>,
    selves: Vec<HeldSelf>,
    exact: BTreeMap<usize, Exact>,
}

impl<'a> SampleBounds<'a> {
    /// One pass over the samples. A sample's bounds are those of the last sample where they
    /// were taken (its anchor) less how far the arm can have moved since: per link for the
    /// boxes and the floor ([`ValidityChecker::link_travel`]), for itself the whole arm's
    /// approach and, where that runs down, each checked pair's ([`SelfAnchor::moved`]). They
    /// are taken again where that falls to half the anchor's least value or to zero: the box
    /// bounds from the sphere cover (one lane a link), the floor and the self-clearance
    /// exactly, and every clearance exactly where the cover proves nothing.
    ///
    /// Along one segment every bound loses `|Δs|` times a constant, so where it runs down is
    /// found once per anchor, as a reach in `s` ([`SampleTravel::links_reach`],
    /// [`SampleTravel::self_reach`]); each later sample only compares its `s` with it. A
    /// sample on another segment than its anchor takes the bounds again.
    fn measure(travel: &'a SampleTravel<'a>) -> Self {
        let (positions, checker) = (travel.positions(), travel.checker());
        // On the 5-box problems of `cargo bench --bench planners` about one sample in seven
        // takes its bounds again: room for one in four spares most of the growing.
        let mut bounds = SampleBounds {
            travel,
            positions,
            checker,
            stretches: Vec::with_capacity(positions.len() / 4),
            environments: Vec::with_capacity(positions.len() / 4),
            selves: Vec::with_capacity(positions.len() / 4),
            exact: BTreeMap::new(),
        };
        for (sample, q) in positions.iter().enumerate() {
            let environment = bounds
                .environments
                .last()
                .filter(|anchor| anchor.holds_at(travel, sample));
            let itself = bounds
                .selves
                .last()
                .filter(|anchor| anchor.holds_at(travel, sample));
            let (environment_holds, self_holds) = (environment.is_some(), itself.is_some());
            if environment_holds && self_holds {
                continue;
            }
            let [boxes, floor] =
                environment.map_or([f64::NEG_INFINITY; 2], |a| a.moved(travel, sample));
            let self_clearance = itself.map_or(f64::NEG_INFINITY, |a| a.moved(travel, sample));
            let arm = forward_kinematics(q);
            // `None`: the environment's bounds still stand; `Some(None)`: the cover proves
            // nothing here.
            let fresh = (!environment_holds).then(|| {
                checker
                    .link_box_bounds(&arm)
                    .map(|boxes| (boxes, checker.link_floors_at(&arm)))
            });
            let measured_self = (!self_holds).then(|| checker.self_clearances_at(&arm));
            let self_value = measured_self.map_or(self_clearance, |c| c.nearest.distance);
            let cheap = match fresh {
                None => Some([boxes, floor]),
                Some(Some((boxes, floor))) => {
                    Some([least_of_links(&boxes), least_of_links(&floor)])
                }
                Some(None) => None,
            };
            let at_first = match cheap {
                Some([boxes, floor]) if floor > 0.0 && self_value > 0.0 => {
                    if let Some(Some((boxes, floor))) = fresh {
                        bounds
                            .environments
                            .push(EnvironmentAnchor::new(travel, sample, &arm, boxes, floor));
                    }
                    if let Some(clearances) = measured_self {
                        bounds
                            .selves
                            .push(SelfAnchor::new(sample, &clearances).hold(travel));
                    }
                    [boxes, floor, self_value]
                }
                _ => {
                    let [boxes, floor, exact_self] = bounds.exact_at(sample).bounds();
                    bounds.environments.push(EnvironmentAnchor::new(
                        travel,
                        sample,
                        &arm,
                        [boxes; LINK_COUNT],
                        [floor; LINK_COUNT],
                    ));
                    let anchor = measured_self.map_or_else(
                        || SelfAnchor::nearest_only(sample, exact_self),
                        |clearances| SelfAnchor::new(sample, &clearances),
                    );
                    bounds.selves.push(anchor.hold(travel));
                    [boxes, floor, exact_self]
                }
            };
            let (environment, itself) = (bounds.environments.len() - 1, bounds.selves.len() - 1);
            let [boxes_within, floor_within] = bounds.environments[environment].within;
            bounds.stretches.push(Stretch {
                first: sample,
                at_first,
                within: [boxes_within, floor_within, bounds.selves[itself].within],
                environment,
                itself,
            });
        }
        bounds
    }

    /// The later samples of `stretch` where its bound on clearance `column` (box, floor,
    /// self) is above `least`: carried from the stretch's anchor, as in [`SampleBounds::measure`].
    fn above(&self, stretch: &Stretch, column: usize, least: f64) -> Option<Reach> {
        let floor = least.next_up();
        if column == ClearanceKind::SelfCollision as usize {
            let anchor = &self.selves[stretch.itself].anchor;
            self.travel
                .self_reach(anchor.sample, anchor.value, &anchor.pairs, floor)
        } else {
            let anchor = &self.environments[stretch.environment];
            let values = [&anchor.boxes, &anchor.floor][column];
            self.travel
                .links_reach(anchor.sample, &[values], anchor.speeds.as_ref(), floor)
        }
    }

    /// Measures sample `sample` exactly and keeps it.
    fn exact_at(&mut self, sample: usize) -> Exact {
        let state = self.checker.check_state(&self.positions[sample]);
        let exact = Exact {
            clearance: state.clearance,
            self_clearance: state.self_clearance,
            floor: state.floor,
            contact: state.contact(),
        };
        self.exact.insert(sample, exact);
        exact
    }

    /// The first sample in contact. Every sample whose bounds did not prove it free was
    /// measured exactly, so this is the first contact of all the samples.
    fn first_contact(&self) -> Option<Failure> {
        self.exact.iter().find_map(|(&sample, exact)| {
            exact.contact.map(|hazard| Failure {
                sample,
                violation: Violation::Collision(hazard),
            })
        })
    }

    /// The least exact value of one clearance over every sample, at the first sample that
    /// has it. The samples are visited in order with the least found so far: a sample whose
    /// lower bound exceeds it cannot hold the least and is passed over. That bound is its
    /// stretch's (its own at the stretch's first sample; at the later ones, the stretch's
    /// least where that exceeds the least found, else its anchor's carried, within the reach
    /// where it stays above: [`SampleBounds::above`]), or the last fresh one's, within its
    /// reach (a box or floor bound less how far any arm point can have moved, the
    /// self-clearance's per checked pair). Any other sample gets a fresh bound (the sphere
    /// cover's for the boxes) and, where that does not exceed the least either, that
    /// clearance is measured exactly (`measure`, the query [`ValidityChecker::check_state`]
    /// makes; for the self-clearance, given each pair's bound from the stretch's anchor, only
    /// of the pairs whose bound does not exceed the least, the others keeping their bounds).
    /// A measured value above the least is not kept: it cannot be the least (and, for the
    /// self-clearance, may be a bound). The least found only falls, so no sample passed over
    /// can hold it; then the least of the measured samples is taken, ties going to the first.
    fn least<T: Copy>(
        &self,
        quantity: ClearanceKind,
        of_exact: impl Fn(&Exact) -> Option<T>,
        measure: impl Fn(
            &ValidityChecker,
            &ArmState,
            &[f64; PAIRS],
            f64,
        ) -> Option<(T, Option<SelfClearances>)>,
        distance: impl Fn(&T) -> f64,
    ) -> Option<AtSample<T>> {
        let column = quantity as usize;
        let lowest = self
            .stretches
            .iter()
            .min_by(|a, b| a.at_first[column].total_cmp(&b.at_first[column]))?;
        if lowest.at_first[column] == f64::INFINITY {
            // Nothing of the kind in the scene (no boxes, or no floor).
            return None;
        }
        let lowest_bound = lowest.first;
        let mut measured: BTreeMap<usize, T> = self
            .exact
            .iter()
            .filter_map(|(&sample, e)| of_exact(e).map(|v| (sample, v)))
            .collect();
        if !measured.contains_key(&lowest_bound) {
            let value = measure(
                self.checker,
                &forward_kinematics(&self.positions[lowest_bound]),
                &[f64::NEG_INFINITY; PAIRS],
                f64::INFINITY,
            );
            measured.extend(value.map(|(v, _)| (lowest_bound, v)));
        }
        let mut least = measured
            .values()
            .map(&distance)
            .fold(f64::INFINITY, f64::min);
        // The samples after the last fresh bound where it stays above the least found (the
        // least only falls, so they stay passed over): a box or floor bound less how far any
        // arm point can have moved, or the self-clearance's as in `measure`.
        let mut fresh: Option<Reach> = None;
        let carry = |sample: usize, bound: f64, least: f64| match quantity {
            ClearanceKind::SelfCollision => {
                self.travel
                    .self_reach(sample, bound, &[bound; PAIRS], least.next_up())
            }
            ClearanceKind::Boxes | ClearanceKind::Floor => {
                self.travel.arm_reach(sample, bound, least.next_up())
            }
        };
        for (index, stretch) in self.stretches.iter().enumerate() {
            let end = self
                .stretches
                .get(index + 1)
                .map_or(self.positions.len(), |next| next.first);
            // The stretch's later samples where its bound is above the least found, taken
            // when first needed; the least only falls, so they stay passed over.
            let mut above_least: Option<Option<Reach>> = None;
            for sample in stretch.first..end {
                let above = if sample == stretch.first {
                    stretch.at_first[column] > least
                } else {
                    stretch.within[column] > least
                        || above_least
                            .get_or_insert_with(|| self.above(stretch, column, least))
                            .is_some_and(|reach| self.travel.within(&reach, sample))
                };
                if above || fresh.is_some_and(|reach| self.travel.within(&reach, sample)) {
                    continue;
                }
                if let Some(value) = measured.get(&sample) {
                    fresh = carry(sample, distance(value), least);
                    continue;
                }
                let arm = forward_kinematics(&self.positions[sample]);
                let cheap = matches!(quantity, ClearanceKind::Boxes)
                    .then(|| self.checker.box_bound(&arm))
                    .flatten()
                    .filter(|&bound| bound > least);
                fresh = match cheap {
                    Some(bound) => carry(sample, bound, least),
                    None => {
                        // Only the self-clearance's query takes the pairs' bounds.
                        let pair_bounds = match quantity {
                            ClearanceKind::SelfCollision => self.selves[stretch.itself]
                                .anchor
                                .pair_bounds(self.travel, sample),
                            ClearanceKind::Boxes | ClearanceKind::Floor => {
                                [f64::NEG_INFINITY; PAIRS]
                            }
                        };
                        let Some((value, pairs)) = measure(self.checker, &arm, &pair_bounds, least)
                        else {
                            continue;
                        };
                        // A value above the least found cannot be the least (and, for the
                        // self-clearance, need not be measured: it may be a bound).
                        if distance(&value) <= least {
                            measured.insert(sample, value);
                            least = distance(&value);
                        }
                        match pairs {
                            Some(clearances) => self.travel.self_reach(
                                sample,
                                clearances.nearest.distance,
                                &clearances.pairs,
                                least.next_up(),
                            ),
                            None => carry(sample, distance(&value), least),
                        }
                    }
                };
            }
        }
        measured
            .into_iter()
            .min_by(|a, b| {
                distance(&a.1)
                    .total_cmp(&distance(&b.1))
                    .then(a.0.cmp(&b.0))
            })
            .map(|(sample, value)| AtSample { value, sample })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::{LinkModel, LinkShape};
    use crate::robot::RobotProfile;
    use crate::scene::cluttered::cluttered;
    use crate::time_law::MotionLimits;
    use rand::{RngExt, SeedableRng};

    /// The Panda's ready pose, which the tests' trajectories start from or around.
    const READY: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

    /// What the check did before it took bounds: every sample measured exactly.
    fn every_sample_measured(
        trajectory: &Trajectory,
        checker: &ValidityChecker,
        limits: &JointLimits,
    ) -> FinalCheck {
        let positions: Vec<JointVector> = trajectory
            .samples(CONTROL_PERIOD)
            .map(|command| command.position)
            .collect();
        let mut check = FinalCheck {
            samples: positions.len(),
            min_clearance: None,
            min_self_clearance: None,
            min_floor_clearance: None,
            failure: None,
        };
        fn keep<T: Copy>(
            best: &mut Option<AtSample<T>>,
            value: Option<T>,
            sample: usize,
            d: fn(&T) -> f64,
        ) {
            if let Some(value) = value
                && best.as_ref().is_none_or(|b| d(&value) < d(&b.value))
            {
                *best = Some(AtSample { value, sample });
            }
        }
        for (sample, q) in positions.iter().enumerate() {
            let state = checker.check_state(q);
            keep(&mut check.min_clearance, state.clearance, sample, |c| {
                c.distance
            });
            keep(
                &mut check.min_self_clearance,
                Some(state.self_clearance),
                sample,
                |c| c.distance,
            );
            keep(&mut check.min_floor_clearance, state.floor, sample, |c| {
                c.distance
            });
            if let Some(contact) = state.contact() {
                check.failure.get_or_insert(Failure {
                    sample,
                    violation: Violation::Collision(contact),
                });
            }
        }
        if let Some(breach) = first_limit_breach(&positions, trajectory.start(), limits)
            && check.failure.is_none_or(|f| breach.sample < f.sample)
        {
            check.failure = Some(breach);
        }
        check
    }

    /// Taking bounds changes nothing the check answers: over trajectories that pass and that
    /// fail (through obstacles, the floor, the arm itself, and limits made tighter than the
    /// timing's), the answer is the same as measuring every sample, to the last bit.
    #[test]
    fn the_bounds_answer_exactly_what_measuring_every_sample_answers() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let profile = RobotProfile::panda();
        let motion = MotionLimits::streaming(&profile.limits);
        let ready = JointVector::from(READY);
        let padded = LinkModel::new(LinkShape::Capsules, 0.03).unwrap();
        let (mut failed, mut passed) = (0, 0);
        for round in 0..60 {
            let scene = cluttered(&mut rng);
            let model = [LinkModel::CAPSULES, LinkModel::SEGMENTS, padded][round % 3];
            let checker = ValidityChecker::new(&scene, model);
            let waypoints: Vec<JointVector> = (0..3)
                .map(|_| {
                    let mut q = ready + JointVector::from_fn(|_, _| rng.random_range(-0.8..=0.8));
                    profile.limits.clamp(&mut q);
                    q
                })
                .collect();
            let trajectory = Trajectory::new(&waypoints, &motion);
            let mut limits = profile.limits;
            if round % 4 == 0 {
                limits.velocity = limits.velocity.map(|v| v * 0.5);
            }
            let fast = final_check(&trajectory, &checker, &limits);
            let reference = every_sample_measured(&trajectory, &checker, &limits);
            assert_eq!(fast, reference, "round {round}");
            if fast.passed() {
                passed += 1;
            } else {
                failed += 1;
            }
        }
        assert!(
            passed >= 10 && failed >= 10,
            "{passed} passed, {failed} failed"
        );
    }

    /// Trajectories with nothing, or in part nothing, to move: one waypoint, the start
    /// twice, and still segments before, between and after moves. Along a segment that moves
    /// nothing every bound holds without end; the answer is still, to the last bit, that of
    /// measuring every sample.
    #[test]
    fn still_trajectories_answer_what_measuring_every_sample_answers() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let profile = RobotProfile::panda();
        let motion = MotionLimits::streaming(&profile.limits);
        let ready = JointVector::from(READY);
        let mut bent = ready;
        bent[3] += 0.4;
        bent[6] -= 0.5;
        let paths = [
            vec![ready],
            vec![ready, ready],
            vec![ready, ready, bent],
            vec![ready, bent, bent, ready],
            vec![bent, ready, ready],
        ];
        for round in 0..8 {
            let checker = ValidityChecker::new(&cluttered(&mut rng), LinkModel::CAPSULES);
            for (path, waypoints) in paths.iter().enumerate() {
                let trajectory = Trajectory::new(waypoints, &motion);
                assert_eq!(
                    final_check(&trajectory, &checker, &profile.limits),
                    every_sample_measured(&trajectory, &checker, &profile.limits),
                    "round {round}, path {path}"
                );
            }
        }
    }
}
