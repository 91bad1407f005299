//! The attempts of one best-of-N plan request on the planning pool.
//!
//! # Behaviour
//! Attempt 0 (the request's own seed) is admitted like any plan: a full pool refuses the
//! request with 503. Further attempts start only while the request holds fewer than its
//! share of the workers (`AppState::attempt_workers`, half of them) and a worker is idle,
//! so they never wait in the admission queue and never hold a place another request could
//! take; the rest start as the request's own attempts finish. Every attempt shares the
//! request's deadline and cancel flag: once either stops them, no further attempt starts,
//! and the ones running end with `timeout` or `cancelled`. The answer is the winner of the
//! attempts that ran ([`best_answer`]); `diagnostics.attempts.ran` says how many did.
//!
//! # Cost
//! One pool job per attempt, the async side polling for a free worker every
//! [`IDLE_WORKER_POLL`] while attempts wait.

use crate::api::attempts::{AttemptAnswer, Attempts, best_answer};
use crate::api::{PlanJob, PlanResponse};
use crate::core::best_of::AttemptScore;
use crate::core::pipeline;
use crate::core::planner::Termination;
use crate::http::pool::Saturated;
use crate::http::state::AppState;
use std::sync::Arc;
use std::time::Duration;
use tokio::task::JoinSet;

/// How long waiting attempts wait before asking again for an idle worker.
pub const IDLE_WORKER_POLL: Duration = Duration::from_millis(10);

/// Why a best-of-N request got no answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AttemptsFailed {
    /// The pool had no place for the first attempt.
    Overloaded,
    /// An attempt panicked inside the planner.
    Panicked,
}

/// Plans every attempt of `job` under `termination` and answers the best plan.
pub async fn plan_best_of(
    state: &AppState,
    job: PlanJob,
    attempts: Attempts,
    termination: Termination,
) -> Result<PlanResponse, AttemptsFailed> {
    let job = Arc::new(job);
    let seeds = attempts.seeds(&job);
    let share = state.attempt_workers.max(1);
    let mut answers: Vec<Option<AttemptAnswer>> = seeds.iter().map(|_| None).collect();
    let mut running = JoinSet::new();
    let start = |index: usize, running: &mut JoinSet<_>| -> Result<(), Saturated> {
        let receiver = submit(state, &job, seeds[index], &termination)?;
        running.spawn(async move { (index, receiver.await) });
        Ok(())
    };
    start(0, &mut running).map_err(|Saturated| AttemptsFailed::Overloaded)?;
    let mut next = 1;
    loop {
        let may_start = |next: usize| next < seeds.len() && termination.poll().is_none();
        while may_start(next) && running.len() < share && has_idle_worker(state) {
            if start(next, &mut running).is_err() {
                break;
            }
            next += 1;
        }
        let waiting = may_start(next);
        let joined = if waiting {
            tokio::select! {
                joined = running.join_next() => joined,
                () = tokio::time::sleep(IDLE_WORKER_POLL) => continue,
            }
        } else {
            running.join_next().await
        };
        match joined {
            Some(Ok((index, Ok(answer)))) => answers[index] = Some(answer),
            Some(_) => return Err(AttemptsFailed::Panicked),
            None if waiting => tokio::time::sleep(IDLE_WORKER_POLL).await,
            None => break,
        }
    }
    best_answer(answers, attempts.best_by).ok_or(AttemptsFailed::Overloaded)
}

/// Whether a worker of the pool has nothing to do.
fn has_idle_worker(state: &AppState) -> bool {
    state.pool.busy() + state.pool.queued() < state.pool.workers()
}

/// Admits one attempt of `job` with `seed` to the pool.
fn submit(
    state: &AppState,
    job: &Arc<PlanJob>,
    seed: u64,
    termination: &Termination,
) -> Result<tokio::sync::oneshot::Receiver<AttemptAnswer>, Saturated> {
    let job = Arc::clone(job);
    let termination = termination.clone();
    let max_rows = state.max_path_rows;
    let worker_state = state.clone();
    state.pool.try_submit(move || {
        let attempt = job.with_seed(seed);
        let result = pipeline::run(&attempt, &termination, max_rows);
        let response = PlanResponse::new(&attempt, &result);
        worker_state
            .metrics
            .record_plan(response.status, response.diagnostics.planning_time_ms / 1e3);
        AttemptAnswer {
            score: AttemptScore::of(&result),
            response,
        }
    })
}
