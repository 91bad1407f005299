//! The artificial potential field planner of the lab report (§2 and its pseudocode).
//!
//! # Behaviour
//! Each iteration: forward kinematics of the ten control points; attractive force toward
//! each point's position at the goal and repulsive force from every box within ρ0, and from
//! the floor when the scene has one ([`forces`]); joint torques `τ = Σ J_v,iᵀ F_i`; the step `q ← q + α τ/‖τ‖`, clamped to the
//! joint limits; a collision check of the motion, which stops the arm on contact. The plan
//! is reached when `‖q − q_goal‖ < tolerance`, and the path is then closed at the goal (that
//! last motion is checked like every other). When
//! the last three steps stayed within ε of the configuration before them ([`stall`]) while
//! far from the goal, a random walk from the request's seeded RNG moves every joint by up to
//! `walk_size`; it only lands where the motion to it is collision-free (up to
//! [`WALK_ATTEMPTS`] draws), an improvement inside the report's method. The termination
//! value is polled every iteration.
//!
//! # Cost
//! One iteration is one forward kinematics, 10 × boxes point–box projections (only the boxes
//! the scene's broad phase finds within ρ0, in large scenes), one Jacobian-transpose product
//! and one motion check; nothing is allocated except the path row it appends.

pub mod forces;
pub mod params;
pub mod stall;

pub use params::{ApfParams, Gain, MAX_ITERATIONS_LIMIT, ParamError};

use super::outcome::{
    ClearanceAt, Diagnostics, Method, Outcome, Stage, StageKind, Status, path_length,
};
use super::problem::PlanningProblem;
use super::termination::Termination;
use super::validity::{Blocked, CheckedState, ValidityChecker};
use crate::collision::Obstacles;
use crate::robot::{
    ArmState, CONTROL_POINT_COUNT, DOF, JointLimits, JointVector, forward_kinematics,
};
use crate::scene::Floor;
use forces::{attractive_force, floor_repulsive_force, repulsive_force};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use stall::StallDetector;

/// Random draws a walk makes to find a collision-free landing before the local minimum is
/// declared inescapable.
pub const WALK_ATTEMPTS: usize = 20;

/// The potential field planner with validated parameters.
#[derive(Debug, Clone)]
pub struct ApfPlanner {
    params: ApfParams,
}

impl ApfPlanner {
    pub fn new(params: ApfParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(ApfPlanner { params })
    }

    pub fn params(&self) -> &ApfParams {
        &self.params
    }

    /// Plans from the problem's start to its goal.
    pub fn solve(
        &self,
        problem: &PlanningProblem,
        seed: u64,
        termination: &Termination,
    ) -> Outcome {
        Run::new(self.params, problem, seed).execute(termination)
    }
}

/// The state of one plan in progress.
struct Run<'a> {
    params: ApfParams,
    problem: &'a PlanningProblem,
    checker: &'a ValidityChecker,
    goal_points: [Vector3<f64>; CONTROL_POINT_COUNT],
    rng: ChaCha8Rng,
    seed: u64,
    path: Vec<JointVector>,
    min_clearance: Option<ClearanceAt>,
    random_walks: u32,
    iterations: u64,
}

impl<'a> Run<'a> {
    fn new(params: ApfParams, problem: &'a PlanningProblem, seed: u64) -> Self {
        Run {
            params,
            problem,
            checker: problem.checker(),
            goal_points: forward_kinematics(&problem.goal()).points,
            rng: ChaCha8Rng::seed_from_u64(seed),
            seed,
            path: Vec::new(),
            min_clearance: None,
            random_walks: 0,
            iterations: 0,
        }
    }

