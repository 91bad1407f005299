//! A motion check that first probes a few configurations along the motion, so that a motion
//! blocked in the middle is refused by a handful of state checks instead of advancing up to
//! the obstacle.
//!
//! # Behaviour
//! The end configuration, then the midpoint, the quarter points and the eighth points (in
//! bisection order) are checked; any of them in contact refuses the motion. A motion that
//! passes the probes is decided by [`ValidityChecker::check_motion`], so an accepted motion
//! is exactly what the checker accepts, at its resolution. A motion short enough to be
//! cleared by the first advancement step skips the probes.
//!
//! # Cost
//! At most eight state checks before the motion check ([`ValidityChecker::is_free`], which
//! measures the box clearance exactly only where its bounds prove nothing); none for short
//! motions. Eight is what
//! measured cheapest on the generated 5-box problems of `benches/planners.rs` (instruction
//! counts under callgrind: 4 probes +6 %, 2 probes +26 %, 16 probes +14 %).

use super::validity::{CheckedState, ValidityChecker};
use crate::robot::JointVector;

/// Fractions of the motion probed, in bisection order.
const PROBES: [f64; 8] = [1.0, 0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875];

/// The checked state at `to` when the straight motion from `from` is free, `None` when a
/// probe or the motion check finds contact.
pub fn probed_motion(
    checker: &ValidityChecker,
    from: &CheckedState,
    to: &JointVector,
) -> Option<CheckedState> {
    let delta = to - from.q;
    if checker.sweep(&delta) > from.distance() {
        for t in PROBES {
            if !checker.is_free(&(from.q + delta * t)) {
                return None;
            }
        }
    }
    checker.check_motion(from, to).ok()
}
