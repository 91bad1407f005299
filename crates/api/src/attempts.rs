//! Best-of-N on the wire: a plan request's `attempts` and `best_by`, validated, and the
//! `diagnostics.attempts` report of the answer that won.
//!
//! # Behaviour
//! [`best_of_job`] validates the request as [`plan_job`] does, then `attempts` (1 to the
//! server's maximum) and `best_by`. The caller plans each seed of [`Attempts::seeds`] and
//! hands the answers that ran to [`best_answer`], which picks the winner with
//! [`panda_planner_core::best_of::winner`] and attaches the report of every attempt to it.
//! A request with one attempt is answered exactly as before: no report.

use super::attempts_report::{AttemptReport, AttemptsReport};
use super::convert::{RequestLimits, plan_job};
use super::error::ApiError;
use super::plan::PlanRequest;
use super::response::PlanResponse;
use panda_planner_core::best_of::{AttemptScore, BestBy, attempt_seeds, winner};
use panda_planner_core::pipeline::PlanJob;

/// How many seeds a request plans, and how their plans are ranked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Attempts {
    pub count: u32,
    pub best_by: BestBy,
}

impl Attempts {
    /// The seed of each attempt of `job`, attempt 0 first (the job's own).
    pub fn seeds(&self, job: &PlanJob) -> Vec<u64> {
        attempt_seeds(job.seed, self.count)
    }
}

/// Validates `request` into its job and its attempts; the attempts are checked after
/// everything [`plan_job`] checks.
pub fn best_of_job(
    request: PlanRequest,
    limits: &RequestLimits,
) -> Result<(PlanJob, Attempts), ApiError> {
    let count = request.attempts;
    let best_by = request.best_by.clone();
    let job = plan_job(request, limits)?;
    let attempts = Attempts {
        count: attempt_count(count, limits.max_attempts)?,
        best_by: best_by_name(best_by.as_deref())?,
    };
    Ok((job, attempts))
}

fn attempt_count(count: Option<u32>, max_attempts: u32) -> Result<u32, ApiError> {
    match count {
        None => Ok(1),
        Some(n) if (1..=max_attempts).contains(&n) => Ok(n),
        Some(n) => Err(ApiError::invalid(format!(
            "attempts = {n}: must be between 1 and {max_attempts}"
        ))),
    }
}

fn best_by_name(name: Option<&str>) -> Result<BestBy, ApiError> {
    let Some(name) = name else {
        return Ok(BestBy::default());
    };
    BestBy::from_name(name).ok_or_else(|| {
        let known: Vec<&str> = BestBy::ALL.iter().map(|b| b.as_str()).collect();
        ApiError::invalid(format!(
            "best_by: unknown criterion {name:?} (expected one of {})",
            known.join(", ")
        ))
    })
}

/// One attempt that ran: its answer and what ranks it.
#[derive(Debug, Clone)]
pub struct AttemptAnswer {
    pub score: AttemptScore,
    pub response: PlanResponse,
}

/// The winning answer among `answers` (one per seed, `None` for an attempt that did not
/// run), with the report of every attempt when more than one was requested; `None` when no
/// attempt ran.
pub fn best_answer(answers: Vec<Option<AttemptAnswer>>, best_by: BestBy) -> Option<PlanResponse> {
    let scores: Vec<Option<AttemptScore>> = answers
        .iter()
        .map(|a| a.as_ref().map(|a| a.score))
        .collect();
    let winner = winner(&scores, best_by)?;
    let requested = u32::try_from(answers.len()).unwrap_or(u32::MAX);
    let ran: Vec<&AttemptAnswer> = answers.iter().flatten().collect();
    let report = AttemptsReport {
        requested,
        ran: count(ran.len()),
        reached: count(ran.iter().filter(|a| a.score.reached).count()),
        best_by: best_by.as_str(),
        winner_seed: answers[winner].as_ref()?.response.diagnostics.seed,
        attempts: ran
            .iter()
            .map(|a| AttemptReport {
                seed: a.response.diagnostics.seed,
                status: a.response.status,
                path_length: a.score.path_length,
                duration: a.score.duration,
            })
            .collect(),
    };
    let mut answers = answers;
    let mut response = answers[winner].take()?.response;
    if requested > 1 {
        response.diagnostics.attempts = Some(report);
    }
    Some(response)
}

fn count(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn attempts_are_refused_outside_one_to_the_maximum_naming_the_bound() {
        assert_eq!(attempt_count(None, 16).unwrap(), 1);
        assert_eq!(attempt_count(Some(16), 16).unwrap(), 16);
        for n in [0, 17] {
            let err = attempt_count(Some(n), 16).unwrap_err();
            assert_eq!(
                err.detail,
                format!("attempts = {n}: must be between 1 and 16")
            );
        }
    }

    #[test]
    fn an_unknown_criterion_is_refused_naming_the_known_ones() {
        assert_eq!(best_by_name(None).unwrap(), BestBy::PathLength);
        assert_eq!(best_by_name(Some("duration")).unwrap(), BestBy::Duration);
        let err = best_by_name(Some("time")).unwrap_err();
        assert_eq!(
            err.detail,
            "best_by: unknown criterion \"time\" (expected one of path_length, duration)"
        );
    }
}
