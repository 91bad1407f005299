//! The validity checker every planner shares: is a configuration free, and is the straight
//! joint-space motion between two configurations free?
//!
//! # Behaviour
//! A state is valid when every link keeps a clearance above zero from every box (with the
//! course's zero-radius links, touching counts as contact), from the floor when the scene has
//! one, and when no checked pair of Franka's self-collision capsules touches
//! ([`self_clearance_in`], margin [`SELF_COLLISION_MARGIN`]). A motion is checked by
//! conservative advancement, link by link: a link with clearance `c` from every box and the
//! floor cannot reach them before it has moved `c`, and [`LinkSweeps`] bounds how far
//! each link moves along the motion, from its ends' distances to the joint axes where the
//! step starts (a link near the base moves far less than the hand, and the hand is seldom
//! as far from the shoulder's axes as the whole arm's [`sweep_radii`] assume; with the
//! meshes model, whose parts are not the links, every link takes
//! [`ArmMeshes::sweep_radii`](crate::collision::arm_meshes::ArmMeshes::sweep_radii) from the
//! hull vertices of every part and the nearest part's clearance); the two links of a checked
//! pair with clearance `s` cannot touch before the far one has moved `s` relative to the
//! base-side one, which only the joints between them do, by at most
//! [`pair_sweep_radii`](crate::collision::arm_arm::pair_sweep_radii) per radian, or, where
//! that static bound is what stops the step short, by what the pair's capsule endpoints'
//! distances from those joints' axes where the step starts allow ([`PairMotionSweeps`]).
//! A measured configuration proves free the stretch of the motion, either way from it, that
//! is shorter than the least of those steps over the links and every pair: the bounds take
//! the joints' speeds as `|Δq_j|`, so they hold backwards as they do forwards. The check
//! measures its next configuration ahead of the stretch proved free so far, by
//! `LOOK_AHEAD` (0.6) of the last configuration's step; where that one's stretch reaches back
//! to what is proved, both join, and where it does not, the gap is closed by stepping from
//! its start as plain conservative advancement does. A configuration found in contact
//! refuses the motion wherever it lies, so the contact a refusal reports need not be the
//! first along the motion.
//! A link never moves as far as its clearance bound within a step, so no configuration of an
//! accepted motion touches a box or the floor, at any resolution: map1's 6.35 mm plate, or a
//! thinner one, cannot be skipped, nor can a link dip into a face and out again between two
//! checks. The steps shrink with the clearance, so a motion that brings a link within
//! [`CONTACT_MARGIN`] (10 µm) of a box or the floor is refused as if it touched. (With a
//! step of at least [`MOTION_RESOLUTION`] near obstacles, as these checks took before, such
//! sub-resolution dips were possible, and the 1 ms final check found two in the course-map
//! plans of `tests/final_check.rs` and `tests/trajectory_limits.rs`.) Self-collision pairs
//! still step by at least [`MOTION_RESOLUTION`] of their approach.
//! The same per-pair bounds let a step skip the self-collision query: each pair's clearance
//! as last measured less its links' possible approach since is a lower bound on it, and
//! while the least of those is above zero and above half of the last measured
//! self-clearance, it stands in for the measurement. A state a motion check returns carries
//! its per-pair bounds into the next motion from it; any other state (measured by
//! [`ValidityChecker::check_state`], or rebuilt from a tree) starts with its self-clearance
//! as every pair's bound.
//!
//! Between a motion's ends the per-link clearances a step divides need not be exact, only
//! lower bounds, taken link by link: where a link's sphere cover
//! ([`crate::collision::arm_spheres`]) is clear of every obstacle by [`CHEAP_STEP_MIN`] or
//! more, its SIMD bound (one lane a link) stands in for the exact query; a nearer link takes
//! the larger of that and its least closed-form clearance less a margin for rounding
//! ([`link_clearance_lower_bound`]), without the exact query's ranking of the whole arm's
//! pairs; the floor's height is exact per link. So only the links near a box pay for closed
//! forms. Only where the least bound is at or below zero, and at the motion's end, is the
//! exact clearance measured. A bound never exceeds the exact clearance, so no step is longer
//! than the exact one and the guarantee above holds; contact is only ever decided by the
//! exact query, and the state a check returns carries the exact clearances of its
//! configuration. The meshes have no cover and are always measured exactly.
//!
//! Whether a single configuration is clear of the scene ([`ValidityChecker::is_free`], the
//! probes of [`super::motion`]) is decided the same way: a link whose cover lane is above
//! zero is clear, and only the others are asked whether they touch a box
//! ([`link_touches_scene`], which measures only the boxes whose bounding boxes meet the
//! link's). That decides as the exact clearance does.
//!
//! Link by link, on 30 of the seeded 5-box problems (capsules, `auto`, `PLANNERS_QUICK=1 cargo
//! bench --bench planners -- pipeline`, callgrind), the planner took 237.7 M instructions
//! before, 215.1 M with the steps' bounds link by link, and 201.3 M with the probes too; the
//! `lab` section's RRT-Connect solves (oriented boxes, cylinders, table, shelf and cage,
//! whose closed forms cost more) 373.6 M instead of 604.0 M. Every path was the same.
//! Before, a step near a box
//! took every link's closed forms (6,500 instructions a step, 40 bounding-box tests and about
//! nine closed forms), and a probe the cover, then the whole arm's closed forms, then nearly
//! always (1,872 of 1,952 times) the exact query as well.
//!
//! Each link's advance is the larger of its static bound and the one from the configuration
//! where the step starts ([`crate::robot::link_sweep`]). On 30 of the seeded 5-box problems
//! of `cargo bench --bench planners` (capsules, `auto`, 100 shortcuts) the per-link static
//! bounds took 36 % fewer steps than the whole arm's (90,698 against 142,158), with the
//! configuration's bound 67 % fewer (47,444), and with the contact margin instead of a
//! 0.5 mm least step near obstacles 59 % fewer (58,043); all planned paths of the same
//! median length.
//!
//! # Cost
//! Measuring ahead and joining the stretches either side proves 1.6 steps' worth of a
//! stretch of even clearance per measurement, against one stepping forward only (five
//! eighths of the measurements), and costs one more measurement where the clearance falls
//! short of the look-ahead. On 30 of the seeded 5-box problems (capsules, `auto`,
//! `PLANNERS_QUICK=1 cargo bench --bench planners -- pipeline`, callgrind, each call of
//! `RrtConnect::solve` counted on its own; the same paths) the planner took a median 3.227 M
//! instructions per plan (mean 4.467 M) stepping forward only, and with a look-ahead of 0.6
//! of the last step 2.526 M (3.670 M); 0.75 took 2.582 M (3.683 M), 0.9 2.690 M (3.779 M),
//! and 0 (no look-ahead, the same steps as before on the new code) 3.289 M (4.548 M).
//!
//! Far from obstacles a step costs one forward kinematics and the sphere cover's SIMD bound
//! (about 30 spheres against each obstacle, eight per instruction), plus a self-collision
//! query when the bound has run down, and a few operations per checked pair; the links
//! within `CHEAP_STEP_MIN` of an obstacle add their closed forms to the cover, and the steps
//! shrink with the nearest link's clearance: a head-on approach takes a few dozen down to
//! the contact margin, a graze at clearance `c` about one per `c` of the link's travel.

