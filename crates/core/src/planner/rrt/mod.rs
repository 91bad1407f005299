//! RRT-Connect (Kuffner and LaValle, 2000) in joint space, then the path's one shortening.
//!
//! # Behaviour
//! The straight motion from start to goal is tried first. Otherwise two trees grow, one from
//! the start and one from the goal. Each round draws a configuration uniformly inside the
//! joint limits from the request's seeded RNG, extends the current tree one step of at most
//! `range` toward it, and, if that step was free, greedily extends the other tree toward the
//! new node until it reaches it (a path) or is blocked; then the trees swap roles. Every
//! step passes the cheap probes of [`motion`](super::motion) and then
//! [`ValidityChecker::check_motion`], so every edge is collision-free at the checker's
//! resolution (it cannot pass through map1's 6.35 mm plate). The found path is then
//! shortened by [`simplify`](super::simplify) (greedy reduction, `shortcut_attempts` random
//! shortcuts, collinear merge), the only shortening it gets: the pipeline times it as it is.
//! The termination value is polled before every
//! extension step. The same problem, parameters and seed give the same path.
//!
//! When no path is found (iteration cap, deadline, cancellation or a full tree) the outcome's
//! path is the start tree's branch to its node nearest the goal.
//!
//! # Cost
//! A round is one or more motion checks plus a linear nearest-neighbour scan of each tree it
//! touches. Trees grow by doubling up to `max_nodes` (so a plan pays for the nodes it adds,
//! not for the cap); otherwise the sampling loop allocates nothing.

pub mod params;
pub mod tree;

pub use params::RrtParams;

use super::apf::ParamError;
use super::motion::probed_motion;
use super::outcome::{
    ClearanceAt, Diagnostics, Method, Outcome, Stage, StageKind, Status, path_length,
};
use super::problem::PlanningProblem;
use super::simplify::simplify;
use super::termination::Termination;
use super::validity::{CheckedState, ValidityChecker};
use crate::robot::{DOF, JointVector};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tree::Tree;

/// The sampling planner with validated parameters.
#[derive(Debug, Clone)]
pub struct RrtConnect {
    params: RrtParams,
}

/// Where one extension step got to.
enum Extension {
    /// The step was blocked; nothing was added.
    Trapped,
    /// A node was added partway toward the target.
    Advanced(u32),
    /// The target itself was added.
    Reached(u32),
}

/// How the sampling stage ended: the found path, or why there is none.
enum Search {
    Found(Vec<JointVector>),
    Stopped(Status),
}

impl RrtConnect {
    pub fn new(params: RrtParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(RrtConnect { params })
    }

    pub fn params(&self) -> &RrtParams {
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
    params: RrtParams,
    problem: &'a PlanningProblem,
    checker: &'a ValidityChecker,
    rng: ChaCha8Rng,
    seed: u64,
    iterations: u64,
}

impl<'a> Run<'a> {
    fn new(params: RrtParams, problem: &'a PlanningProblem, seed: u64) -> Self {
        Run {
            params,
            problem,
            checker: problem.checker(),
            rng: ChaCha8Rng::seed_from_u64(seed),
            seed,
            iterations: 0,
        }
    }

    fn execute(mut self, termination: &Termination) -> Outcome {
        let started = termination.elapsed();
        let start = self.checker.check_state(&self.problem.start());
        let goal = self.checker.check_state(&self.problem.goal());
        let mut trees = [
            Tree::new(&start, self.params.max_nodes),
            Tree::new(&goal, self.params.max_nodes),
        ];
        let search = self.search(&start, &mut trees, termination);
        let searched = termination.elapsed();
        let mut stages = vec![Stage {
            kind: StageKind::RrtConnect,
            status: match search {
                Search::Found(_) => Status::Reached,
                Search::Stopped(status) => status,
            },
            iterations: self.iterations,
            time: searched.saturating_sub(started),
        }];
        let (status, mut path) = match search {
            Search::Found(path) => (Status::Reached, path),
            Search::Stopped(status) => {
                let closest = trees[0].nearest(&self.problem.goal());
                let mut branch: Vec<JointVector> = trees[0].branch(closest).collect();
                branch.reverse();
                (status, branch)
            }
        };
        // A found path is free at every row and motion, so it always simplifies; were it
        // ever refused, the path stays as found and the pipeline reports why.
        if status == Status::Reached
            && let Ok(simplified) = simplify(
                &path,
                self.checker,
                &self.problem.envelope(),
                &mut self.rng,
                self.params.shortcut_attempts,
                termination,
            )
        {
            path = simplified.path;
            stages.push(Stage {
                kind: StageKind::Shortcut,
                status: simplified.shortcuts.status,
                iterations: simplified.shortcuts.attempts,
                time: termination.elapsed().saturating_sub(searched),
            });
        }
        let last = path.last().copied().unwrap_or(self.problem.start());
        Outcome {
            status,
            diagnostics: Diagnostics {
                iterations: self.iterations,
                random_walks: 0,
                final_error: (last - self.problem.goal()).norm(),
                min_clearance: self.min_clearance(&path),
                contact: None,
                path_length: path_length(&path),
                planning_time: termination.elapsed(),
                seed: self.seed,
                iteration_cap: self.params.max_iterations,
                planner: Method::RrtConnect,
                stages,
            },
            path,
        }
    }

