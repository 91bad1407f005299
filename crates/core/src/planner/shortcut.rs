//! Random shortcutting of a collision-free path: replace a stretch between two random points
//! of the path by the straight joint-space motion between them when that motion is free and
//! the robot would run it sooner: the random part of a path's one shortening
//! ([`simplify`](super::simplify)).
//!
//! # Behaviour
//! Each attempt draws two arc-length positions from the seeded RNG; if they fall on different
//! segments, the stretch between them is replaced by the straight motion when that saves
//! time and the motion is free: its probes inside ([`inner_probes_clear`]: its ends lie on
//! the checked path) first, then, only where they pass, the state at its start and
//! [`ValidityChecker::check_motion`].
//! The time is the time law's ([`crate::time_law::segment`]): the robot comes to rest at every
//! waypoint, so the stretch costs the rest-to-rest durations of the segments it touches, and
//! the shortcut those of the segment to its first point, itself, and the segment from its last
//! point, each within `limits`. A shortcut that cuts a corner near it adds a stop for little
//! length and is refused; one that removes waypoints is taken even when it saves little
//! length. The path keeps its first and last rows, every new row lies on the old path, and
//! every segment stays motion-checked, so the result is as collision-free as the input, never
//! longer (a straight motion is never longer than the stretch it replaces) and never slower.
//! The termination value is polled before every attempt; a stopped shortcut returns the path
//! as it is then. The same path, RNG state, limits and attempts give the same result.
//!
//! Why time and not length: shortcuts taken whenever they shortened the path made the robot
//! slower. On the 300 seeded 5-box problems of `cargo bench --bench planners` (`auto`,
//! capsules, `pipeline` section), weighing by length left a median 6.13 rad path of 11.8
//! waypoints (mean) that took a median 3.45 s to run; weighing by time, 6.37 rad of 4.2
//! waypoints in 2.44 s (29 % sooner), and the shortcuts, whose refused corner cuts no longer
//! need a motion check, took a third of the planning time (records of 2026-12-23,
//! `shortcut-by-time`).
//!
//! # Cost
//! Per attempt that saves time, the probes (at most fifteen state checks), and one state check
//! and one motion check where they pass; per attempt, a pass over the path's segment lengths
//! and the rest-to-rest profiles of the three segments a shortcut would make. Each segment's
//! own duration is taken once, and again only when a shortcut changes the path. Probing
//! before the start state is measured, and the durations kept, took the planner from 201.3 M
//! to 197.1 M and then 193.7 M instructions on 30 of the seeded 5-box problems
//! (`PLANNERS_QUICK=1 cargo bench --bench planners -- pipeline`, callgrind; the same paths):
//! the probes refuse about nine in ten of the attempts that would save time.

use super::motion::{Probes, inner_probes_clear};
use super::outcome::Status;
use super::termination::Termination;
use super::validity::ValidityChecker;
use crate::robot::JointVector;
use crate::time_law::{MotionLimits, segment_duration};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Time (s) a shortcut must save to be taken: a rounding tolerance.
pub const MIN_TIME_SAVED: f64 = 1e-9;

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

/// How much sooner (s) the robot, at rest at every waypoint within `limits`, runs `path`
/// (whose segments take `durations`) when the stretch from `a` (on segment `a_segment`) to
/// `b` (on a later segment `b_segment`) is replaced by the straight motion between them:
/// negative when the stop it adds costs more than it saves.
fn time_saved(
    path: &[JointVector],
    durations: &[f64],
    (a_segment, a): (usize, &JointVector),
    (b_segment, b): (usize, &JointVector),
    limits: &MotionLimits,
) -> f64 {
    let duration = |from: &JointVector, to: &JointVector| segment_duration(from, to, limits);
    let replaced: f64 = durations[a_segment..=b_segment].iter().sum();
    let through =
        duration(&path[a_segment], a) + duration(a, b) + duration(b, &path[b_segment + 1]);
    replaced - through
}

/// The rest-to-rest duration of each segment of `path` within `limits`.
fn segment_durations(path: &[JointVector], limits: &MotionLimits) -> Vec<f64> {
    path.windows(2)
        .map(|w| segment_duration(&w[0], &w[1], limits))
        .collect()
}