use crate::collision::arm_arm::{PairSet, nearest_of, pair_clearances_in};
use crate::collision::arm_boxes::{
    arm_clearance_lower_bound, link_clearance_lower_bound, link_clearance_lower_bounds,
    link_touches_scene,
};
use crate::collision::arm_spheres::{COVER_SLACK, SphereCover};
use crate::collision::link_floor::link_floor_clearances;
use crate::collision::link_model::{LINK_COUNT, least_of_links};
use crate::collision::pair_sweep::{PairMotionSweeps, PairSpeeds, PairSweeps};
use crate::collision::self_capsules::{SELF_COLLISION_MARGIN, SELF_COLLISION_PAIRS};
use crate::collision::spheres_obstacles::ObstacleLanes;
use crate::collision::{
    Clearance, FloorClearance, LinkModel, Obstacles, SelfClearance, SelfClearances, arm_clearance,
    floor_clearance, self_clearance_in, self_clearances_in,
};
use crate::robot::kinematics::sweep_radii;
use crate::robot::link_sweep::{LinkSweeps, MotionSweeps};
use crate::robot::{ArmState, DOF, JointVector, forward_kinematics};
use crate::scene::{Floor, Scene};

/// The least approach (metres) of a self-collision pair a motion check steps by, however near
/// the pair is: the largest it steps over without looking.
pub const MOTION_RESOLUTION: f64 = 0.0005;

/// How near (metres) a motion may bring the arm to a box or the floor: a motion that comes
/// this close is refused as if it touched, which keeps conservative advancement's steps,
/// which shrink with the clearance, from ever becoming endless.
pub const CONTACT_MARGIN: f64 = 1e-5;

/// The least sphere-cover bound (metres) a motion check steps by instead of measuring the
/// exact box clearance: twice the cover's slack, so such a step is at least two thirds of
/// the one the exact clearance would allow.
pub const CHEAP_STEP_MIN: f64 = 2.0 * COVER_SLACK;

/// Where a motion check measures next, past what it has proved free, as a fraction of the
/// last measured point's reach: a point reaches either way along the motion, so one placed
/// ahead of the proved part covers the gap back to it when its reach is not much below the
/// last one's (see the module's cost section for the measured choice).
const LOOK_AHEAD: f64 = 0.6;

/// How many link pairs the self-collision check measures.
const PAIRS: usize = SELF_COLLISION_PAIRS.len();

/// What a configuration is nearest to, or touches: a box, the arm itself, or the floor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Hazard {
    Box(Clearance),
    SelfCollision(SelfClearance),
    Floor(FloorClearance),
}

impl Hazard {
    /// The clearance, metres; ≤ 0 is contact.
    pub fn distance(&self) -> f64 {
        match self {
            Hazard::Box(c) => c.distance,
            Hazard::SelfCollision(c) => c.distance,
            Hazard::Floor(c) => c.distance,
        }
    }
}

impl Hazard {
    /// What the arm touches, as errors say it, naming obstacles as `obstacles` does:
    /// `box 0 (link joint7-end_effector)`, `object "shelf" (link joint7-end_effector)`,
    /// `itself (Franka's capsules of link1 and hand, -0.0120 m apart with the 0.03 m
    /// margin)` or `the floor at z = 0.05 m (link joint7-end_effector, -0.0100 m above it)`.
    pub fn describe<'a>(&'a self, obstacles: &'a Obstacles) -> Described<'a> {
        Described {
            hazard: self,
            obstacles,
        }
    }
}

/// A hazard with the names of its scene's obstacles, for messages ([`Hazard::describe`]).
pub struct Described<'a> {
    hazard: &'a Hazard,
    obstacles: &'a Obstacles,
}

impl std::fmt::Display for Described<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.hazard {
            Hazard::Box(c) => write!(
                f,
                "{} (link {})",
                self.obstacles.label(c.obstacle),
                c.part.name()
            ),
            Hazard::SelfCollision(c) => {
                let (first, second) = c.names();
                write!(
                    f,
                    "itself (Franka's capsules of {first} and {second}, {:.4} m apart with the \
                     {SELF_COLLISION_MARGIN} m margin)",
                    c.distance
                )
            }
            Hazard::Floor(c) => write!(
                f,
                "the floor at z = {} m (link {}, {:.4} m above it)",
                c.floor_height,
                c.part.name(),
                c.distance
            ),
        }
    }
}

