//! A motion check that first probes a few configurations along the motion, so that a motion
//! blocked in the middle is refused by a handful of state checks instead of advancing up to
//! the obstacle.
//!
//! # Behaviour
//! The end configuration, then the midpoint, the quarter points and the eighth points (in
//! bisection order) are checked; any of them in contact refuses the motion. The end is
//! checked whole ([`ValidityChecker::is_free`]); the points inside against the boxes and the
//! floor only ([`ValidityChecker::is_clear_of_scene`]): a motion whose ends are free of
//! self-collision is seldom self-blocked between them, and the motion check that follows
//! finds it if it is. A motion that passes the probes is decided by
//! [`ValidityChecker::check_motion`], so an accepted motion is exactly what the checker
//! accepts, at its resolution. A motion short enough to be
//! cleared by the first advancement step skips the probes. The probes alone
//! ([`probes_clear`]) need no state at the motion's start, so a caller that would have to
//! measure it first (the random shortcuts) can probe before it does. Where the end is known
//! free, a row or a point of a checked path as in the greedy reduction and the shortcuts,
//! only the probes inside are taken ([`probed_motion_to_free`], [`inner_probes_clear`]): the
//! motion check measures the end exactly in any case.
//!
//! # Cost
//! At most eight state checks before the motion check (which measure the box clearance
//! exactly only where their bounds prove nothing), seven of them without the self-collision
//! query; none for short motions. Eight is what measured cheapest on the generated 5-box
//! problems of `benches/planners.rs` (instruction counts under callgrind: 4 probes +6 %, 2
//! probes +26 %, 16 probes +14 %). Leaving self-collision to the motion check inside the
//! motion took a median 2.79–2.85 ms per plan against 3.08–3.35 ms with it (30 of those
//! problems, `PLANNERS_QUICK=1 cargo bench --bench planners -- shortcuts pipeline`, two runs
//! each, alternated): 31,000 self-collision queries instead of 42,000, for 9 % more motion
//! steps.

use super::validity::{CheckedState, ValidityChecker};
use crate::robot::JointVector;

/// Fractions of the motion probed after its end, in bisection order.
const INNER_PROBES: [f64; 7] = [0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875];

/// The checked state at `to` when the straight motion from `from` is free, `None` when a
/// probe or the motion check finds contact.
pub fn probed_motion(
    checker: &ValidityChecker,
    from: &CheckedState,
    to: &JointVector,
) -> Option<CheckedState> {
    if checker.sweep(&(to - from.q)) > from.distance() && !probes_clear(checker, &from.q, to) {
        return None;
    }
    checker.check_motion(from, to).ok()
}

/// [`probed_motion`] to a `to` known free, such as a row or a point of a checked path: only
/// the probes inside the motion. The motion check measures `to` exactly whichever way, so
/// this decides as [`probed_motion`] does; it only skips a probe that would pass.
pub fn probed_motion_to_free(
    checker: &ValidityChecker,
    from: &CheckedState,
    to: &JointVector,
) -> Option<CheckedState> {
    if checker.sweep(&(to - from.q)) > from.distance() && !inner_probes_clear(checker, &from.q, to)
    {
        return None;
    }
    checker.check_motion(from, to).ok()
}

/// Whether the probes of the straight motion from `from` to `to` find no contact: `to`
/// whole, then the points inside against the boxes and the floor. A motion they refuse
/// touches something, so the motion check refuses it too; one they pass may still be
/// refused by it.
pub fn probes_clear(checker: &ValidityChecker, from: &JointVector, to: &JointVector) -> bool {
    checker.is_free(to) && inner_probes_clear(checker, from, to)
}

/// Whether the probes inside the straight motion from `from` to `to` find the boxes and the
/// floor clear: [`probes_clear`] without `to`, for a `to` known free.
pub fn inner_probes_clear(checker: &ValidityChecker, from: &JointVector, to: &JointVector) -> bool {
    let delta = to - from;
    INNER_PROBES
        .iter()
        .all(|&t| checker.is_clear_of_scene(&(from + delta * t)))
}
