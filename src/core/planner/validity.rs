//! The validity checker every planner shares: is a configuration free, and is the straight
//! joint-space motion between two configurations free?
//!
//! # Behaviour
//! A state is valid when every link keeps a clearance above zero from every box (with the
//! course's zero-radius links, touching counts as contact), from the floor when the scene has
//! one, and when no checked pair of Franka's self-collision capsules touches
//! ([`self_clearance_in`], margin [`SELF_COLLISION_MARGIN`]). A motion is checked by
//! conservative advancement: from a configuration with clearance `c` from a box or the
//! floor, no arm point can reach it before it has moved `c`, and [`sweep_radii`] bounds how
//! far the arm moves per radian; two links with self-clearance `s` cannot touch before their
//! relative displacement, at most the sum of both links' displacements (bounded per radian
//! by [`self_sweep_radii`]), reaches `s`. The check jumps ahead by the least of those
//! steps, never by more than [`MOTION_RESOLUTION`] of arm displacement when closer than
//! that. No obstacle thicker than the resolution (map1's plate is 6.35 mm) can be skipped.
//! The same bound lets a step skip the self-collision query: while the last measured
//! self-clearance less the links' possible approach since is above half of it, that lower
//! bound stands in for the measurement.
//!
//! # Cost
//! Far from obstacles a step costs one forward kinematics and one clearance query, plus a
//! self-collision query when the bound has run down; near them one of each per
//! `MOTION_RESOLUTION` of displacement.

use super::problem::PlanningProblem;
use crate::core::collision::arm_arm::self_sweep_radii;
use crate::core::collision::self_capsules::SELF_COLLISION_MARGIN;
use crate::core::collision::{
    Clearance, FloorClearance, LinkModel, Obstacles, SelfClearance, arm_clearance, floor_clearance,
    self_clearance_in,
};
use crate::core::robot::kinematics::sweep_radii;
use crate::core::robot::{ArmState, DOF, JointVector, LINKS, forward_kinematics};
use crate::core::scene::Floor;

/// The largest arm displacement (metres) a motion check steps over without looking.
pub const MOTION_RESOLUTION: f64 = 0.0005;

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

impl std::fmt::Display for Hazard {
    /// What the arm touches, as errors say it: `box 0 (link joint7-end_effector)`,
    /// `itself (Franka's capsules of link1 and hand, -0.0120 m apart with the 0.03 m
    /// margin)` or `the floor at z = 0.05 m (link joint7-end_effector, -0.0100 m above it)`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Hazard::Box(c) => write!(f, "box {} (link {})", c.obstacle, LINKS[c.link].name()),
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
                LINKS[c.link].name(),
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
    /// [`ValidityChecker::check_motion`], possibly a lower bound on it (the pair measured last,
    /// less how far the links may have closed in since).
    pub self_clearance: SelfClearance,
    /// The lowest link above the floor; `None` without a floor.
    pub floor: Option<FloorClearance>,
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

    /// The state at `q` whose clearances were `stored`, with its arm recomputed.
    pub fn rebuild(q: JointVector, stored: &StoredClearances) -> Self {
        CheckedState {
            q,
            arm: forward_kinematics(&q),
            clearance: stored.clearance,
            self_clearance: stored.self_clearance,
            floor: stored.floor,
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

    /// Whether the arm is clear of every box, of itself and of the floor.
    pub fn is_free(&self) -> bool {
        self.distance() > 0.0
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

/// A motion that is not free: the first configuration found in contact, and the contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blocked {
    pub q: JointVector,
    pub contact: Hazard,
}

/// Answers state and motion validity for one problem's scene and link model.
#[derive(Debug, Clone)]
pub struct ValidityChecker {
    obstacles: Obstacles,
    floor: Option<Floor>,
    model: LinkModel,
    sweep_radii: [f64; DOF],
    self_sweep_radii: [f64; DOF],
}

impl ValidityChecker {
    pub fn new(problem: &PlanningProblem) -> Self {
        ValidityChecker {
            obstacles: Obstacles::new(&problem.scene),
            floor: problem.scene.floor,
            model: problem.link_model,
            sweep_radii: sweep_radii(),
            self_sweep_radii: self_sweep_radii(),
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
        self.state_with(q, |arm| {
            self_clearance_in(&arm.franka_frames(), SELF_COLLISION_MARGIN)
        })
    }

    /// The state at `q` with its box and floor clearances measured and its self-clearance
    /// from `self_clearance`.
    fn state_with(
        &self,
        q: &JointVector,
        self_clearance: impl FnOnce(&ArmState) -> SelfClearance,
    ) -> CheckedState {
        let arm = forward_kinematics(q);
        let clearance = arm_clearance(&arm, &self.obstacles, self.model);
        CheckedState {
            q: *q,
            self_clearance: self_clearance(&arm),
            floor: self
                .floor
                .map(|floor| floor_clearance(&arm, self.model, floor)),
            arm,
            clearance,
        }
    }

    /// Checks the straight joint-space motion from the (free) state `from` to `to`.
    ///
    /// Returns the checked state at `to` when the whole motion is free, or where it is
    /// blocked.
    pub fn check_motion(
        &self,
        from: &CheckedState,
        to: &JointVector,
    ) -> Result<CheckedState, Blocked> {
        let delta = to - from.q;
        let sweep: f64 = (0..DOF).map(|j| delta[j].abs() * self.sweep_radii[j]).sum();
        // Two links close in on each other by at most the sum of their displacements.
        let relative_sweep: f64 = 2.0
            * (0..DOF)
                .map(|j| delta[j].abs() * self.self_sweep_radii[j])
                .sum::<f64>();
        let mut state = *from;
        let mut t = 0.0;
        // The last self-clearance measured (or `from`'s) and the fraction of the motion where
        // it holds: the pairs cannot have closed in by more than `relative_sweep` per unit
        // of motion since, so until that bound has halved it stands in for a measurement.
        let (mut measured_self, mut measured_at) = (from.self_clearance, 0.0);
        while t < 1.0 {
            let safe_advance = (state.box_or_floor_distance().max(MOTION_RESOLUTION) / sweep)
                .min(state.self_clearance.distance.max(MOTION_RESOLUTION) / relative_sweep);
            t = if safe_advance.is_finite() {
                (t + safe_advance).min(1.0)
            } else {
                1.0
            };
            let q = if t < 1.0 { from.q + delta * t } else { *to };
            let bound = measured_self.distance - relative_sweep * (t - measured_at);
            state = if bound > 0.5 * measured_self.distance && bound > 0.0 {
                self.state_with(&q, |_| SelfClearance {
                    distance: bound,
                    ..measured_self
                })
            } else {
                let measured = self.check_state(&q);
                (measured_self, measured_at) = (measured.self_clearance, t);
                measured
            };
            if let Some(contact) = state.contact() {
                return Err(Blocked { q, contact });
            }
        }
        Ok(state)
    }
}
