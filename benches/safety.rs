//! Figures for the safety checks, printed (not asserted):
//!
//! 1. How often Franka's self-collision model refuses a uniformly random configuration
//!    inside the Panda's limits, with and without the 0.03 m margin, the smallest
//!    self-clearance of the course pairs, and what one self-collision query costs (median
//!    of batches).
//! 2. What the final dense check adds to a plan: on the map3 course pair, with the default
//!    planner (`auto`, capsules) and with `apf` (segments), the median time of
//!    `final_check` over the trajectory's 1 ms samples, per sample, and against the whole
//!    the pipeline (planning, shortcutting, timing, sampling and the check) it is part of.
//!
//! Run: `cargo bench --bench safety`. Without `--bench` (as `cargo test --all-targets` runs
//! it) it measures a little once, as a smoke test.

use panda_planner::api::{RequestLimits, parse_plan_request, plan_job};
use panda_planner::core::collision::self_capsules::SELF_COLLISION_MARGIN;
use panda_planner::core::collision::self_clearance;
use panda_planner::core::pipeline;
use panda_planner::core::planner::Termination;
use panda_planner::core::robot::{JointVector, RobotProfile};
use panda_planner::core::scene::COURSE_PAIRS;
use panda_planner::core::trajectory::{TimedPath, final_check};
use rand::{RngExt, SeedableRng};
use serde_json::json;
use std::time::{Duration, Instant};

fn median<T>(runs: usize, mut f: impl FnMut() -> T) -> Duration {
    let mut samples: Vec<Duration> = (0..runs)
        .map(|_| {
            let started = Instant::now();
            std::hint::black_box(f());
            started.elapsed()
        })
        .collect();
    samples.sort();
    samples[samples.len() / 2]
}

/// The share of random configurations in self-collision, and one query's median cost.
fn self_collision_figures(configurations: usize) {
    let limits = RobotProfile::panda().limits;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let qs: Vec<JointVector> = (0..configurations)
        .map(|_| JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j])))
        .collect();
    let share = |margin: f64| {
        let hits = qs
            .iter()
            .filter(|q| self_clearance(q, margin).distance <= 0.0)
            .count();
        100.0 * hits as f64 / qs.len() as f64
    };
    println!(
        "uniform random configurations inside the Panda's limits in self-collision: {:.2} % with the {SELF_COLLISION_MARGIN} m margin, {:.2} % without ({configurations} configurations)",
        share(SELF_COLLISION_MARGIN),
        share(0.0)
    );
    let (clearance, pair) = COURSE_PAIRS
        .iter()
        .flat_map(|pair| {
            [
                (pair.start, pair.name, "start"),
                (pair.goal, pair.name, "goal"),
            ]
        })
        .map(|(q, name, end)| {
            let c = self_clearance(&JointVector::from(q), SELF_COLLISION_MARGIN);
            (c, format!("{name} {end}"))
        })
        .min_by(|a, b| a.0.distance.total_cmp(&b.0.distance))
        .expect("there are course pairs");
    let (first, second) = clearance.names();
    println!(
        "smallest self-clearance over the course pairs' starts and goals: {:.4} m ({first} against {second}, {pair})",
        clearance.distance
    );
    let batch = qs.len().min(1000);
    let per_query = median(31, || {
        qs[..batch]
            .iter()
            .map(|q| self_clearance(q, SELF_COLLISION_MARGIN).distance)
            .sum::<f64>()
    });
    println!(
        "one self-collision query: median {:.3} µs (batches of {batch})\n",
        per_query.as_secs_f64() * 1e6 / batch as f64
    );
}

fn main() {
    let measure = std::env::args().any(|a| a == "--bench");
    let runs = if measure { 41 } else { 1 };
    self_collision_figures(if measure { 100_000 } else { 100 });
    println!("| map3 course pair | samples | final check | per sample | pipeline | check share |");
    println!("|---|---|---|---|---|---|");
    for planner in ["auto", "apf"] {
        let body = json!({"map": "map3", "start": [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707],
                          "goal": [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707], "planner": planner});
        let request = parse_plan_request(body.to_string().as_bytes()).unwrap();
        let job = plan_job(request, &RequestLimits::default()).unwrap();
        let outcome = job
            .planner
            .solve(&job.problem, job.seed, &Termination::unbounded());
        let checker = job.problem.checker();
        let limits = &job.problem.robot().limits;
        let timed = TimedPath::new(
            &outcome.path,
            checker,
            limits,
            &job.trajectory,
            job.seed,
            &Termination::unbounded(),
        )
        .expect("the map3 course pair is timed");
        let check = final_check(&timed.trajectory, checker, limits);
        assert!(check.passed(), "{:?}", check.failure);
        let check_time = median(runs, || final_check(&timed.trajectory, checker, limits));
        let plan_time = median(runs, || {
            pipeline::run(&job, &Termination::unbounded(), 1000)
        });
        println!(
            "| {planner} | {} | {:.3} ms | {:.2} µs | {:.3} ms | {:.1} % |",
            check.samples,
            check_time.as_secs_f64() * 1e3,
            check_time.as_secs_f64() * 1e6 / check.samples as f64,
            plan_time.as_secs_f64() * 1e3,
            100.0 * check_time.as_secs_f64() / plan_time.as_secs_f64()
        );
    }
}
