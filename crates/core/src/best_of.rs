//! Best-of-N: one plan request planned with several seeds, answering the best plan.
//!
//! # Behaviour
//! Attempt `i` of a request with seed `s` plans with seed `s + i` (wrapping), so attempt 0
//! is the request itself and any attempt can be replayed alone by sending its seed. Of the
//! attempts that ran, the winner is the reached plan with the least score ([`BestBy`]);
//! ties go to the earlier attempt, so the same attempts always give the same winner. When
//! none reached, the winner is the attempt that ended closest to the goal (least final
//! error), again the earlier on a tie, so the answer still shows the most promising try.
//!
//! # Cost
//! One pass over the attempts; the planning itself is the caller's.

use crate::pipeline::PlanResult;
use crate::planner::Status;
use std::cmp::Ordering;

/// What makes one reached plan better than another.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BestBy {
    /// The shorter joint-space path (sum of the rows' distances, rad).
    #[default]
    PathLength,
    /// The shorter timed trajectory, s.
    Duration,
}

impl BestBy {
    pub const ALL: [BestBy; 2] = [BestBy::PathLength, BestBy::Duration];

    /// The criterion's wire name.
    pub fn as_str(self) -> &'static str {
        match self {
            BestBy::PathLength => "path_length",
            BestBy::Duration => "duration",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|b| b.as_str() == name)
    }
}

/// The seeds of `attempts` attempts of a request with `seed`: `seed`, `seed + 1`, … (wrapping).
pub fn attempt_seeds(seed: u64, attempts: u32) -> Vec<u64> {
    (0..u64::from(attempts))
        .map(|i| seed.wrapping_add(i))
        .collect()
}

/// What the choice of a winner reads of one attempt's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AttemptScore {
    /// Reached, with a trajectory that passed the final check.
    pub reached: bool,
    /// Joint-space path length of the planner's path, rad.
    pub path_length: f64,
    /// Duration of the timed trajectory, s; `None` without one.
    pub duration: Option<f64>,
    /// Joint-space distance to the goal where the planner ended, rad.
    pub final_error: f64,
}

impl AttemptScore {
    pub fn of(result: &PlanResult) -> Self {
        let diagnostics = &result.outcome.diagnostics;
        AttemptScore {
            reached: result.status == Status::Reached,
            path_length: diagnostics.path_length,
            duration: result
                .trajectory
                .as_ref()
                .ok()
                .map(|timed| timed.trajectory.duration()),
            final_error: diagnostics.final_error,
        }
    }

    /// The score `best_by` ranks a reached attempt by (lower is better).
    fn score(&self, best_by: BestBy) -> f64 {
        match best_by {
            BestBy::PathLength => self.path_length,
            BestBy::Duration => self.duration.unwrap_or(f64::INFINITY),
        }
    }
}

/// The index of the winning attempt among `attempts` (`None`: the attempt did not run), or
/// `None` when none ran.
pub fn winner(attempts: &[Option<AttemptScore>], best_by: BestBy) -> Option<usize> {
    let ran = attempts
        .iter()
        .enumerate()
        .filter_map(|(i, a)| a.as_ref().map(|a| (i, a)));
    let reached = ran
        .clone()
        .filter(|(_, a)| a.reached)
        .min_by(|(_, a), (_, b)| ascending(a.score(best_by), b.score(best_by)));
    reached
        .or_else(|| ran.min_by(|(_, a), (_, b)| ascending(a.final_error, b.final_error)))
        .map(|(i, _)| i)
}

/// `min_by` keeps the first of equal elements, so a tie goes to the earlier attempt.
fn ascending(a: f64, b: f64) -> Ordering {
    a.total_cmp(&b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reached(path_length: f64, duration: f64) -> Option<AttemptScore> {
        Some(AttemptScore {
            reached: true,
            path_length,
            duration: Some(duration),
            final_error: 0.01,
        })
    }

    fn stopped(final_error: f64) -> Option<AttemptScore> {
        Some(AttemptScore {
            reached: false,
            path_length: 0.1,
            duration: None,
            final_error,
        })
    }

    #[test]
    fn seeds_count_up_from_the_request_seed_and_wrap() {
        assert_eq!(attempt_seeds(7, 3), [7, 8, 9]);
        assert_eq!(attempt_seeds(u64::MAX, 2), [u64::MAX, 0]);
        assert_eq!(attempt_seeds(0, 1), [0]);
    }

    #[test]
    fn the_shortest_reached_attempt_wins_by_the_chosen_measure() {
        let attempts = [stopped(0.5), reached(3.0, 1.0), None, reached(2.0, 4.0)];
        assert_eq!(winner(&attempts, BestBy::PathLength), Some(3));
        assert_eq!(winner(&attempts, BestBy::Duration), Some(1));
    }

    #[test]
    fn a_tie_goes_to_the_earlier_attempt() {
        let attempts = [reached(2.0, 1.0), reached(2.0, 1.0)];
        assert_eq!(winner(&attempts, BestBy::PathLength), Some(0));
        assert_eq!(
            winner(&[stopped(0.3), stopped(0.3)], BestBy::Duration),
            Some(0)
        );
    }

    #[test]
    fn without_a_reached_attempt_the_closest_to_the_goal_wins() {
        let attempts = [stopped(0.9), None, stopped(0.2), stopped(0.4)];
        assert_eq!(winner(&attempts, BestBy::PathLength), Some(2));
        assert_eq!(winner(&[None, None], BestBy::PathLength), None);
    }

    #[test]
    fn names_round_trip() {
        for best_by in BestBy::ALL {
            assert_eq!(BestBy::from_name(best_by.as_str()), Some(best_by));
        }
        assert_eq!(BestBy::from_name("length"), None);
    }
}
