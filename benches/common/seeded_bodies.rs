//! The seeded 5-box problems of `seeded_problems.rs` as `POST /v1/plan` bodies, the ones the
//! request and service benches post: the boxes inline, `auto` with `"link_model":
//! "capsules"` asked for explicitly (the targets are for the capsules, and the meshes
//! are the default where they are installed), the default answer, problem `k` planned with
//! seed `k`. The same count always gives the same bodies.

use crate::seeded_problems::generated_problems;
use panda_planner::core::collision::LinkModel;

/// Seed of the problem generator, as the planners bench draws them.
const PROBLEM_SEED: u64 = 5;

/// The first `count` seeded 5-box problems as plan request bodies, one JSON document each.
pub fn seeded_plan_bodies(count: usize) -> Vec<String> {
    generated_problems(5, count, LinkModel::CAPSULES, PROBLEM_SEED)
        .iter()
        .enumerate()
        .map(|(seed, problem)| {
            let boxes: Vec<[f64; 6]> = problem.scene().boxes().map(|b| b.bounds()).collect();
            serde_json::json!({
                "map": {"boxes": boxes},
                "start": problem.start().as_slice(),
                "goal": problem.goal().as_slice(),
                "seed": seed,
                "link_model": "capsules",
            })
            .to_string()
        })
        .collect()
}
