//! Path post-processing: turn the planner's dense chain of small steps into a few long
//! straight joint-space segments, every one of them approved by the planner's own
//! [`ValidityChecker::check_motion`] (which steps at most 0.5 mm of arm displacement, so no
//! segment can pass through a thin obstacle such as map1's 6.35 mm plate, and which checks
//! self-collision and the floor as well as the boxes).
//!
//! # Behaviour
//! 1. Repeated configurations are dropped.
//! 2. Greedy reduction: from each kept configuration, jump to the farthest later one whose
//!    straight motion is free (found by doubling the jump, then bisecting).
//! 3. Random shortcuts, seeded: [`SHORTCUT_ATTEMPTS`] of the planners' own
//!    [`shortcut`](crate::planner::shortcut) routine, under the plan's termination value.
//! 4. A waypoint on the straight line between its neighbours is merged away when the merged
//!    motion is free.
//!
//! The same path and seed always give the same result, unless the termination value stops
//! the shortcuts early (the path is then as free, only longer).

use crate::planner::shortcut::shortcut;
use crate::planner::validity::CheckedState;
use crate::planner::{Termination, ValidityChecker};
use crate::robot::JointVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use thiserror::Error;

/// Random shortcut attempts after the greedy reduction.
pub const SHORTCUT_ATTEMPTS: u32 = 100;

/// Joint-space distance (rad) within which a waypoint counts as on its neighbours' line.
pub const COLLINEAR_TOLERANCE: f64 = 1e-9;

/// Why a path cannot be post-processed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PathError {
    #[error("the path has no configurations")]
    Empty,
    #[error("path[{index}] is in collision with {contact}")]
    StateInCollision { index: usize, contact: String },
    #[error(
        "the straight motion from path[{index}] to path[{next}] touches {contact}",
        next = index + 1
    )]
    MotionInCollision { index: usize, contact: String },
}

/// Shortens `path` into straight segments that are all free; the first and last
/// configurations are kept exactly. `seed` drives the random shortcuts, which stop early
/// when `termination` does.
pub fn simplify(
    path: &[JointVector],
    checker: &ValidityChecker,
    seed: u64,
    termination: &Termination,
) -> Result<Vec<JointVector>, PathError> {
    let mut unique: Vec<JointVector> = Vec::with_capacity(path.len());
    for q in path {
        if unique.last() != Some(q) {
            unique.push(*q);
        }
    }
    if unique.is_empty() {
        return Err(PathError::Empty);
    }
    let mut shortened = reduce_greedily(&unique, checker)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    shortcut(
        &mut shortened,
        checker,
        &mut rng,
        SHORTCUT_ATTEMPTS,
        termination,
    );
    Ok(merge_collinear(shortened, checker))
}

fn free_state(
    checker: &ValidityChecker,
    path: &[JointVector],
    index: usize,
) -> Result<CheckedState, PathError> {
    let state = checker.check_state(&path[index]);
    match state.contact() {
        Some(contact) => Err(PathError::StateInCollision {
            index,
            contact: contact.describe(checker.obstacles()).to_string(),
        }),
        None => Ok(state),
    }
}

/// Keeps the start, then repeatedly the farthest configuration reachable by a free straight
/// motion from the last one kept.
fn reduce_greedily(
    path: &[JointVector],
    checker: &ValidityChecker,
) -> Result<Vec<JointVector>, PathError> {
    let last = path.len() - 1;
    let mut kept = vec![path[0]];
    let mut anchor = 0;
    let mut anchor_state = free_state(checker, path, 0)?;
    while anchor < last {
        let reaches = |index: usize| checker.check_motion(&anchor_state, &path[index]);
        let mut reached: Option<(usize, CheckedState)> = None;
        let mut refused = None;
        let mut jump = 1;
        loop {
            let index = (anchor + jump).min(last);
            match reaches(index) {
                Ok(state) => reached = Some((index, state)),
                Err(hit) => {
                    refused = Some((index, hit));
                    break;
                }
            }
            if index == last {
                break;
            }
            jump *= 2;
        }
        let (mut good, mut good_state) = match (reached, refused) {
            (Some(found), _) => found,
            (None, Some((_, hit))) => {
                return Err(PathError::MotionInCollision {
                    index: anchor,
                    contact: hit.contact.describe(checker.obstacles()).to_string(),
                });
            }
            (None, None) => unreachable!("the first jump is always tried"),
        };
        if let Some((mut bad, _)) = refused {
            while bad - good > 1 {
                let middle = good + (bad - good) / 2;
                match reaches(middle) {
                    Ok(state) => (good, good_state) = (middle, state),
                    Err(_) => bad = middle,
                }
            }
        }
        kept.push(path[good]);
        anchor = good;
        anchor_state = good_state;
    }
    Ok(kept)
}

/// Drops waypoints that lie on the straight line between their neighbours, when the merged
/// motion checks free.
fn merge_collinear(path: Vec<JointVector>, checker: &ValidityChecker) -> Vec<JointVector> {
    let mut merged: Vec<JointVector> = Vec::with_capacity(path.len());
    for (i, q) in path.iter().enumerate() {
        if let (Some(before), Some(after)) = (merged.last(), path.get(i + 1)) {
            let detour = (q - before).norm() + (after - q).norm() - (after - before).norm();
            if detour < COLLINEAR_TOLERANCE
                && checker
                    .check_motion(&checker.check_state(before), after)
                    .is_ok()
            {
                continue;
            }
        }
        merged.push(*q);
    }
    merged
}