/// A configuration with its arm state and clearances.
#[derive(Debug, Clone, Copy)]
pub struct CheckedState {
    pub q: JointVector,
    pub arm: ArmState,
    /// The nearest box; `None` when the scene has no boxes.
    pub clearance: Option<Clearance>,
    /// The nearest checked pair of self-collision capsules; in a state returned by
    /// [`ValidityChecker::check_motion`], possibly a lower bound on it (the pair whose bound,
    /// its clearance as last measured less how far its links may have closed in since, is
    /// lowest).
    pub self_clearance: SelfClearance,
    /// The lowest link above the floor; `None` without a floor.
    pub floor: Option<FloorClearance>,
    /// Every checked pair's self-clearance bound, for a motion check starting here.
    self_bounds: SelfBounds,
}

/// Lower bounds on every checked pair's clearance at one state, and the self-clearance
/// measured last on the way to it, against which [`ValidityChecker::check_motion`] tells when
/// they have run down.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SelfBounds {
    pairs: [f64; PAIRS],
    measured: f64,
}

impl SelfBounds {
    /// The bounds of a state whose nearest pair alone is known: its clearance bounds every
    /// pair.
    fn nearest_only(nearest: &SelfClearance) -> Self {
        SelfBounds {
            pairs: [nearest.distance; PAIRS],
            measured: nearest.distance,
        }
    }
}

/// A state's clearances without its configuration and arm: what a tree stores per node to
/// rebuild the state later ([`CheckedState::rebuild`]) without another query.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StoredClearances {
    clearance: Option<Clearance>,
    self_clearance: SelfClearance,
    floor: Option<FloorClearance>,
}

impl CheckedState {
    /// The clearances to store.
    pub fn stored(&self) -> StoredClearances {
        StoredClearances {
            clearance: self.clearance,
            self_clearance: self.self_clearance,
            floor: self.floor,
        }
    }

    /// The state at `q` whose clearances were `stored`, with its arm recomputed; its
    /// self-clearance bounds every pair (the per-pair bounds are not stored).
    pub fn rebuild(q: JointVector, stored: &StoredClearances) -> Self {
        CheckedState {
            q,
            arm: forward_kinematics(&q),
            clearance: stored.clearance,
            self_clearance: stored.self_clearance,
            floor: stored.floor,
            self_bounds: SelfBounds::nearest_only(&stored.self_clearance),
        }
    }

    /// The smallest clearance from anything, infinite in an empty scene without a floor
    /// (self-clearance is always finite).
    pub fn distance(&self) -> f64 {
        self.box_or_floor_distance()
            .min(self.self_clearance.distance)
    }

    /// The smallest clearance from a box or the floor.
    fn box_or_floor_distance(&self) -> f64 {
        let boxes = self.clearance.map_or(f64::INFINITY, |c| c.distance);
        let floor = self.floor.map_or(f64::INFINITY, |c| c.distance);
        boxes.min(floor)
    }

    /// Per link, a lower bound on its box and floor clearance: the nearest link's, for every
    /// link, where a motion check starts from or stands on an exactly measured state.
    fn link_bounds(&self) -> [f64; LINK_COUNT] {
        [self.box_or_floor_distance(); LINK_COUNT]
    }

    /// Whether the arm is clear of every box, of itself and of the floor.
    pub fn is_free(&self) -> bool {
        self.distance() > 0.0
    }

    /// The box or floor clearance when it is `margin` or less, the floor's on ties.
    fn nearest_of_scene(&self, margin: f64) -> Option<Hazard> {
        let floor = self.floor.map(Hazard::Floor);
        let boxes = self.clearance.map(Hazard::Box);
        [floor, boxes]
            .into_iter()
            .flatten()
            .filter(|hazard| hazard.distance() <= margin)
            .min_by(|a, b| a.distance().total_cmp(&b.distance()))
    }

    /// The first thing the arm touches (self, then the floor, then a box), if any.
    pub fn contact(&self) -> Option<Hazard> {
        if self.self_clearance.distance <= 0.0 {
            return Some(Hazard::SelfCollision(self.self_clearance));
        }
        if let Some(clearance) = self.floor.filter(|c| c.distance <= 0.0) {
            return Some(Hazard::Floor(clearance));
        }
        self.clearance
            .filter(|c| c.distance <= 0.0)
            .map(Hazard::Box)
    }
}

/// A motion that is not free: the first configuration found in contact, or within
/// [`CONTACT_MARGIN`] of a box or the floor, and that contact or nearest clearance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blocked {
    pub q: JointVector,
    pub contact: Hazard,
}

/// Answers state and motion validity for one scene and link model. A
/// [`PlanningProblem`](super::PlanningProblem) builds one and every stage of its plan uses it.
#[derive(Debug, Clone)]
pub struct ValidityChecker {
    obstacles: Obstacles,
    floor: Option<Floor>,
    model: LinkModel,
    sweep_radii: [f64; DOF],
    /// How far each link can move along a motion ([`LinkSweeps::segments`]; the meshes'
    /// whole-arm radii for every link with the meshes, whose parts are not links).
    link_sweeps: LinkSweeps,
    /// How far each checked self-collision pair can close in along a motion.
    pair_sweeps: PairSweeps,
    /// Per joint, the most of any pair's sweep radius.
    self_sweep_radii: [f64; DOF],
    /// The link model's sphere cover and the scene's obstacles in its lanes, when both exist.
    sphere_bound: Option<(SphereCover, ObstacleLanes)>,
    /// Whether motion steps may stand on a lower bound instead of the exact clearance.
    step_bounds: bool,
}

impl ValidityChecker {
    pub fn new(scene: &Scene, model: LinkModel) -> Self {
        let obstacles = Obstacles::new(scene);
        let sphere_bound = SphereCover::new(model).zip(ObstacleLanes::new(&obstacles));
        let pair_sweeps = PairSweeps::new();
        let self_sweep_radii = std::array::from_fn(|j| {
            pair_sweeps
                .radii()
                .iter()
                .map(|radii| radii[j])
                .fold(0.0, f64::max)
        });
        let (sweep_radii, link_sweeps) = match model.meshes() {
            Some(meshes) => {
                let radii = meshes.sweep_radii();
                (radii, LinkSweeps::uniform(radii))
            }
            None => (sweep_radii(), LinkSweeps::segments()),
        };
        ValidityChecker {
            sphere_bound,
            step_bounds: true,
            obstacles,
            floor: scene.floor,
            model,
            sweep_radii,
            link_sweeps,
            pair_sweeps,
            self_sweep_radii,
        }
    }

