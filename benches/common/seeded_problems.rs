//! The seeded problems the planners and request benches share: scenes of boxes around the
//! arm (sides scaled with `n^(-1/3)` so any count fills about the same volume), start and goal
//! drawn inside the joint limits until both are free and the straight joint-space motion
//! between them is blocked. The same seed always gives the same problems.

use panda_planner::core::collision::LinkModel;
use panda_planner::core::planner::PlanningProblem;
use panda_planner::core::robot::{JointVector, RobotProfile};
use panda_planner::core::scene::{BoxObstacle, Scene};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// `count` boxes around the arm, sides scaled so that any count fills about the same volume.
pub fn generated_scene(rng: &mut ChaCha8Rng, count: usize) -> Scene {
    let side = 0.2 * (5.0 / count as f64).cbrt();
    let boxes = (0..count)
        .map(|_| {
            let (radius, angle) = (
                rng.random_range(0.3..0.8f64),
                rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
            );
            let centre = [
                radius * angle.cos(),
                radius * angle.sin(),
                rng.random_range(0.0..1.0),
            ];
            let half: [f64; 3] =
                std::array::from_fn(|_| rng.random_range(0.25 * side..0.75 * side));
            BoxObstacle::from_bounds(std::array::from_fn(|i| {
                if i < 3 {
                    centre[i] - half[i]
                } else {
                    centre[i - 3] + half[i - 3]
                }
            }))
            .unwrap()
        })
        .collect();
    Scene::new(boxes)
}

/// `problems` problems with `count` boxes: start and goal free, the straight line blocked.
pub fn generated_problems(
    count: usize,
    problems: usize,
    model: LinkModel,
    seed: u64,
) -> Vec<PlanningProblem> {
    blocked_problems(problems, model, seed, |rng| generated_scene(rng, count))
}

/// `problems` problems in scenes `scene` draws: up to 100 random pairs a scene until one has
/// its start and goal free and the straight line between them blocked.
pub fn blocked_problems(
    problems: usize,
    model: LinkModel,
    seed: u64,
    mut scene: impl FnMut(&mut ChaCha8Rng) -> Scene,
) -> Vec<PlanningProblem> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let limits = RobotProfile::panda().limits;
    let mut found = Vec::with_capacity(problems);
    while found.len() < problems {
        let scene = scene(&mut rng);
        for _ in 0..100 {
            let mut sample =
                || JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]));
            let (start, goal) = (sample(), sample());
            let Ok(problem) =
                PlanningProblem::new(RobotProfile::panda(), scene.clone(), model, start, goal)
            else {
                continue;
            };
            let checker = problem.checker();
            if checker
                .check_motion(&checker.check_state(&start), &goal)
                .is_err()
            {
                found.push(problem);
                break;
            }
        }
    }
    found
}
