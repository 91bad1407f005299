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
//! motion check measures the end exactly in any case. Those motions, a path's long jumps,
//! are probed at the sixteenths too ([`Probes::Sixteenths`]): the eight more probes refuse
//! blocked jumps the eighths let through, whose motion checks graze for dozens of steps
//! before they reach the contact.
//!
//! # Cost
//! At most eight state checks before the motion check (which measure the box clearance
//! exactly only where their bounds prove nothing), seven of them without the self-collision
//! query; none for short motions. Eight is what measured cheapest for the planners' own
//! motions on the generated 5-box problems of `benches/planners.rs` (instruction counts under
//! callgrind: 4 probes +6 %, 2 probes +26 %, 16 probes +14 %). Leaving self-collision to the
//! motion check inside the motion took a median 2.79–2.85 ms per plan against 3.08–3.35 ms
//! with it (30 of those problems, `PLANNERS_QUICK=1 cargo bench --bench planners -- shortcuts
//! pipeline`, two runs each, alternated): 31,000 self-collision queries instead of 42,000, for
//! 9 % more motion steps.
//!
//! The shortening's jumps take at most fifteen probes. On 30 of those problems (`auto`,
//! capsules, the `pipeline` section with `PLANNERS_QUICK=1`), 54 of the random shortcuts'
//! jumps passed the eighths; 24 of them were blocked and took 1,087 motion steps to find it,
//! and the sixteenths refuse 14 of those. The planner's instructions per plan (callgrind,
//! each call of `RrtConnect::solve` counted on its own; the same paths) went from a median
//! 3.82 M (upper quartile 5.61 M, mean 4.60 M) to 3.19 M (5.63 M, 4.49 M) with the sixteenths
//! in the random shortcuts, and to 3.23 M (5.10 M, 4.47 M) in the greedy reduction too;
//! thirty-seconds in the random shortcuts measured 3.27 M (5.63 M, 4.49 M).

use super::validity::{CheckedState, ValidityChecker};
use crate::robot::JointVector;

/// Fractions of the motion probed inside it, in bisection order: the eighths, then the
/// sixteenths.
const INNER_PROBES: [f64; 15] = [
    0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875, 0.0625, 0.5625, 0.3125, 0.8125, 0.1875, 0.6875,
    0.4375, 0.9375,
];

/// How densely the inside of a motion is probed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Probes {
    /// The seven eighths inside: for motions of a planner's step, and its jumps to the goal.
    Eighths,
    /// The eighths, then the eight sixteenths between them: for the long motions of a path's
    /// shortening, whose motion checks cost several times a short one's when they graze.
    Sixteenths,
}

impl Probes {
    /// The fractions of the motion probed, in the order they are checked.
    fn fractions(self) -> &'static [f64] {
        match self {
            Probes::Eighths => &INNER_PROBES[..7],
            Probes::Sixteenths => &INNER_PROBES,
        }
    }
}

/// The checked state at `to` when the straight motion from `from` is free, `None` when a
/// probe or the motion check finds contact.
pub fn probed_motion(
    checker: &ValidityChecker,
    from: &CheckedState,
    to: &JointVector,
) -> Option<CheckedState> {
    motion_after_probes(checker, from, to, || probes_clear(checker, &from.q, to))
}

/// [`probed_motion`] to a `to` known free, such as a row or a point of a checked path: only
/// the probes inside the motion, at the sixteenths. The motion check measures `to` exactly
/// whichever way, and a probe only refuses a motion the motion check would refuse, so this
/// decides as [`probed_motion`] does.
pub fn probed_motion_to_free(
    checker: &ValidityChecker,
    from: &CheckedState,
    to: &JointVector,
) -> Option<CheckedState> {
    motion_after_probes(checker, from, to, || {
        inner_probes_clear(checker, &from.q, to, Probes::Sixteenths)
    })
}

