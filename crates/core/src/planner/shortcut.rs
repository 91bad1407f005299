//! Random shortcutting of a collision-free path: replace a stretch between two random points
//! of the path by the straight joint-space motion between them when that motion is free: the
//! random part of a path's one shortening ([`simplify`](super::simplify)).
//!
//! # Behaviour
//! Each attempt draws two arc-length positions from the seeded RNG; if they fall on different
//! segments, the stretch between them is replaced by the straight motion when it is shorter
//! and [`probed_motion`] (the probes, then [`ValidityChecker::check_motion`]) accepts it. The
//! path keeps its first and last rows, every new row lies on the old path, and every segment
//! stays motion-checked, so the result is as collision-free as the input and never longer.
//! The termination value is polled before every attempt; a stopped shortcut returns the path
//! as it is then. The same path, RNG state and attempts give the same result.
//!
//! # Cost
//! One attempt is one state check and one motion check, plus a pass over the path's segment
//! lengths.

use super::motion::probed_motion;
use super::outcome::Status;
use super::termination::Termination;
use super::validity::ValidityChecker;
use crate::robot::JointVector;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Joint-space distance (rad) below which a shortcut is not worth taking.
pub const MIN_GAIN: f64 = 1e-9;

/// How a shortcut pass ended: `Reached` after every attempt, otherwise what stopped it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShortcutRun {
    pub status: Status,
    pub attempts: u64,
}

/// The point at arc length `u` along `path` (`cumulative` holds each row's arc length): the
/// index of the segment it lies on and the point.
fn point_at(path: &[JointVector], cumulative: &[f64], u: f64) -> (usize, JointVector) {
    let segment = cumulative
        .partition_point(|&c| c <= u)
        .clamp(1, path.len() - 1)
        - 1;
    let span = cumulative[segment + 1] - cumulative[segment];
    let fraction = if span > 0.0 {
        ((u - cumulative[segment]) / span).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (
        segment,
        path[segment] + (path[segment + 1] - path[segment]) * fraction,
    )
}

/// Shortens `path` in place with up to `attempts` random shortcuts drawn from `rng`.
pub fn shortcut(
    path: &mut Vec<JointVector>,
    checker: &ValidityChecker,
    rng: &mut ChaCha8Rng,
    attempts: u32,
    termination: &Termination,
) -> ShortcutRun {
    let mut cumulative: Vec<f64> = Vec::with_capacity(path.len());
    for attempt in 0..u64::from(attempts) {
        if let Some(reason) = termination.poll() {
            return ShortcutRun {
                status: Status::from(reason),
                attempts: attempt,
            };
        }
        if path.len() < 3 {
            return ShortcutRun {
                status: Status::Reached,
                attempts: attempt,
            };
        }
        cumulative.clear();
        let mut total = 0.0;
        cumulative.push(0.0);
        for w in path.windows(2) {
            total += (w[1] - w[0]).norm();
            cumulative.push(total);
        }
        let (u, v) = (rng.random_range(0.0..=total), rng.random_range(0.0..=total));
        let (a_segment, a) = point_at(path, &cumulative, u.min(v));
        let (b_segment, b) = point_at(path, &cumulative, u.max(v));
        if a_segment == b_segment {
            continue;
        }
        let replaced = (a - path[a_segment + 1]).norm()
            + (cumulative[b_segment] - cumulative[a_segment + 1])
            + (b - path[b_segment]).norm();
        if (b - a).norm() >= replaced - MIN_GAIN {
            continue;
        }
        let a_state = checker.check_state(&a);
        if !a_state.is_free() || probed_motion(checker, &a_state, &b).is_none() {
            continue;
        }
        let ends = [
            (a != path[a_segment]).then_some(a),
            (b != path[b_segment + 1]).then_some(b),
        ];
        path.splice(a_segment + 1..=b_segment, ends.into_iter().flatten());
    }
    ShortcutRun {
        status: Status::Reached,
        attempts: u64::from(attempts),
    }
}
