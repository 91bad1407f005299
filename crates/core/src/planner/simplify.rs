//! Path post-processing, done once for every path: turn a planner's chain of configurations
//! (RRT-Connect's tree branch, or the potential field's dense chain of small steps) into a
//! few long straight joint-space segments, every one of them approved by the planner's own
//! [`ValidityChecker::check_motion`] (under which no link reaches a box or the floor anywhere
//! along a segment, so none can pass through a thin obstacle such as map1's 6.35 mm plate,
//! and which checks self-collision as well). RRT-Connect runs it as its shortcut
//! stage; the pipeline runs it on any reached path that no planner shortened (the field's).
//!
//! # Behaviour
//! 1. Repeated configurations are dropped.
//! 2. Greedy reduction: from each kept configuration, jump to the farthest later one whose
//!    straight motion is free, trying the rows from the last one back through
//!    [`probed_motion_to_free`], whose probes refuse most blocked jumps cheaply, so the free jump
//!    found is usually the only motion from there checked whole. The next row alone
//!    is motion-checked only where no jump past it is free: a planner's path, every row of
//!    which its checker already approved, is not checked twice where the reduction passes
//!    over it. So a blocked row is reported (by its index and what it touches) where the
//!    reduction would have to take it; one a free jump passes over is left out.
//! 3. Random shortcuts: `attempts` of the planners' own [`shortcut`] routine, drawn from the
//!    caller's seeded RNG, under the plan's termination value, each taken when the robot
//!    runs it sooner at the full streaming envelope ([`MotionLimits::streaming`], whatever
//!    scaling the trajectory is then timed with, so that scaling retimes the same path).
//! 4. A waypoint on the straight line between its neighbours is merged away when the merged
//!    motion is free.
//!
//! The same path, RNG state and attempts always give the same result, unless the
//! termination value stops the shortcuts early (the path is then as free, only longer).
//!
//! Why once: RRT-Connect used to run 10 random shortcuts on its raw branch and the pipeline
//! then this whole pass with 100 more: a second round of motion checks on every plan. Now
//! each path gets one pass, RRT-Connect's or, for the field's paths, the pipeline's.
//!
//! # Cost
//! The greedy reduction's probes, at most one set of fifteen state checks per row past each
//! kept waypoint, and about one motion check per kept waypoint. It used to double the jump
//! and then bisect, which checked whole every free jump on the way (on 30 seeded 5-box
//! problems, `PLANNERS_QUICK=1 cargo bench --bench planners -- pipeline`: 5.5 free jumps a
//! path for 2.7 segments kept), and stopped at a blocked jump even where a farther one was
//! free; from the last row back, the median plan of those problems takes 3.85 M instead of
//! 4.30 M instructions (callgrind, one count per plan), and the median path before the
//! random shortcuts is 6.78 instead of 6.98 rad with three waypoints instead of four. Then
//! per random attempt that would save time its probes and, where they pass, one state check
//! and one motion check (see [`shortcut`]), then one motion check per waypoint merged.

use super::Termination;
use super::motion::probed_motion_to_free;
use super::shortcut::{ShortcutRun, shortcut};
use super::validity::{CheckedState, ValidityChecker};
use crate::robot::JointVector;
use crate::time_law::MotionLimits;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use thiserror::Error;

/// Random shortcut attempts after the greedy reduction, for a path no planner shortened.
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

/// A shortened path and how its random shortcuts ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Simplified {
    pub path: Vec<JointVector>,
    pub shortcuts: ShortcutRun,
}

/// Shortens `path` into straight segments that are all free; the first and last
/// configurations are kept exactly. `rng` drives the `attempts` random shortcuts, which stop
/// early when `termination` does; `limits` is the envelope the shortcuts weigh time by.
pub fn simplify(
    path: &[JointVector],
    checker: &ValidityChecker,
    limits: &MotionLimits,
    rng: &mut ChaCha8Rng,
    attempts: u32,
    termination: &Termination,
) -> Result<Simplified, PathError> {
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
    let shortcuts = shortcut(&mut shortened, checker, limits, rng, attempts, termination);
    Ok(Simplified {
        path: merge_collinear(shortened, checker),
        shortcuts,
    })
}

