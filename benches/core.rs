//! `cargo bench --bench core`: the planning core's speed, printed as a table with ratios.
//!
//! - one potential-field iteration (forward kinematics of 10 points, Jacobian-transpose
//!   torques, attractive and repulsive forces, the motion's collision check) on map1 and on
//!   a seeded 10-box scene, against the 2 µs target and the ~1000 µs a numpy version
//!   of the same loop takes on this machine;
//! - the whole map3 course-pair plan with the default parameters, against the 1.54 s the
//!   lab report measured on map3 (target: at least 500× faster);
//! - one link–obstacle query per obstacle kind (`primitive` rows): the reported distance,
//!   the cheap bound the arm queries rank pairs by, and the field's closest point, on 256
//!   seeded segments near a course box, an oriented box, a cylinder and a sphere of the same
//!   size.
//!
//! Each figure is the median over 31 batches; a batch repeats the measured call enough
//! times to last about 10 ms.

use nalgebra::Vector3;
use panda_planner::core::collision::point_obstacle::closest_point;
use panda_planner::core::collision::segment_obstacle::{segment_distance, segment_distance_bound};
use panda_planner::core::collision::{LinkModel, ObstacleShape};
use panda_planner::core::planner::apf::{ApfParams, ApfPlanner, gradient_step};
use panda_planner::core::planner::{PlanningProblem, Termination};
use panda_planner::core::robot::{JointVector, RobotProfile, forward_kinematics};
use panda_planner::core::scene::{
    BoxObstacle, Cylinder, Obstacle, OrientedBox, Scene, Sphere, course_pair, pose,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;
use std::time::{Duration, Instant};

const BATCHES: usize = 31;

/// Median seconds per call of `f`.
fn median_seconds(mut f: impl FnMut()) -> f64 {
    let started = Instant::now();
    let mut calibration = 0u64;
    while started.elapsed() < Duration::from_millis(20) {
        f();
        calibration += 1;
    }
    let per_batch = (calibration / 2).max(1);
    let mut samples: Vec<f64> = (0..BATCHES)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..per_batch {
                f();
            }
            t.elapsed().as_secs_f64() / per_batch as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[BATCHES / 2]
}

fn problem(scene: Scene, start: [f64; 7], goal: [f64; 7]) -> PlanningProblem {
    PlanningProblem::new(
        RobotProfile::panda(),
        scene,
        LinkModel::default(),
        JointVector::from(start),
        JointVector::from(goal),
    )
    .expect("benchmark problems are valid")
}

fn course(name: &str) -> PlanningProblem {
    PlanningProblem::course(course_pair(name).expect("course pair"))
        .expect("course pairs are valid")
}

/// Ten seeded boxes of 5–15 cm scattered around the arm, none touching the map3 pair.
fn ten_box_problem() -> PlanningProblem {
    let pair = course_pair("map3-demo").unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let mut boxes = Vec::new();
    while boxes.len() < 10 {
        let c = [
            rng.random_range(-0.8..0.8),
            rng.random_range(-0.8..0.8),
            rng.random_range(0.0..1.0),
        ];
        let h = rng.random_range(0.025..0.075);
        let b =
            BoxObstacle::from_bounds([c[0] - h, c[1] - h, c[2] - h, c[0] + h, c[1] + h, c[2] + h])
                .unwrap();
        let mut candidate = boxes.clone();
        candidate.push(b);
        let scene = Scene::new(candidate);
        if PlanningProblem::new(
            RobotProfile::panda(),
            scene,
            LinkModel::default(),
            JointVector::from(pair.start),
            JointVector::from(pair.goal),
        )
        .is_ok()
        {
            boxes.push(b);
        }
    }
    problem(Scene::new(boxes), pair.start, pair.goal)
}

/// Median cost of one iteration from the problem's start.
fn iteration_seconds(problem: &PlanningProblem) -> f64 {
    let params = ApfParams::default();
    let checker = problem.checker();
    let goal_points = forward_kinematics(&problem.goal()).points;
    let state = checker.check_state(&problem.start());
    median_seconds(|| {
        let next = gradient_step(
            black_box(&state),
            &goal_points,
            checker.obstacles(),
            problem.scene().floor,
            &params,
            &problem.robot().limits,
        );
        let _ = black_box(checker.check_motion(&state, &next));
    })
}

/// One obstacle of each kind, about 0.2 m across, at (0.5, 0, 0.4); the turned ones 30°
/// about z.
fn primitives() -> [(&'static str, Obstacle); 4] {
    let turned = pose(
        [0.5, 0.0, 0.4],
        [0.0, 0.0, 0.258_819_045_102_520_8, 0.965_925_826_289_068_3],
    )
    .unwrap();
    [
        (
            "course box",
            Obstacle::Box(BoxObstacle::from_bounds([0.4, -0.1, 0.3, 0.6, 0.1, 0.5]).unwrap()),
        ),
        (
            "oriented box",
            Obstacle::OrientedBox(OrientedBox::new([0.2, 0.2, 0.2], turned).unwrap()),
        ),
        (
            "cylinder",
            Obstacle::Cylinder(Cylinder::new(0.2, 0.1, turned).unwrap()),
        ),
        (
            "sphere",
            Obstacle::Sphere(Sphere::new(0.1, [0.5, 0.0, 0.4]).unwrap()),
        ),
    ]
}

/// Median seconds per query over 256 seeded segments (about link-sized, within 0.4 m).
fn primitive_query_seconds(shape: &ObstacleShape) -> [f64; 3] {
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut point = || {
        Vector3::new(
            rng.random_range(0.1..0.9),
            rng.random_range(-0.4..0.4),
            rng.random_range(0.0..0.8),
        )
    };
    let segments: Vec<(Vector3<f64>, Vector3<f64>)> =
        (0..256).map(|_| (point(), point())).collect();
    let per = |total: f64| total / segments.len() as f64;
    [
        per(median_seconds(|| {
            for (a, b) in &segments {
                black_box(segment_distance(black_box(a), b, shape));
            }
        })),
        per(median_seconds(|| {
            for (a, b) in &segments {
                black_box(segment_distance_bound(black_box(a), b, shape));
            }
        })),
        per(median_seconds(|| {
            for (a, _) in &segments {
                black_box(closest_point(black_box(a), shape));
            }
        })),
    ]
}

fn main() {
    if !std::env::args().any(|a| a == "--bench") {
        println!(
            "benchmark: run it with `cargo bench --bench {}`",
            env!("CARGO_CRATE_NAME")
        );
        return;
    }
    let map1 = course("map1-demo");
    let ten = ten_box_problem();
    let map3 = course("map3-demo");
    let planner = ApfPlanner::new(ApfParams::default()).unwrap();
    let outcome = planner.solve(&map3, 0, &Termination::unbounded());

    let iteration_map1 = iteration_seconds(&map1);
    let iteration_ten = iteration_seconds(&ten);
    let plan_map3 = median_seconds(|| {
        black_box(planner.solve(black_box(&map3), 0, &Termination::unbounded()));
    });

    let us = |s: f64| s * 1e6;
    println!("| measurement | median | target | ratio |");
    println!("|---|---|---|---|");
    println!(
        "| one APF iteration, map1 (1 box) | {:.3} µs | ≤ 2 µs | {:.0}× faster than numpy's ~1000 µs |",
        us(iteration_map1),
        1000.0 / us(iteration_map1)
    );
    println!(
        "| one APF iteration, 10 boxes | {:.3} µs | — | {:.2}× map1 |",
        us(iteration_ten),
        iteration_ten / iteration_map1
    );
    println!(
        "| whole map3 course plan, defaults ({}, {} iterations) | {:.3} ms | ≥ 500× faster than 1.54 s | {:.0}× faster |",
        outcome.status.as_str(),
        outcome.diagnostics.iterations,
        plan_map3 * 1e3,
        1.54 / plan_map3
    );
    println!();
    println!("| primitive query (per call) | reported distance | cheap bound | closest point |");
    println!("|---|---|---|---|");
    for (name, obstacle) in primitives() {
        let [distance, bound, closest] = primitive_query_seconds(&ObstacleShape::new(&obstacle));
        println!(
            "| {name} | {:.0} ns | {:.0} ns | {:.0} ns |",
            distance * 1e9,
            bound * 1e9,
            closest * 1e9
        );
    }
}