    /// The same checker without the lower bounds: every motion step measured exactly, as
    /// before the bounds existed (to compare the two, as [`Obstacles::with_broad_phase`]
    /// does for the broad phase). The final check still skips the samples its propagated
    /// bounds prove free, but takes no sphere-cover bound.
    pub fn exact_only(self) -> Self {
        ValidityChecker {
            sphere_bound: None,
            step_bounds: false,
            ..self
        }
    }

    /// The link model box and floor clearances use.
    pub fn link_model(&self) -> LinkModel {
        self.model
    }

    /// The obstacles in the form parry's queries take.
    pub fn obstacles(&self) -> &Obstacles {
        &self.obstacles
    }

    /// Forward kinematics and clearance at `q`.
    pub fn check_state(&self, q: &JointVector) -> CheckedState {
        let arm = forward_kinematics(q);
        let nearest = self_clearance_in(&arm.franka_frames(), SELF_COLLISION_MARGIN);
        self.state_at(q, arm, (nearest, SelfBounds::nearest_only(&nearest)))
    }

    /// Whether `q` is free, as [`ValidityChecker::check_state`]`(q).is_free()` decides, but
    /// measuring the box clearance exactly only where neither the sphere cover's bound nor
    /// the closed forms' prove it above zero.
    pub fn is_free(&self, q: &JointVector) -> bool {
        let arm = forward_kinematics(q);
        self.scene_clear_at(&arm) && self.self_clearance_at(&arm).distance > 0.0
    }

    /// Whether `q` is clear of every box and of the floor, as [`ValidityChecker::is_free`]
    /// decides for them, without the self-collision query: the probes inside a motion
    /// ([`super::motion`]), whose motion [`ValidityChecker::check_motion`] then decides,
    /// self-collision included.
    pub fn is_clear_of_scene(&self, q: &JointVector) -> bool {
        self.scene_clear_at(&forward_kinematics(q))
    }

    /// Whether `arm` is clear of every box and of the floor: the floor's height, then each
    /// link's sphere-cover lane where it is above zero, else whether that link touches a box
    /// ([`link_touches_scene`]); without a cover, the closed forms' bound, else the exact
    /// clearance.
    fn scene_clear_at(&self, arm: &ArmState) -> bool {
        if self.floor_at(arm) <= 0.0 {
            return false;
        }
        match self.cover_lanes(arm) {
            Some(lanes) => lanes.iter().enumerate().all(|(link, &lane)| {
                lane > 0.0 || !link_touches_scene(arm, &self.obstacles, self.model, link)
            }),
            None => {
                arm_clearance_lower_bound(arm, &self.obstacles, self.model)
                    .is_some_and(|bound| bound > 0.0)
                    || arm_clearance(arm, &self.obstacles, self.model)
                        .is_none_or(|c| c.distance > 0.0)
            }
        }
    }

    /// The state at `q` with arm `arm`, its box and floor clearances measured and its
    /// self-clearance and per-pair bounds as given.
    fn state_at(
        &self,
        q: &JointVector,
        arm: ArmState,
        (self_clearance, self_bounds): (SelfClearance, SelfBounds),
    ) -> CheckedState {
        CheckedState {
            q: *q,
            clearance: arm_clearance(&arm, &self.obstacles, self.model),
            self_clearance,
            self_bounds,
            floor: self.floor_clearance(&arm),
            arm,
        }
    }

    /// The floor clearance at `arm`, infinite without a floor.
    pub fn floor_at(&self, arm: &ArmState) -> f64 {
        self.floor_clearance(arm)
            .map_or(f64::INFINITY, |c| c.distance)
    }

    /// The nearest checked pair of self-collision capsules at `arm`, measured.
    pub fn self_clearance_at(&self, arm: &ArmState) -> SelfClearance {
        self_clearance_in(&arm.franka_frames(), SELF_COLLISION_MARGIN)
    }

    /// The nearest checked pair at `arm` and every checked pair's clearance, measured.
    pub fn self_clearances_at(&self, arm: &ArmState) -> SelfClearances {
        self_clearances_in(&arm.franka_frames(), SELF_COLLISION_MARGIN)
    }

    /// The checked pairs' clearances at `arm` as far as they can be at or below `least`:
    /// each pair whose lower bound in `bounds` is at or below it measured (the bits of
    /// [`ValidityChecker::self_clearances_at`]), each other one keeping its bound, and the
    /// least of those. Where that least is at or below `least` it is the nearest pair's
    /// clearance, measured: every pair not measured is farther.
    pub fn self_clearances_below(
        &self,
        arm: &ArmState,
        bounds: &[f64; PAIRS],
        least: f64,
    ) -> SelfClearances {
        let wanted = (0..PAIRS)
            .filter(|&pair| bounds[pair] <= least)
            .fold(0, |set: PairSet, pair| set | 1 << pair);
        let mut pairs = if wanted == 0 {
            [f64::INFINITY; PAIRS]
        } else {
            pair_clearances_in(&arm.franka_frames(), SELF_COLLISION_MARGIN, wanted)
        };
        for (pair, value) in pairs.iter_mut().enumerate() {
            if wanted & 1 << pair == 0 {
                *value = bounds[pair];
            }
        }
        nearest_of(pairs)
    }

    /// The lowest link above the floor at `arm`; `None` without a floor.
    pub fn floor_clearance(&self, arm: &ArmState) -> Option<FloorClearance> {
        self.floor
            .map(|floor| floor_clearance(arm, self.model, floor))
    }

