//! One cell of an experiment: one plan through the whole pipeline, reduced to what a
//! parameter study compares.
//!
//! # Behaviour
//! [`run_cell`] runs [`pipeline::run`] on the job (the status is the
//! pipeline's, so a trajectory that fails the final check is no success here either) and
//! keeps the plan's diagnostics and its convergence: ‖q − q_goal‖ along the planner's path
//! against the row index, downsampled to at most [`CONVERGENCE_POINTS`] rows, the first and
//! the last always kept.
//!
//! # Cost
//! The plan's, plus one norm per kept row.

use crate::pipeline::{self, PlanJob};
use crate::planner::{Method, Status, Termination};
use std::time::Duration;

/// Rows kept of a cell's convergence curve.
pub const CONVERGENCE_POINTS: usize = 32;

/// What one cell measured.
#[derive(Debug, Clone, PartialEq)]
pub struct CellOutcome {
    pub status: Status,
    pub planner: Method,
    pub iterations: u64,
    pub random_walks: u32,
    pub path_length: f64,
    pub planning_time: Duration,
    pub final_error: f64,
    /// `(row, ‖q − q_goal‖)` along the planner's path, rows increasing.
    pub convergence: Vec<(usize, f64)>,
}

/// Runs one cell's plan under `termination`.
pub fn run_cell(job: &PlanJob, termination: &Termination) -> CellOutcome {
    let result = pipeline::run(job, termination, 2);
    let d = &result.outcome.diagnostics;
    let goal = job.problem.goal();
    let path = &result.outcome.path;
    let convergence = downsampled_rows(path.len(), CONVERGENCE_POINTS)
        .into_iter()
        .map(|row| (row, (path[row] - goal).norm()))
        .collect();
    CellOutcome {
        status: result.status,
        planner: d.planner,
        iterations: d.iterations,
        random_walks: d.random_walks,
        path_length: d.path_length,
        planning_time: d.planning_time,
        final_error: d.final_error,
        convergence,
    }
}

/// At most `points` row indices of `0..len`, evenly spread, the first and last included.
pub fn downsampled_rows(len: usize, points: usize) -> Vec<usize> {
    if len <= points.max(2) {
        return (0..len).collect();
    }
    let keep = points.max(2);
    let last = len - 1;
    (0..keep).map(|k| k * last / (keep - 1)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn downsampling_keeps_short_curves_whole_and_the_ends_of_long_ones() {
        assert_eq!(downsampled_rows(3, 32), vec![0, 1, 2]);
        let rows = downsampled_rows(1001, 32);
        assert_eq!(rows.len(), 32);
        assert_eq!((rows[0], rows[31]), (0, 1000));
        assert!(rows.windows(2).all(|w| w[1] > w[0]));
    }

    #[test]
    fn a_reached_cell_converges_to_the_goal_and_repeats_exactly() {
        let job = crate::pipeline::map1_job();
        let first = run_cell(&job, &Termination::unbounded());
        assert_eq!(first.status, Status::Reached);
        let (last_row, last_error) = *first.convergence.last().unwrap();
        assert!(
            last_row > 0 && last_error < 1e-9,
            "the path ends at the goal"
        );
        assert!(first.convergence[0].1 > 1.0, "it starts far from the goal");
        let again = run_cell(&job, &Termination::unbounded());
        assert_eq!(
            CellOutcome {
                planning_time: Duration::ZERO,
                ..again
            },
            CellOutcome {
                planning_time: Duration::ZERO,
                ..first
            },
            "every measurement but the time repeats"
        );
    }
}
