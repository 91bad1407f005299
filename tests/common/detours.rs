//! Detours around map1's plate: seeded start/via/goal triples whose direct motion is blocked
//! but whose two legs are free, as dense paths of 0.02 rad steps. Shared by the trajectory
//! tests and `benches/trajectory.rs` (which includes this file by path).

use panda_planner::core::collision::LinkModel;
use panda_planner::core::planner::PlanningProblem;
use panda_planner::core::robot::{JointVector, RobotProfile};
use panda_planner::core::scene::builtin_map;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The first `count` detours found from seed 42, each with its problem.
pub fn map1_detours(count: usize) -> Vec<(PlanningProblem, Vec<JointVector>)> {
    let limits = RobotProfile::panda().limits;
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let mut found = Vec::new();
    for _ in 0..1_000_000 {
        if found.len() == count {
            break;
        }
        let [start, via, goal] = [(); 3].map(|_| {
            JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]))
        });
        let scene = builtin_map("map1").unwrap().scene();
        let Ok(problem) = PlanningProblem::new(
            RobotProfile::panda(),
            scene,
            LinkModel::default(),
            start,
            goal,
        ) else {
            continue;
        };
        let checker = problem.checker();
        let (s, v) = (checker.check_state(&start), checker.check_state(&via));
        if !v.is_free()
            || checker.check_motion(&s, &goal).is_ok()
            || checker.check_motion(&s, &via).is_err()
            || checker.check_motion(&v, &goal).is_err()
        {
            continue;
        }
        let mut path = vec![start];
        for (from, to) in [(start, via), (via, goal)] {
            let steps = ((to - from).norm() / 0.02).ceil() as usize;
            path.extend((1..=steps).map(|k| from + (to - from) * (k as f64 / steps as f64)));
        }
        found.push((problem, path));
    }
    assert_eq!(found.len(), count, "not enough detours found");
    found
}