    /// A lower bound above zero on the box clearance at `arm` from the sphere cover
    /// ([`crate::collision::spheres_obstacles`]), infinite without boxes; `None` when the
    /// bound proves nothing or the model or scene has no cover.
    pub fn box_bound(&self, arm: &ArmState) -> Option<f64> {
        self.link_box_bounds(arm)
            .map(|bounds| least_of_links(&bounds))
    }

    /// The sphere cover's lanes at `arm`, one lower bound a link; `None` when the model or
    /// scene has no cover.
    fn cover_lanes(&self, arm: &ArmState) -> Option<[f64; LINK_COUNT]> {
        let (cover, lanes) = self.sphere_bound.as_ref()?;
        Some(lanes.lower_bounds(cover.place(arm)))
    }

    /// Per link, a lower bound above zero on the box clearance at `arm` for a motion step:
    /// the sphere cover's lane where it is at least [`CHEAP_STEP_MIN`], else the larger of it
    /// and the link's closed forms' ([`link_clearance_lower_bound`]); every link's closed
    /// forms without a cover. `None` when their least is not above zero, or for the meshes.
    fn step_bounds(&self, arm: &ArmState) -> Option<[f64; LINK_COUNT]> {
        if !self.step_bounds {
            return None;
        }
        let bounds = match self.cover_lanes(arm) {
            Some(mut lanes) => {
                for (link, lane) in lanes.iter_mut().enumerate() {
                    if *lane < CHEAP_STEP_MIN {
                        let closed_form =
                            link_clearance_lower_bound(arm, &self.obstacles, self.model, link);
                        *lane = lane.max(closed_form);
                    }
                }
                lanes
            }
            None => link_clearance_lower_bounds(arm, &self.obstacles, self.model)?,
        };
        (least_of_links(&bounds) > 0.0).then_some(bounds)
    }

    /// Per link, a lower bound on its box clearance at `arm` from the sphere cover's lanes,
    /// infinite without boxes; `None` when their least proves nothing or the model or scene
    /// has no cover.
    pub fn link_box_bounds(&self, arm: &ArmState) -> Option<[f64; LINK_COUNT]> {
        self.cover_lanes(arm)
            .filter(|bounds| least_of_links(bounds) > 0.0)
    }

    /// Per link, how far (metres) it can move over the joint-space motion `delta` at most:
    /// the per-link [`ValidityChecker::sweep`].
    pub fn link_travel(&self, delta: &JointVector) -> [f64; LINK_COUNT] {
        self.link_sweeps.travel(delta)
    }

