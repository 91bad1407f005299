//! Random shortcutting of a collision-free path: replace a stretch between two random points
//! of the path by the straight joint-space motion between them when that motion is free.
//!
//! # Behaviour
//! Each attempt draws two arc-length positions from the seeded RNG; if they fall on different
//! segments, the stretch between them is replaced by the straight motion when
//! [`ValidityChecker::check_motion`] accepts it and it is shorter. The path keeps its first
//! and last rows, every new row lies on the old path, and every segment stays motion-checked,
//! so the result is as collision-free as the input and never longer. The termination value
//! is polled before every attempt; a stopped shortcut returns the path as it is then.
//!
//! # Cost
//! One attempt is one clearance query and one motion check, plus a pass over the path's
//! segment lengths.

use super::motion::ProbedMotion;
use crate::planner::outcome::Status;
use crate::planner::termination::{StopReason, Termination};
use crate::planner::validity::ValidityChecker;
use crate::robot::JointVector;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Shortening smaller than this (rad) is not worth an extra row.
const MIN_GAIN: f64 = 1e-9;

/// How a shortcut pass ended: `Reached` after every attempt, otherwise what stopped it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShortcutRun {
    pub status: Status,
    pub attempts: u64,
}

/// A point on the path: segment `segment` (rows `segment` to `segment + 1`) at fraction `t`.
#[derive(Debug, Clone, Copy)]
struct PathPoint {
    segment: usize,
    t: f64,
}

fn locate(lengths: &[f64], mut s: f64) -> PathPoint {
    for (segment, &length) in lengths.iter().enumerate() {
        if s <= length || segment + 1 == lengths.len() {
            let t = if length > 0.0 {
                (s / length).clamp(0.0, 1.0)
            } else {
                0.0
            };
            return PathPoint { segment, t };
        }
        s -= length;
    }
    PathPoint { segment: 0, t: 0.0 }
}

fn interpolate(path: &[JointVector], point: PathPoint) -> JointVector {
    let (a, b) = (path[point.segment], path[point.segment + 1]);
    a + (b - a) * point.t
}

/// Shortens `path` in place with up to `attempts` random shortcuts.
pub fn shortcut(
    path: &mut Vec<JointVector>,
    checker: &ValidityChecker,
    motion: &ProbedMotion,
    rng: &mut ChaCha8Rng,
    attempts: u32,
    termination: &Termination,
) -> ShortcutRun {
    let mut lengths: Vec<f64> = Vec::with_capacity(path.len());
    for attempt in 0..u64::from(attempts) {
        match termination.poll() {
            Some(StopReason::Timeout) => {
                return ShortcutRun {
                    status: Status::Timeout,
                    attempts: attempt,
                };
            }
            Some(StopReason::Cancelled) => {
                return ShortcutRun {
                    status: Status::Cancelled,
                    attempts: attempt,
                };
            }
            None => {}
        }
        if path.len() < 3 {
            return ShortcutRun {
                status: Status::Reached,
                attempts: attempt,
            };
        }
        lengths.clear();
        lengths.extend(path.windows(2).map(|w| (w[1] - w[0]).norm()));
        let total: f64 = lengths.iter().sum();
        let (s1, s2) = (rng.random_range(0.0..=total), rng.random_range(0.0..=total));
        let (from, to) = (locate(&lengths, s1.min(s2)), locate(&lengths, s1.max(s2)));
        if from.segment == to.segment {
            continue;
        }
        let (a, b) = (interpolate(path, from), interpolate(path, to));
        let replaced = lengths[from.segment] * (1.0 - from.t)
            + lengths[from.segment + 1..to.segment].iter().sum::<f64>()
            + lengths[to.segment] * to.t;
        if (b - a).norm() >= replaced - MIN_GAIN {
            continue;
        }
        let start = checker.check_state(&a);
        if !start.is_free() || motion.check(checker, &start, &b).is_none() {
            continue;
        }
        let (before, after) = (path[from.segment], path[to.segment + 1]);
        let ends = [a, b].into_iter().filter(|q| *q != before && *q != after);
        path.splice(from.segment + 1..=to.segment, ends);
    }
    ShortcutRun {
        status: Status::Reached,
        attempts: u64::from(attempts),
    }
}
