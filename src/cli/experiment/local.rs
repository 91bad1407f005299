//! The cells of a range run on this machine's cores, as `panda-planner experiment` does
//! without `--server`.
//!
//! # Behaviour
//! Threads take the next cell index from a shared counter, so a slow cell holds up only its
//! own thread; the reports come back in index order.
//!
//! # Cost
//! The cells' plans, on `threads` threads (one per core by default).

use super::Failure;
use indicatif::ProgressBar;
use panda_planner::api::ApiError;
use panda_planner::api::experiment::{CellReport, Experiment};
use panda_planner::core::experiment::run_cell;
use panda_planner::core::planner::Termination;
use std::ops::Range;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Runs `cells` of `experiment` on `threads` threads and answers their reports in order.
pub(super) fn run(
    experiment: &Experiment,
    cells: Range<usize>,
    threads: Option<usize>,
    bar: &ProgressBar,
) -> Result<Vec<CellReport>, Failure> {
    let count = cells.len();
    let threads = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, count.max(1));
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<CellReport, ApiError>>>> = Mutex::new(vec![None; count]);
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let position = next.fetch_add(1, Ordering::Relaxed);
                    if position >= count {
                        return;
                    }
                    let index = cells.start + position;
                    let result = experiment.cell_job(index).map(|(job, request)| {
                        let outcome = run_cell(&job, &Termination::with_timeout(job.timeout));
                        experiment.report(index, &request, &outcome)
                    });
                    results.lock().expect("results lock")[position] = Some(result);
                    bar.inc(1);
                }
            });
        }
    });
    let results = results.into_inner().expect("results lock");
    results
        .into_iter()
        .map(|r| r.expect("every cell ran").map_err(Failure::Refused))
        .collect()
}