/// Shortens `path` in place with up to `attempts` random shortcuts drawn from `rng`, each
/// taken when it is free and the robot runs it sooner within `limits`.
pub fn shortcut(
    path: &mut Vec<JointVector>,
    checker: &ValidityChecker,
    limits: &MotionLimits,
    rng: &mut ChaCha8Rng,
    attempts: u32,
    termination: &Termination,
) -> ShortcutRun {
    let mut cumulative: Vec<f64> = Vec::with_capacity(path.len());
    // Each segment's rest-to-rest duration, taken again only when a shortcut changes the path.
    let mut durations = segment_durations(path, limits);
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
        let saved = time_saved(path, &durations, (a_segment, &a), (b_segment, &b), limits);
        if saved <= MIN_TIME_SAVED {
            continue;
        }
        // The probes first: they refuse most shortcuts before `a` is measured.
        if !inner_probes_clear(checker, &a, &b, Probes::Sixteenths) {
            continue;
        }
        let a_state = checker.check_state(&a);
        if !a_state.is_free() || checker.check_motion(&a_state, &b).is_err() {
            continue;
        }
        let ends = [
            (a != path[a_segment]).then_some(a),
            (b != path[b_segment + 1]).then_some(b),
        ];
        path.splice(a_segment + 1..=b_segment, ends.into_iter().flatten());
        durations = segment_durations(path, limits);
    }
    ShortcutRun {
        status: Status::Reached,
        attempts: u64::from(attempts),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::LinkModel;
    use crate::robot::RobotProfile;
    use crate::scene::Scene;
    use rand::SeedableRng;

    fn envelope() -> MotionLimits {
        MotionLimits::streaming(&RobotProfile::panda().limits)
    }

    fn duration(path: &[JointVector]) -> f64 {
        let limits = envelope();
        path.windows(2)
            .map(|w| segment_duration(&w[0], &w[1], &limits))
            .sum()
    }

    fn length(path: &[JointVector]) -> f64 {
        path.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
    }

    /// An L: joint 0 by 1 rad, then joint 1 by 0.5 rad.
    fn corner() -> Vec<JointVector> {
        let start = JointVector::from([0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.7]);
        let mut bend = start;
        bend[0] += 1.0;
        let mut end = bend;
        end[1] += 0.5;
        vec![start, bend, end]
    }

    #[test]
    fn cutting_a_corner_close_to_it_adds_a_stop_and_saves_no_time() {
        let path = corner();
        let limits = envelope();
        // 1 % of each segment either side of the bend: shorter, but one stop more.
        let a = path[0] + (path[1] - path[0]) * 0.99;
        let b = path[1] + (path[2] - path[1]) * 0.01;
        assert!((b - a).norm() < (path[1] - a).norm() + (b - path[1]).norm());
        let durations = segment_durations(&path, &limits);
        assert!(time_saved(&path, &durations, (0, &a), (1, &b), &limits) < 0.0);
        // From the start to the end: one stop fewer.
        let whole = time_saved(&path, &durations, (0, &path[0]), (1, &path[2]), &limits);
        assert!(whole > 0.0);
        assert!((duration(&path) - whole - duration(&[path[0], path[2]])).abs() < 1e-12);
    }

    #[test]
    fn shortcuts_never_make_the_path_longer_or_slower() {
        let checker = ValidityChecker::new(&Scene::new(Vec::new()), LinkModel::CAPSULES);
        let limits = envelope();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut path = corner();
        path.push(path[2] + JointVector::from([-0.4, 0.3, 0.2, 0.1, 0.0, -0.2, 0.1]));
        path.push(path[3] + JointVector::from([0.2, -0.5, 0.0, 0.3, 0.2, 0.0, -0.3]));
        let (first, last) = (path[0], path[path.len() - 1]);
        let mut taken = 0;
        for _ in 0..40 {
            let before = path.clone();
            let run = shortcut(
                &mut path,
                &checker,
                &limits,
                &mut rng,
                1,
                &Termination::unbounded(),
            );
            assert_eq!(run.status, Status::Reached);
            assert!(duration(&path) <= duration(&before));
            assert!(length(&path) <= length(&before) + 1e-12);
            assert_eq!((path[0], path[path.len() - 1]), (first, last));
            taken += usize::from(path != before);
        }
        assert!(taken > 0, "some shortcut saves time");
    }

    /// One pass of many attempts takes the shortcuts that as many passes of one attempt
    /// each, from the same RNG, take: what a pass carries from one attempt to the next (the
    /// segments' lengths and durations) is that of the path as the attempts before left it.
    #[test]
    fn one_pass_decides_as_one_attempt_at_a_time_does() {
        let checker = ValidityChecker::new(&Scene::new(Vec::new()), LinkModel::CAPSULES);
        let limits = envelope();
        let mut zigzag = corner();
        for k in 0..8 {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            let step =
                JointVector::from([0.3, -0.2 * sign, 0.1, 0.15 * sign, 0.0, 0.1, 0.2 * sign]);
            zigzag.push(zigzag[zigzag.len() - 1] + step);
        }
        let unbounded = Termination::unbounded();
        for seed in 0..20 {
            let mut whole = zigzag.clone();
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            shortcut(&mut whole, &checker, &limits, &mut rng, 30, &unbounded);
            let mut stepwise = zigzag.clone();
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            for _ in 0..30 {
                shortcut(&mut stepwise, &checker, &limits, &mut rng, 1, &unbounded);
            }
            assert_eq!(whole, stepwise, "seed {seed}");
            assert!(whole.len() < zigzag.len(), "seed {seed}: no shortcut taken");
        }
    }
}
