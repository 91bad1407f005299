//! "N seeded random valid pairs on map M": start and goal configurations drawn uniformly
//! inside a robot profile's joint limits and kept only when free of contact.
//!
//! # Behaviour
//! Draws come from a ChaCha8 stream seeded by `seed`, start then goal, in pairs; a pair is
//! kept when neither configuration touches the scene's boxes, its floor or the arm itself
//! with any of the given link models (the checks a
//! [`PlanningProblem`](crate::planner::PlanningProblem) makes), so that the pair is a valid
//! problem for every model the experiment plans with. The same arguments always give the
//! same pairs.
//!
//! # Cost
//! One validity check per drawn configuration; at most `MAX_DRAWS_PER_PAIR` draws per kept
//! pair before giving up.

use crate::collision::LinkModel;
use crate::planner::ValidityChecker;
use crate::robot::{JointVector, RobotProfile};
use crate::scene::Scene;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use thiserror::Error;

/// Pairs drawn per kept pair before the scene counts as having no free pairs.
pub const MAX_DRAWS_PER_PAIR: usize = 1000;

/// The scene left too little free space to find the pairs asked for.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("found only {found} of {wanted} valid pairs in {draws} draws")]
pub struct NoValidPair {
    pub found: usize,
    pub wanted: usize,
    pub draws: usize,
}

/// `count` (start, goal) pairs for `robot` in `scene` valid with every one of `link_models`,
/// from `seed`.
pub fn random_pairs(
    robot: &RobotProfile,
    scene: &Scene,
    link_models: &[LinkModel],
    count: usize,
    seed: u64,
) -> Result<Vec<(JointVector, JointVector)>, NoValidPair> {
    let checkers: Vec<ValidityChecker> = link_models
        .iter()
        .map(|&model| ValidityChecker::new(scene, model))
        .collect();
    let limits = &robot.limits;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut draw =
        || JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]));
    let max_draws = count.saturating_mul(MAX_DRAWS_PER_PAIR);
    let mut pairs = Vec::with_capacity(count);
    let mut draws = 0;
    while pairs.len() < count {
        if draws == max_draws {
            return Err(NoValidPair {
                found: pairs.len(),
                wanted: count,
                draws,
            });
        }
        draws += 1;
        let (start, goal) = (draw(), draw());
        let free = |q: &JointVector| {
            checkers
                .iter()
                .all(|checker| checker.check_state(q).contact().is_none())
        };
        if free(&start) && free(&goal) {
            pairs.push((start, goal));
        }
    }
    Ok(pairs)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::PlanningProblem;
    use crate::scene::builtin_map;

    #[test]
    fn pairs_are_valid_problems_and_follow_the_seed() {
        let robot = RobotProfile::panda();
        let scene = builtin_map("map1").unwrap().scene();
        let pairs = random_pairs(&robot, &scene, &[LinkModel::CAPSULES], 5, 3).unwrap();
        assert_eq!(pairs.len(), 5);
        for (start, goal) in &pairs {
            PlanningProblem::new(
                robot.clone(),
                scene.clone(),
                LinkModel::CAPSULES,
                *start,
                *goal,
            )
            .unwrap();
        }
        assert_eq!(
            pairs,
            random_pairs(&robot, &scene, &[LinkModel::CAPSULES], 5, 3).unwrap()
        );
        assert_ne!(
            pairs,
            random_pairs(&robot, &scene, &[LinkModel::CAPSULES], 5, 4).unwrap()
        );
    }

    #[test]
    fn a_scene_without_free_space_gives_up_and_says_how_far_it_got() {
        let robot = RobotProfile::panda();
        let everywhere =
            crate::scene::BoxObstacle::from_bounds([-2.0, -2.0, -2.0, 2.0, 2.0, 2.0]).unwrap();
        let scene = Scene::new(vec![everywhere]);
        let error = random_pairs(&robot, &scene, &[LinkModel::CAPSULES], 2, 0).unwrap_err();
        assert_eq!(
            error,
            NoValidPair {
                found: 0,
                wanted: 2,
                draws: 2 * MAX_DRAWS_PER_PAIR
            }
        );
    }
}