    /// The links' bounds along the joint-space motion `delta`, from the configuration where
    /// a part of it starts as well as static ([`MotionSweeps`]).
    pub fn link_sweeps_along(&self, delta: &JointVector) -> MotionSweeps<'_> {
        self.link_sweeps.along(delta)
    }

    /// Per link, its floor clearance at `arm`, infinite without a floor.
    pub fn link_floors_at(&self, arm: &ArmState) -> [f64; LINK_COUNT] {
        self.floor.map_or([f64::INFINITY; LINK_COUNT], |floor| {
            link_floor_clearances(arm, self.model, floor)
        })
    }

    /// Checks the straight joint-space motion from the (free) state `from` to `to`.
    ///
    /// Returns the checked state at `to` when the whole motion is free, or a configuration
    /// of the motion found in contact (not necessarily the first along it).
    pub fn check_motion(
        &self,
        from: &CheckedState,
        to: &JointVector,
    ) -> Result<CheckedState, Blocked> {
        let delta = to - from.q;
        let link_sweeps = self.link_sweeps.along(&delta);
        let mut pairs = PairBounds::starting_at(from, self.pair_sweeps.along(&delta));
        let mut radius = self.cover_radius(
            &link_sweeps,
            &mut pairs,
            &from.arm,
            &from.link_bounds(),
            1.0,
        );
        // Every configuration of the motion up to `covered` is proved free.
        let mut covered = radius;
        // The reach of a point beyond a gap that `covered` has not closed yet.
        let mut ahead: Option<(f64, f64)> = None;
        let (mut last, mut end) = (0.0, None);
        while covered < 1.0 {
            let t = match ahead {
                None => (covered + LOOK_AHEAD * radius).min(1.0),
                Some(_) => covered,
            };
            pairs.advance_by((t - last).abs());
            last = t;
            let wanted = (1.0 - t).max(t - covered);
            radius = if t < 1.0 {
                let (arm, bounds) = self.way_point(&(from.q + delta * t), &mut pairs)?;
                self.cover_radius(&link_sweeps, &mut pairs, &arm, &bounds, wanted)
            } else {
                let state = end.insert(self.end_point(to, &mut pairs)?);
                self.cover_radius(
                    &link_sweeps,
                    &mut pairs,
                    &state.arm,
                    &state.link_bounds(),
                    wanted,
                )
            };
            let (low, high) = (t - radius, t + radius);
            if low <= covered {
                covered = covered.max(high);
            } else {
                ahead = Some((low, high));
            }
            if let Some((low, high)) = ahead
                && covered >= low
            {
                covered = covered.max(high);
                ahead = None;
            }
        }
        match end {
            Some(state) => Ok(state),
            None => {
                pairs.advance_by(1.0 - last);
                self.end_point(to, &mut pairs)
            }
        }
    }

    /// How far along the motion, either way from `arm` whose links' box and floor clearances
    /// are at least `bounds`, no link can reach a box or the floor and no checked pair can
    /// close its bound: the lesser of the links' advance ([`MotionSweeps::advance`]) and the
    /// pairs' ([`PairBounds::safe_advance`]), both symmetric in the motion's direction (they
    /// bound speeds by `|Δq_j|`); infinite where nothing moves towards anything. `wanted` is
    /// how far it needs to reach: the bounds from the configuration are only taken where the
    /// static ones stop short of it.
    fn cover_radius(
        &self,
        link_sweeps: &MotionSweeps<'_>,
        pairs: &mut PairBounds<'_>,
        arm: &ArmState,
        bounds: &[f64; LINK_COUNT],
        wanted: f64,
    ) -> f64 {
        let links = link_sweeps.advance(arm, bounds, wanted);
        let radius = links.min(pairs.safe_advance(arm, links.min(wanted)));
        if radius.is_finite() {
            radius
        } else {
            f64::INFINITY
        }
    }

    /// A configuration `q` on the way of a motion, where `pairs` stands: its arm and per
    /// link a lower bound on its box and floor clearance (the cover's and closed forms', the
    /// exact clearance where they prove nothing), or why it is blocked: in contact, or within
    /// [`CONTACT_MARGIN`] of a box or the floor.
    fn way_point(
        &self,
        q: &JointVector,
        pairs: &mut PairBounds<'_>,
    ) -> Result<(ArmState, [f64; LINK_COUNT]), Blocked> {
        let arm = forward_kinematics(q);
        let self_clearance = pairs.clearance_at(&arm);
        // Lower bounds stand in for the exact box clearance, link by link: the sphere cover's
        // where it allows a step nearly as long, else the link's closed forms' too, while
        // their least is above zero.
        if let Some(boxes) = self.step_bounds(&arm) {
            if self_clearance.0.distance <= 0.0 {
                return Err(Blocked {
                    q: *q,
                    contact: Hazard::SelfCollision(self_clearance.0),
                });
            }
            let floors = self.link_floors_at(&arm);
            let bounds = std::array::from_fn(|link| boxes[link].min(floors[link]));
            // At or within the margin, the exact clearance decides.
            if least_of_links(&bounds) > CONTACT_MARGIN {
                return Ok((arm, bounds));
            }
        }
        let state = self.measured_free(q, arm, self_clearance)?;
        if let Some(grazed) = state.nearest_of_scene(CONTACT_MARGIN) {
            return Err(Blocked {
                q: *q,
                contact: grazed,
            });
        }
        Ok((state.arm, state.link_bounds()))
    }

    /// The state at a motion's end `to`, where `pairs` stands, measured exactly, or the
    /// contact there.
    fn end_point(
        &self,
        to: &JointVector,
        pairs: &mut PairBounds<'_>,
    ) -> Result<CheckedState, Blocked> {
        let arm = forward_kinematics(to);
        let self_clearance = pairs.clearance_at(&arm);
        self.measured_free(to, arm, self_clearance)
    }

    /// The state at `q` with arm `arm` ([`ValidityChecker::state_at`]), or its contact.
    fn measured_free(
        &self,
        q: &JointVector,
        arm: ArmState,
        self_clearance: (SelfClearance, SelfBounds),
    ) -> Result<CheckedState, Blocked> {
        let state = self.state_at(q, arm, self_clearance);
        match state.contact() {
            Some(contact) => Err(Blocked { q: *q, contact }),
            None => Ok(state),
        }
    }

    /// How far (metres) any arm point can move over the joint-space motion `delta`: the
    /// bound conservative advancement divides a clearance by.
    pub fn sweep(&self, delta: &JointVector) -> f64 {
        (0..DOF).map(|j| delta[j].abs() * self.sweep_radii[j]).sum()
    }

    /// How far (metres) any checked pair's links can close in on each other over the
    /// joint-space motion `delta`: the bound a self-clearance shrinks by at most.
    pub fn self_sweep(&self, delta: &JointVector) -> f64 {
        (0..DOF)
            .map(|j| delta[j].abs() * self.self_sweep_radii[j])
            .sum()
    }

    /// Per checked pair of [`SELF_COLLISION_PAIRS`], how far (metres) its links can close in
    /// on each other over the joint-space motion `delta`.
    pub fn pair_sweeps(&self, delta: &JointVector) -> [f64; PAIRS] {
        self.pair_sweeps.travel(delta)
    }
}

/// Lower bounds on every checked pair's clearance where a motion check stands along one
/// motion: each pair's clearance as last measured (or as the start state bounds it), less
/// how far its links can have closed in since ([`PairMotionSweeps`]).
#[derive(Debug, Clone, Copy)]
struct PairBounds<'a> {
    sweeps: PairMotionSweeps<'a>,
    /// Each pair's clearance, or a lower bound on it, where the check stands.
    bounds: [f64; PAIRS],
    /// The pairs' closing speeds where the current step starts, when its length needed them.
    speeds: Option<PairSpeeds>,
    /// The pair nearest when last measured.
    nearest: usize,
    /// The self-clearance measured last, here or on the way to the motion's start.
    reference: f64,
}

impl<'a> PairBounds<'a> {
    /// The bounds at a motion's start, as `start` carries them.
    fn starting_at(start: &CheckedState, sweeps: PairMotionSweeps<'a>) -> Self {
        PairBounds {
            sweeps,
            bounds: start.self_bounds.pairs,
            speeds: None,
            nearest: pair_index(&start.self_clearance),
            reference: start.self_bounds.measured,
        }
    }

    /// Measures the self-clearances of `arm`, where the check stands, as the new bounds, and
    /// returns the nearest pair with them.
    fn measure(&mut self, arm: &ArmState) -> (SelfClearance, SelfBounds) {
        let SelfClearances { nearest, pairs } =
            self_clearances_in(&arm.franka_frames(), SELF_COLLISION_MARGIN);
        self.bounds = pairs;
        self.nearest = pair_index(&nearest);
        self.reference = nearest.distance;
        (nearest, self.bounds())
    }

    /// The nearest pair's clearance at `arm`, where the check stands, with every pair's
    /// bound: the lowest bound where it may stand in for a measurement
    /// ([`Self::stands_in`]), else measured.
    fn clearance_at(&mut self, arm: &ArmState) -> (SelfClearance, SelfBounds) {
        let bound = self.nearest();
        if self.stands_in(&bound) {
            (bound, self.bounds())
        } else {
            self.measure(arm)
        }
    }

    /// Every pair's bound, as the state where the check stands carries them.
    fn bounds(&self) -> SelfBounds {
        SelfBounds {
            pairs: self.bounds,
            measured: self.reference,
        }
    }