/// The motion check from `from` to `to` after `probes`, which are skipped for a motion
/// short enough that its first advancement step clears it.
fn motion_after_probes(
    checker: &ValidityChecker,
    from: &CheckedState,
    to: &JointVector,
    probes: impl FnOnce() -> bool,
) -> Option<CheckedState> {
    if checker.sweep(&(to - from.q)) > from.distance() && !probes() {
        return None;
    }
    checker.check_motion(from, to).ok()
}

/// Whether the probes of the straight motion from `from` to `to` find no contact: `to`
/// whole, then the points inside against the boxes and the floor. A motion they refuse
/// touches something, so the motion check refuses it too; one they pass may still be
/// refused by it.
pub fn probes_clear(checker: &ValidityChecker, from: &JointVector, to: &JointVector) -> bool {
    checker.is_free(to) && inner_probes_clear(checker, from, to, Probes::Eighths)
}

/// Whether the probes inside the straight motion from `from` to `to` find the boxes and the
/// floor clear: [`probes_clear`] without `to`, for a `to` known free.
pub fn inner_probes_clear(
    checker: &ValidityChecker,
    from: &JointVector,
    to: &JointVector,
    probes: Probes,
) -> bool {
    let delta = to - from;
    probes
        .fractions()
        .iter()
        .all(|&t| checker.is_clear_of_scene(&(from + delta * t)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::LinkModel;
    use crate::robot::{CONTROL_POINT_COUNT, forward_kinematics};
    use crate::scene::{BoxObstacle, Scene};
    use nalgebra::Vector3;

    /// Franka's ready pose turned by `base` about joint 1.
    fn turned(base: f64) -> JointVector {
        JointVector::from([base, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    }

    /// A 2 cm cube around the hand of the ready pose turned to -1.2 rad: the swing from -1.4
    /// to 1.8 rad meets it at its first sixteenth, 0.2 rad from the start and from the first
    /// eighth.
    fn checker_with_a_cube_at_the_first_sixteenth() -> ValidityChecker {
        let hand = forward_kinematics(&turned(-1.2)).points[CONTROL_POINT_COUNT - 1];
        let half = Vector3::repeat(0.01);
        let scene = Scene::new(vec![BoxObstacle {
            min: hand - half,
            max: hand + half,
        }]);
        ValidityChecker::new(&scene, LinkModel::CAPSULES)
    }

    /// A jump blocked between the eighths is refused by the sixteenths before any motion
    /// check, and the motion check agrees that it is blocked.
    #[test]
    fn the_sixteenths_refuse_a_jump_blocked_between_the_eighths() {
        let checker = checker_with_a_cube_at_the_first_sixteenth();
        let (from, to) = (turned(-1.4), turned(1.8));
        let start = checker.check_state(&from);
        assert!(start.is_free() && checker.is_free(&to));
        assert!(inner_probes_clear(&checker, &from, &to, Probes::Eighths));
        assert!(!inner_probes_clear(
            &checker,
            &from,
            &to,
            Probes::Sixteenths
        ));
        assert!(checker.check_motion(&start, &to).is_err());
        assert!(probed_motion_to_free(&checker, &start, &to).is_none());
    }

    /// The probes only ever refuse what the motion check refuses: for swings that end before,
    /// inside and past the cube, both probed motions decide as the motion check alone does.
    #[test]
    fn the_probed_motions_decide_as_the_motion_check_does() {
        let checker = checker_with_a_cube_at_the_first_sixteenth();
        let start = checker.check_state(&turned(-1.4));
        let (mut free, mut blocked) = (0, 0);
        for step in 0..=40 {
            let to = turned(-1.4 + 0.08 * f64::from(step));
            if !checker.is_free(&to) {
                continue;
            }
            let checked = checker.check_motion(&start, &to).is_ok();
            assert_eq!(
                probed_motion(&checker, &start, &to).is_some(),
                checked,
                "{to:?}"
            );
            assert_eq!(
                probed_motion_to_free(&checker, &start, &to).is_some(),
                checked
            );
            if checked { free += 1 } else { blocked += 1 }
        }
        assert!(free > 0 && blocked > 0, "{free} free, {blocked} blocked");
    }
}