    fn execute(mut self, termination: &Termination) -> Outcome {
        let started = termination.elapsed();
        let goal = self.problem.goal();
        let mut state = self.checker.check_state(&self.problem.start());
        self.record(&state);
        let mut stall = StallDetector::new(self.params.minimum_progress);
        let mut contact = None;
        let mut final_error;
        let status = loop {
            final_error = (state.q - goal).norm();
            if final_error < self.params.tolerance {
                match self.close_at_goal(&state) {
                    Ok(()) => break Status::Reached,
                    Err(hit) => {
                        contact = Some(hit.contact);
                        break Status::Collision;
                    }
                }
            }
            if self.iterations >= self.params.max_iterations {
                break Status::MaxIterations;
            }
            if let Some(reason) = termination.poll() {
                break Status::from(reason);
            }
            self.iterations += 1;
            let next = gradient_step(
                &state,
                &self.goal_points,
                self.checker.obstacles(),
                self.problem.scene().floor,
                &self.params,
                &self.problem.robot().limits,
            );
            match self.checker.check_motion(&state, &next) {
                Ok(free) => state = free,
                Err(hit) => {
                    contact = Some(hit.contact);
                    break Status::Collision;
                }
            }
            self.record(&state);
            if stall.push(&state.q) {
                if self.random_walks >= self.params.max_random_walks {
                    break Status::LocalMinimum;
                }
                match self.random_walk(&state) {
                    Some(landed) => state = landed,
                    None => break Status::LocalMinimum,
                }
                self.random_walks += 1;
                self.record(&state);
                stall.reset();
            }
        };
        let planning_time = termination.elapsed();
        let time = planning_time.saturating_sub(started);
        let stage = Stage {
            kind: StageKind::Apf,
            status,
            iterations: self.iterations,
            time,
        };
        Outcome {
            status,
            diagnostics: Diagnostics {
                iterations: self.iterations,
                random_walks: self.random_walks,
                final_error,
                min_clearance: self.min_clearance,
                contact,
                path_length: path_length(&self.path),
                planning_time,
                seed: self.seed,
                iteration_cap: self.params.max_iterations,
                planner: Method::Apf,
                stages: vec![stage],
            },
            path: self.path,
        }
    }

    /// Ends the path exactly at the goal, checking the last short motion like every other.
    fn close_at_goal(&mut self, state: &CheckedState) -> Result<(), Blocked> {
        if state.q != self.problem.goal() {
            let at_goal = self.checker.check_motion(state, &self.problem.goal())?;
            self.record(&at_goal);
        }
        Ok(())
    }

    /// Appends a visited configuration and keeps the smallest clearance.
    fn record(&mut self, state: &CheckedState) {
        if let Some(clearance) = state.clearance
            && self
                .min_clearance
                .is_none_or(|m| clearance.distance < m.clearance.distance)
        {
            self.min_clearance = Some(ClearanceAt {
                clearance,
                path_index: self.path.len(),
            });
        }
        self.path.push(state.q);
    }

    /// A random walk that lands only where the motion to it is free.
    fn random_walk(&mut self, state: &CheckedState) -> Option<CheckedState> {
        let size = self.params.walk_size;
        for _ in 0..WALK_ATTEMPTS {
            let mut target = state.q;
            for j in 0..DOF {
                target[j] += self.rng.random_range(-size..=size);
            }
            self.problem.robot().limits.clamp(&mut target);
            if let Ok(landed) = self.checker.check_motion(state, &target) {
                return Some(landed);
            }
        }
        None
    }
}

/// One gradient step (report eq. 14–15): the next configuration along the normalised
/// torque `α τ/‖τ‖`, clamped to the joint limits; the same configuration when `τ = 0`.
pub fn gradient_step(
    state: &CheckedState,
    goal_points: &[Vector3<f64>; CONTROL_POINT_COUNT],
    obstacles: &Obstacles,
    floor: Option<Floor>,
    params: &ApfParams,
    limits: &JointLimits,
) -> JointVector {
    let forces = total_forces(&state.arm, goal_points, obstacles, floor, params);
    let torque = state.arm.jacobian_transpose_times(&forces);
    let norm = torque.norm();
    let mut next = if norm > 0.0 {
        state.q + torque * (params.step_size / norm)
    } else {
        state.q
    };
    limits.clamp(&mut next);
    next
}

/// Attractive plus repulsive force on every control point (report eq. 13), the floor's
/// repulsion included when there is one.
pub fn total_forces(
    arm: &ArmState,
    goal_points: &[Vector3<f64>; CONTROL_POINT_COUNT],
    obstacles: &Obstacles,
    floor: Option<Floor>,
    params: &ApfParams,
) -> [Vector3<f64>; CONTROL_POINT_COUNT] {
    std::array::from_fn(|i| {
        let point = &arm.points[i];
        let mut force = attractive_force(
            point,
            &goal_points[i],
            params.attractive_gain.at(i),
            params.conic_threshold,
        );
        obstacles.for_each_near_point(point, params.influence_distance, |shape| {
            force += repulsive_force(
                point,
                shape,
                params.repulsive_gain.at(i),
                params.influence_distance,
            );
        });
        if let Some(floor) = floor {
            force += floor_repulsive_force(
                point,
                floor.height(),
                params.repulsive_gain.at(i),
                params.influence_distance,
            );
        }
        force
    })
}