    /// The lowest bound and its pair, the pair measured nearest on ties.
    fn nearest(&self) -> SelfClearance {
        let mut nearest = (self.nearest, self.bounds[self.nearest]);
        for (pair, &bound) in self.bounds.iter().enumerate() {
            if bound < nearest.1 {
                nearest = (pair, bound);
            }
        }
        let (first, second) = SELF_COLLISION_PAIRS[nearest.0];
        SelfClearance {
            distance: nearest.1,
            first,
            second,
        }
    }

    /// Whether `bound` may stand in for a measurement: it is above zero and above half the
    /// self-clearance measured last, so a skipped query never reports a contact and the
    /// bounds are measured again before they run down.
    fn stands_in(&self, bound: &SelfClearance) -> bool {
        bound.distance > 0.5 * self.reference && bound.distance > 0.0
    }

    /// How far along the motion from `arm`, where the check stands, no pair can close its
    /// bound (at least [`MOTION_RESOLUTION`]); infinite when no pair's links move relative to
    /// each other. The static bound alone answers when it already allows `wanted`; otherwise
    /// the pairs it stops short of take the closing speeds at `arm` too.
    fn safe_advance(&mut self, arm: &ArmState, wanted: f64) -> f64 {
        let distance = |pair: usize| self.bounds[pair].max(MOTION_RESOLUTION);
        let static_only: [f64; PAIRS] =
            std::array::from_fn(|pair| self.sweeps.within(pair, distance(pair), None));
        let short: [bool; PAIRS] = static_only.map(|advance| advance < wanted);
        if !short.contains(&true) {
            self.speeds = None;
            return static_only.into_iter().fold(f64::INFINITY, f64::min);
        }
        let speeds = self.sweeps.speeds_at(arm, &short);
        let advance = (0..PAIRS)
            .map(|pair| {
                if short[pair] {
                    self.sweeps.within(pair, distance(pair), Some(&speeds))
                } else {
                    static_only[pair]
                }
            })
            .fold(f64::INFINITY, f64::min);
        self.speeds = Some(speeds);
        advance
    }

    /// Moves the check on by `h` of the motion from where [`Self::safe_advance`] was last
    /// asked: every bound falls by how far its pair can have closed in.
    fn advance_by(&mut self, h: f64) {
        for (pair, bound) in self.bounds.iter_mut().enumerate() {
            *bound -= self.sweeps.closing(pair, h, self.speeds.as_ref());
        }
    }
}