    /// Grows the two trees until they connect, or says what stopped them.
    fn search(
        &mut self,
        start: &CheckedState,
        trees: &mut [Tree; 2],
        termination: &Termination,
    ) -> Search {
        if probed_motion(self.checker, start, &self.problem.goal()).is_some() {
            return Search::Found(vec![self.problem.start(), self.problem.goal()]);
        }
        let mut active = 0;
        loop {
            if let Some(stopped) = self.stop_reason(termination) {
                return Search::Stopped(stopped);
            }
            if trees.iter().any(Tree::is_full) {
                return Search::Stopped(Status::MaxIterations);
            }
            self.iterations += 1;
            let sample = self.sample();
            let (grown, other) = split(trees, active);
            let from = grown.nearest(&sample);
            let added = match self.extend(grown, from, &sample) {
                Extension::Trapped => None,
                Extension::Advanced(node) | Extension::Reached(node) => Some(node),
            };
            if let Some(node) = added {
                let target = *grown.configuration(node);
                match self.connect(other, &target, termination) {
                    Ok(Some(joined)) => return Search::Found(join(trees, active, node, joined)),
                    Ok(None) => {}
                    Err(stopped) => return Search::Stopped(stopped),
                }
            }
            active = 1 - active;
        }
    }

    /// Why to stop before the next round, if at all.
    fn stop_reason(&self, termination: &Termination) -> Option<Status> {
        match termination.poll() {
            Some(reason) => Some(Status::from(reason)),
            None => {
                (self.iterations >= self.params.max_iterations).then_some(Status::MaxIterations)
            }
        }
    }

    /// A configuration drawn uniformly inside the joint limits.
    fn sample(&mut self) -> JointVector {
        let limits = &self.problem.robot().limits;
        let mut q = JointVector::zeros();
        for j in 0..DOF {
            q[j] = self.rng.random_range(limits.lower[j]..=limits.upper[j]);
        }
        q
    }

    /// One step of at most `range` from node `from` toward `target`.
    fn extend(&self, tree: &mut Tree, from: u32, target: &JointVector) -> Extension {
        if tree.is_full() {
            return Extension::Trapped;
        }
        let state = tree.state(from);
        let offset = target - state.q;
        let distance = offset.norm();
        let reaches = distance <= self.params.range;
        let next = if reaches {
            *target
        } else {
            state.q + offset * (self.params.range / distance)
        };
        match probed_motion(self.checker, &state, &next) {
            Some(free) => {
                let node = tree.push(&free, from);
                if reaches {
                    Extension::Reached(node)
                } else {
                    Extension::Advanced(node)
                }
            }
            None => Extension::Trapped,
        }
    }

    /// Extends `tree` toward `target` until it reaches it (`Some(node)`), is blocked (`None`),
    /// or the termination value stops the plan.
    fn connect(
        &self,
        tree: &mut Tree,
        target: &JointVector,
        termination: &Termination,
    ) -> Result<Option<u32>, Status> {
        let mut from = tree.nearest(target);
        loop {
            match self.extend(tree, from, target) {
                Extension::Trapped => return Ok(None),
                Extension::Reached(node) => return Ok(Some(node)),
                Extension::Advanced(node) => from = node,
            }
            if let Some(reason) = termination.poll() {
                return Err(Status::from(reason));
            }
        }
    }

    /// The smallest clearance over the path's rows.
    fn min_clearance(&self, path: &[JointVector]) -> Option<ClearanceAt> {
        let mut best: Option<ClearanceAt> = None;
        for (path_index, q) in path.iter().enumerate() {
            if let Some(clearance) = self.checker.check_state(q).clearance
                && best.is_none_or(|b| clearance.distance < b.clearance.distance)
            {
                best = Some(ClearanceAt {
                    clearance,
                    path_index,
                });
            }
        }
        best
    }
}

/// The tree at `active` and the other one, both mutable.
fn split(trees: &mut [Tree; 2], active: usize) -> (&mut Tree, &mut Tree) {
    let [start_tree, goal_tree] = trees;
    if active == 0 {
        (start_tree, goal_tree)
    } else {
        (goal_tree, start_tree)
    }
}

/// The path from the start root to the goal root through the two nodes that met: `node` of
/// the tree at `active` and `joined` of the other, which hold the same configuration.
fn join(trees: &[Tree; 2], active: usize, node: u32, joined: u32) -> Vec<JointVector> {
    let (start_node, goal_node) = if active == 0 {
        (node, joined)
    } else {
        (joined, node)
    };
    let mut path: Vec<JointVector> = trees[0].branch(start_node).collect();
    path.reverse();
    path.extend(trees[1].branch(goal_node).skip(1));
    path
}
