//! The hybrid planner behind `auto`: the potential field first, and where it stops short,
//! RRT-Connect from the start, both inside the one termination value.
//!
//! # Behaviour
//! The potential field runs first with the request's parameters and a budget: at most
//! [`AUTO_FIELD_ITERATIONS`] iterations and no random walks ([`AUTO_RANDOM_WALKS`]). Where
//! the field works it descends to the goal well within that; where it does not, it ends in
//! `collision`, `local_minimum` or, on the budget, `max_iterations`, and RRT-Connect plans
//! from the start under the same termination value. Its shortcut path is returned, with the
//! field's stage listed first in [`Diagnostics::stages`](super::Diagnostics) so the time
//! split is visible. A field that reached the goal, or was stopped by the deadline or
//! cancellation, is returned as it is.
//!
//! The field is not run at all where it provably cannot arrive within the budget
//! ([`AutoPlanner::field_can_arrive`]: the goal farther than the budget's iterations times
//! `step_size`, plus `tolerance`: 3.05 rad at the defaults); RRT-Connect then plans alone and
//! the stages start with `rrt_connect`. Most random start and goal pairs are farther apart
//! than that, and the field's stage cost them time without reaching (the planners bench's
//! `reached by the field` column counts how often it reaches).
//!
//! Why a budget: with the tuned defaults, of 129 potential-field successes on the course
//! pairs (× 20 seeds) and 240 seeded random pairs, the fastest took 242 iterations and the
//! median 3628, while RRT-Connect solves such problems in about a millisecond; a descent
//! that has not arrived after [`AUTO_FIELD_ITERATIONS`] steps (3 rad of travel at the default
//! step) is cheaper to abandon than to follow. Why no random walks: the report (§3.2, §4)
//! found that in narrow or cluttered scenes the walks wander into walls, and escaping is what
//! the sampling planner is for.
//!
//! # Cost
//! At most [`AUTO_FIELD_ITERATIONS`] potential-field iterations, then the sampling planner's
//! search and shortcutting; the deadline bounds the sum.

use super::apf::{ApfParams, ApfPlanner, ParamError};
use super::outcome::{Outcome, Status};
use super::problem::PlanningProblem;
use super::rrt::{RrtConnect, RrtParams};
use super::termination::Termination;

/// Random walks the potential field may take inside `auto` before handing over.
pub const AUTO_RANDOM_WALKS: u32 = 0;

/// Iterations the potential field may take inside `auto` before handing over (fewer if the
/// request's `max_iterations` is lower).
pub const AUTO_FIELD_ITERATIONS: u64 = 100;

/// The potential field, then RRT-Connect when the field stops short.
#[derive(Debug, Clone)]
pub struct AutoPlanner {
    apf: ApfPlanner,
    rrt: RrtConnect,
}

impl AutoPlanner {
    /// `apf` are the request's potential-field parameters; the field runs within the budget
    /// of [`AUTO_FIELD_ITERATIONS`] and [`AUTO_RANDOM_WALKS`].
    pub fn new(apf: ApfParams, rrt: RrtParams) -> Result<Self, ParamError> {
        let apf = ApfParams {
            max_iterations: apf.max_iterations.min(AUTO_FIELD_ITERATIONS),
            max_random_walks: AUTO_RANDOM_WALKS,
            ..apf
        };
        Ok(AutoPlanner {
            apf: ApfPlanner::new(apf)?,
            rrt: RrtConnect::new(rrt)?,
        })
    }

    /// The potential field's parameters within the budget: the ones it runs with.
    pub fn apf_params(&self) -> &ApfParams {
        self.apf.params()
    }

    /// Whether the field could reach the goal within its budget at all. Every iteration
    /// moves the arm at most `step_size` in joint space (the normalised step, then the clamp
    /// to the joint limits, which moves no configuration farther from another inside them),
    /// and without random walks nothing else moves it, so after `n` iterations the field is
    /// at least `‖start − goal‖ − n·step_size` from the goal; it reaches only below
    /// `tolerance`.
    pub fn field_can_arrive(&self, problem: &PlanningProblem) -> bool {
        let p = self.apf.params();
        let reach = p.max_iterations as f64 * p.step_size + p.tolerance;
        (problem.start() - problem.goal()).norm() < reach
    }

    pub fn solve(
        &self,
        problem: &PlanningProblem,
        seed: u64,
        termination: &Termination,
    ) -> Outcome {
        if !self.field_can_arrive(problem) {
            return self.rrt.solve(problem, seed, termination);
        }
        let field = self.apf.solve(problem, seed, termination);
        if !matches!(
            field.status,
            Status::Collision | Status::LocalMinimum | Status::MaxIterations
        ) {
            return field;
        }
        let mut sampled = self.rrt.solve(problem, seed, termination);
        let mut stages = field.diagnostics.stages;
        stages.append(&mut sampled.diagnostics.stages);
        sampled.diagnostics.stages = stages;
        sampled
    }
}