/// Shortens a path no planner shortened: [`simplify`] with [`SHORTCUT_ATTEMPTS`] random
/// shortcuts drawn from an RNG seeded with `seed`, the one shortening the trajectory stage
/// gives such a path ([`TimedPath::new`](crate::trajectory::TimedPath::new) and the
/// pipeline both run it).
pub fn simplify_seeded(
    path: &[JointVector],
    checker: &ValidityChecker,
    limits: &MotionLimits,
    seed: u64,
    termination: &Termination,
) -> Result<Vec<JointVector>, PathError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let attempts = SHORTCUT_ATTEMPTS;
    Ok(simplify(path, checker, limits, &mut rng, attempts, termination)?.path)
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
        // The farthest rows first: their probes refuse most blocked jumps before any motion
        // is checked whole, so a free jump is usually the only motion checked from here.
        let reached = (anchor + 2..=last).rev().find_map(|index| {
            Some((
                index,
                probed_motion_to_free(checker, &anchor_state, &path[index])?,
            ))
        });
        let (good, good_state) = match reached {
            Some(reached) => reached,
            None => {
                let next = checker
                    .check_motion(&anchor_state, &path[anchor + 1])
                    .map_err(|hit| PathError::MotionInCollision {
                        index: anchor,
                        contact: hit.contact.describe(checker.obstacles()).to_string(),
                    })?;
                (anchor + 1, next)
            }
        };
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::LinkModel;
    use crate::robot::{CONTROL_POINT_COUNT, RobotProfile, forward_kinematics};
    use crate::scene::{BoxObstacle, Scene};
    use nalgebra::Vector3;

    /// Franka's ready pose turned by `base` about joint 1.
    fn turned(base: f64) -> JointVector {
        JointVector::from([base, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    }

    /// A 6 cm cube around the end effector of the ready pose turned by 0.5 rad.
    fn checker_with_a_box_in_the_swing() -> ValidityChecker {
        let hand = forward_kinematics(&turned(0.5)).points[CONTROL_POINT_COUNT - 1];
        let half = Vector3::repeat(0.03);
        let scene = Scene::new(vec![BoxObstacle {
            min: hand - half,
            max: hand + half,
        }]);
        ValidityChecker::new(&scene, LinkModel::CAPSULES)
    }

    fn simplified(
        path: &[JointVector],
        checker: &ValidityChecker,
    ) -> Result<Simplified, PathError> {
        let limits = MotionLimits::streaming(&RobotProfile::panda().limits);
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        simplify(
            path,
            checker,
            &limits,
            &mut rng,
            10,
            &Termination::unbounded(),
        )
    }

    /// A row through the box that no jump can pass over is reported by its index and what it
    /// touches, as is a start in the box.
    #[test]
    fn a_blocked_row_and_a_waypoint_in_collision_are_reported_by_index() {
        let checker = checker_with_a_box_in_the_swing();
        let through = [turned(0.0), turned(0.2), turned(1.0)];
        match simplified(&through, &checker) {
            Err(PathError::MotionInCollision { index, contact }) => {
                assert_eq!(index, 1);
                assert!(contact.starts_with("box 0"), "{contact}");
            }
            other => panic!("{other:?}"),
        }
        // The goal in the box: the row into it is the one reported.
        let inside = [turned(0.0), turned(0.2), turned(0.5)];
        match simplified(&inside, &checker) {
            Err(PathError::MotionInCollision { index, .. }) => assert_eq!(index, 1),
            other => panic!("{other:?}"),
        }
        // The start in the box: the state itself.
        let starting_inside = [turned(0.5), turned(1.0)];
        match simplified(&starting_inside, &checker) {
            Err(PathError::StateInCollision { index, .. }) => assert_eq!(index, 0),
            other => panic!("{other:?}"),
        }
    }

    /// The reduction keeps the farthest row a free jump reaches even where a nearer jump is
    /// blocked: the straight swing to the third row passes through the box, the one to the
    /// fourth (with the shoulder raised on the way) passes over it.
    #[test]
    fn the_greedy_reduction_reaches_past_a_blocked_jump_to_a_farther_free_one() {
        let checker = checker_with_a_box_in_the_swing();
        let raise = |mut q: JointVector| {
            q[1] -= 0.9;
            q
        };
        let path = [
            turned(0.0),
            raise(turned(0.0)),
            turned(1.0),
            raise(turned(1.0)),
        ];
        let start = checker.check_state(&path[0]);
        for row in path.windows(2) {
            let from = checker.check_state(&row[0]);
            assert!(checker.check_motion(&from, &row[1]).is_ok());
        }
        assert!(checker.check_motion(&start, &path[2]).is_err());
        assert!(checker.check_motion(&start, &path[3]).is_ok());
        let reduced = reduce_greedily(&path, &checker).expect("the path is free");
        assert_eq!(reduced, vec![path[0], path[3]]);
    }

    /// A free path around the box keeps its ends, and every row of the result checks free.
    #[test]
    fn a_free_path_is_shortened_into_free_rows_with_its_ends_kept() {
        let checker = checker_with_a_box_in_the_swing();
        let mut raised = turned(0.5);
        raised[1] -= 0.6;
        let path: Vec<JointVector> = (0..=10)
            .map(|k| {
                let s = f64::from(k) / 10.0;
                let bend = if s < 0.5 { s * 2.0 } else { (1.0 - s) * 2.0 };
                turned(s) + (raised - turned(0.5)) * bend
            })
            .collect();
        let result = simplified(&path, &checker).expect("the path is free").path;
        assert_eq!(result[0], path[0]);
        assert_eq!(result[result.len() - 1], path[path.len() - 1]);
        assert!(result.len() < path.len());
        for row in result.windows(2) {
            let from = checker.check_state(&row[0]);
            assert!(checker.check_motion(&from, &row[1]).is_ok());
        }
    }
}