/// The index in [`SELF_COLLISION_PAIRS`] of `clearance`'s pair; the first pair for a
/// clearance that names none (a query at a non-finite configuration finds no nearest pair).
fn pair_index(clearance: &SelfClearance) -> usize {
    SELF_COLLISION_PAIRS
        .iter()
        .position(|&pair| pair == (clearance.first, clearance.second))
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::arm_arm::link_pair_clearance_in;
    use crate::robot::RobotProfile;
    use crate::robot::link_frames::link_frames;
    use rand::{RngExt, SeedableRng};

    /// The checker of a newly drawn cluttered scene, with the capsules in even rounds and
    /// the segments in odd ones.
    fn cluttered_checker(rng: &mut rand_chacha::ChaCha8Rng, round: usize) -> ValidityChecker {
        let scene = crate::scene::cluttered::cluttered(rng);
        ValidityChecker::new(
            &scene,
            [LinkModel::CAPSULES, LinkModel::SEGMENTS][round % 2],
        )
    }

    #[test]
    fn is_free_and_is_clear_of_scene_decide_as_the_exact_state_check_does() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(29);
        let limits = RobotProfile::panda().limits;
        let (mut free, mut blocked) = (0, 0);
        for round in 0..40 {
            let checker = cluttered_checker(&mut rng, round);
            for _ in 0..100 {
                let q = JointVector::from_fn(|j, _| {
                    rng.random_range(limits.lower[j]..=limits.upper[j])
                });
                let state = checker.check_state(&q);
                let exact = state.clearance.is_none_or(|c| c.distance > 0.0)
                    && state.floor.is_none_or(|c| c.distance > 0.0);
                assert_eq!(checker.is_clear_of_scene(&q), exact, "{q:?}");
                assert_eq!(checker.is_free(&q), state.is_free(), "{q:?}");
                if exact { free += 1 } else { blocked += 1 }
            }
        }
        assert!(
            free >= 500 && blocked >= 500,
            "{free} free, {blocked} blocked"
        );
    }

    /// A motion step's bound of each link never exceeds the link's exact clearance, and is
    /// either the cover's at [`CHEAP_STEP_MIN`] or more, or within the closed forms' margin of
    /// the exact clearance; no bound is given only where some link is within that margin of
    /// a box.
    #[test]
    fn a_steps_link_bounds_lie_below_the_exact_clearances_and_near_them_near_boxes() {
        use crate::collision::link_box::{exact_link_clearance, near_margin};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(41);
        let limits = RobotProfile::panda().limits;
        let (mut near, mut refused) = (0, 0);
        for round in 0..40 {
            let checker = cluttered_checker(&mut rng, round);
            // Whether `q` gets bounds, after checking them against the exact clearances.
            let mut bounded = |q: &JointVector| {
                let arm = forward_kinematics(q);
                let exact: [f64; LINK_COUNT] = std::array::from_fn(|link| {
                    exact_link_clearance(&arm, checker.obstacles(), checker.link_model(), link)
                });
                let within_margin = |link: usize| exact[link] <= 2.0 * near_margin(exact[link]);
                let Some(bounds) = checker.step_bounds(&arm) else {
                    assert!((0..LINK_COUNT).any(within_margin), "{q:?}: {exact:?}");
                    refused += 1;
                    return false;
                };
                for link in 0..LINK_COUNT {
                    let (bound, exact) = (bounds[link], exact[link]);
                    assert!(bound <= exact, "link {link}: {bound} > {exact} at {q:?}");
                    assert!(
                        bound >= CHEAP_STEP_MIN || exact - bound <= 2.0 * near_margin(exact),
                        "link {link}: {bound} far below {exact} at {q:?}"
                    );
                    near += usize::from(exact < CHEAP_STEP_MIN);
                }
                true
            };
            let (mut with, mut without) = (None, None);
            for _ in 0..50 {
                let q = JointVector::from_fn(|j, _| {
                    rng.random_range(limits.lower[j]..=limits.upper[j])
                });
                if bounded(&q) {
                    with = Some(q)
                } else {
                    without = Some(q)
                }
            }
            // Towards where the bounds stop: nearer and nearer a box.
            if let (Some(mut with), Some(mut without)) = (with, without) {
                while (with - without).norm() > 1e-9 {
                    let middle = (with + without) / 2.0;
                    if bounded(&middle) {
                        with = middle
                    } else {
                        without = middle
                    }
                }
            }
        }
        assert!(
            near >= 200 && refused >= 100,
            "{near} near links, {refused} refused"
        );
    }

    /// Every motion the bounded check accepts is free at every configuration sampled at the
    /// resolution, its end state is exactly the measured one, and it decides
    /// as the exact-only check does on all but a few grazing motions.
    #[test]
    fn motions_checked_on_bounds_are_free_and_decided_as_the_exact_check_decides() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(23);
        let limits = RobotProfile::panda().limits;
        let ready = JointVector::from([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
        let (mut motions, mut accepted, mut agreed) = (0, 0, 0);
        for round in 0..24 {
            let bounded = cluttered_checker(&mut rng, round);
            let exact = bounded.clone().exact_only();
            for _ in 0..10 {
                let random = |rng: &mut rand_chacha::ChaCha8Rng| {
                    let mut q = ready + JointVector::from_fn(|_, _| rng.random_range(-0.6..=0.6));
                    limits.clamp(&mut q);
                    q
                };
                let (from, to) = (random(&mut rng), random(&mut rng));
                let start = bounded.check_state(&from);
                if !start.is_free() {
                    continue;
                }
                motions += 1;
                let decided = bounded.check_motion(&start, &to);
                agreed += usize::from(decided.is_ok() == exact.check_motion(&start, &to).is_ok());
                let Ok(end) = decided else { continue };
                accepted += 1;
                let measured = bounded.check_state(&to);
                assert_eq!(end.clearance, measured.clearance);
                assert_eq!(end.floor, measured.floor);
                let steps = (bounded.sweep(&(to - from)) / MOTION_RESOLUTION).ceil();
                for k in 0..=steps as usize {
                    let q = from + (to - from) * (k as f64 / steps);
                    assert!(
                        bounded.check_state(&q).is_free(),
                        "{q:?} between {from:?} and {to:?}"
                    );
                }
            }
        }
        assert!(
            accepted >= 50 && accepted < motions,
            "{accepted} of {motions} accepted"
        );
        assert!(
            agreed * 100 >= motions * 98,
            "{agreed} of {motions} decided alike"
        );
    }

    #[test]
    fn the_bounds_a_motion_check_carries_never_exceed_a_pairs_clearance() {
        let ready = JointVector::from([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
        let limits = RobotProfile::panda().limits;
        let checker = ValidityChecker::new(&Scene::default(), LinkModel::CAPSULES);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(19);
        let mut state = checker.check_state(&ready);
        let mut accepted = 0;
        for _ in 0..600 {
            let mut to = state.q + JointVector::from_fn(|_, _| rng.random_range(-0.3..=0.3));
            limits.clamp(&mut to);
            let Ok(end) = checker.check_motion(&state, &to) else {
                continue;
            };
            for (p, pair) in SELF_COLLISION_PAIRS.into_iter().enumerate() {
                let bound = end.self_bounds.pairs[p];
                let exact = link_pair_clearance_in(&link_frames(&to), SELF_COLLISION_MARGIN, pair);
                assert!(
                    bound <= exact + 1e-12,
                    "{pair:?}: {bound} > {exact} at {to:?}"
                );
            }
            state = end;
            accepted += 1;
        }
        assert!(accepted >= 300, "{accepted} motions accepted");
    }

    /// What a measured configuration of a motion proves holds backwards as it does forwards:
    /// every configuration within its reach, before it as after it, is free.
    #[test]
    fn a_measured_configuration_proves_the_motion_free_both_ways_within_its_reach() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
        let limits = RobotProfile::panda().limits;
        let ready = JointVector::from([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
        let (mut reaches, mut near) = (0, 0);
        for round in 0..24 {
            let checker = cluttered_checker(&mut rng, round);
            for _ in 0..20 {
                let mut random = || {
                    let mut q = ready + JointVector::from_fn(|_, _| rng.random_range(-0.8..=0.8));
                    limits.clamp(&mut q);
                    q
                };
                let (from, to) = (random(), random());
                let delta = to - from;
                let t = 0.5;
                let state = checker.check_state(&(from + delta * t));
                if !state.is_free() {
                    continue;
                }
                let link_sweeps = checker.link_sweeps.along(&delta);
                let mut pairs = PairBounds::starting_at(&state, checker.pair_sweeps.along(&delta));
                let radius = checker.cover_radius(
                    &link_sweeps,
                    &mut pairs,
                    &state.arm,
                    &state.link_bounds(),
                    0.5,
                );
                if radius >= 0.5 {
                    continue;
                }
                reaches += 1;
                near += usize::from(state.distance() < 0.05);
                for k in 0..=40 {
                    let s = t - radius + 2.0 * radius * f64::from(k) / 40.0;
                    let q = from + delta * s;
                    assert!(
                        checker.check_state(&q).is_free(),
                        "{q:?}, {s} within {radius} of {t} from {from:?} to {to:?}"
                    );
                }
            }
        }
        assert!(
            reaches >= 100 && near >= 30,
            "{reaches} reaches, {near} near"
        );
    }
}
