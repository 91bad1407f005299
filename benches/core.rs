//! `cargo bench --bench core`: the planning core's speed beside a numpy baseline measured in
//! the same run, printed as a table with ratios.
//!
//! - one potential-field iteration (forward kinematics of 10 points, Jacobian-transpose
//!   torques, attractive and repulsive forces, the motion's collision check) on map1 and on
//!   a seeded 10-box scene, against the 2 µs target;
//! - the whole map3 course-pair plan with the default parameters;
//! - one link–obstacle query per obstacle kind (the `primitive` table): the reported
//!   distance, the cheap bound the arm queries rank pairs by, and the field's closest point,
//!   on 256 seeded segments near a course box, an oriented box, a cylinder and a sphere of
//!   the same size.
//!
//! The baseline is `benches/apf_numpy.py`: the same iteration and plan in numpy, on the same
//! problems and parameters (sent on its stdin), timed the same way; its module doc says where
//! it does less work than the Rust core. It needs `python3` with numpy (`python3 -m pip
//! install numpy`); without them the Rust figures print alone and the ratios are skipped,
//! saying why. The lab report's own 1.54 s on map3 is quoted as the report's figure, not
//! divided by: it planned another pair on another machine.
//!
//! Each figure is the median over 31 batches; a batch repeats the measured call enough
//! times to last about 10 ms.

use nalgebra::Vector3;
use panda_planner::core::collision::point_obstacle::closest_point;
use panda_planner::core::collision::segment_obstacle::{segment_distance, segment_distance_bound};
use panda_planner::core::collision::{LinkModel, ObstacleShape};
use panda_planner::core::planner::apf::{ApfParams, ApfPlanner, Gain, gradient_step};
use panda_planner::core::planner::{PlanningProblem, Termination};
use panda_planner::core::robot::{
    CONTROL_POINT_COUNT, JointVector, RobotProfile, forward_kinematics,
};
use panda_planner::core::scene::{
    BoxObstacle, Cylinder, Obstacle, OrientedBox, Scene, Sphere, course_pair, pose,
};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};
use std::hint::black_box;
use std::io::Write;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const BATCHES: usize = 31;
const NUMPY_BASELINE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/apf_numpy.py");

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

/// A problem as the numpy baseline reads it.
fn problem_json(name: &str, problem: &PlanningProblem) -> Value {
    assert!(
        problem.scene().floor.is_none(),
        "the numpy baseline has no floor"
    );
    let boxes: Vec<[f64; 6]> = problem.scene().boxes().map(|b| b.bounds()).collect();
    json!({
        "name": name,
        "boxes": boxes,
        "start": problem.start().as_slice(),
        "goal": problem.goal().as_slice(),
    })
}

/// Runs `benches/apf_numpy.py` on `job`: its JSON answer, or why there is none.
fn numpy_baseline(job: &Value) -> Result<Value, String> {
    let mut child = Command::new("python3")
        .arg(NUMPY_BASELINE)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot run python3 ({e})"))?;
    child
        .stdin
        .take()
        .expect("piped stdin")
        .write_all(job.to_string().as_bytes())
        .map_err(|e| format!("cannot send the problems to {NUMPY_BASELINE} ({e})"))?;
    let output = child
        .wait_with_output()
        .map_err(|e| format!("{NUMPY_BASELINE} did not finish ({e})"))?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    if stderr.contains("No module named 'numpy'") {
        return Err("numpy is not installed: `python3 -m pip install numpy`".into());
    }
    if !output.status.success() {
        return Err(format!(
            "{NUMPY_BASELINE} failed ({}): {stderr}",
            output.status
        ));
    }
    serde_json::from_slice(&output.stdout)
        .map_err(|e| format!("{NUMPY_BASELINE} printed no JSON answer ({e})"))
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

/// The primitive table: one query per obstacle kind.
fn print_primitive_queries() {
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
    let params = ApfParams::default();
    let planner = ApfPlanner::new(params).unwrap();
    let outcome = planner.solve(&map3, 0, &Termination::unbounded());

    let iteration_map1 = iteration_seconds(&map1);
    let iteration_ten = iteration_seconds(&ten);
    let plan_map3 = median_seconds(|| {
        black_box(planner.solve(black_box(&map3), 0, &Termination::unbounded()));
    });

    let limits = &map3.robot().limits;
    let per_point =
        |gain: &Gain| -> Vec<f64> { (0..CONTROL_POINT_COUNT).map(|i| gain.at(i)).collect() };
    let job = json!({
        "params": {
            "step_size": params.step_size,
            "attractive_gain": per_point(&params.attractive_gain),
            "repulsive_gain": per_point(&params.repulsive_gain),
            "influence_distance": params.influence_distance,
            "conic_threshold": params.conic_threshold,
            "tolerance": params.tolerance,
            "max_iterations": params.max_iterations,
            "minimum_progress": params.minimum_progress,
            "walk_size": params.walk_size,
            "max_random_walks": params.max_random_walks,
        },
        "limits": { "lower": limits.lower, "upper": limits.upper },
        "iterations": [problem_json("map1", &map1), problem_json("ten", &ten)],
        "plan": problem_json("map3", &map3),
    });
    let baseline = numpy_baseline(&job);

    let us = |s: f64| s * 1e6;
    let ms = |s: f64| s * 1e3;
    // The baseline's figure for one row, and Rust's speed-up over it.
    let against = |numpy: Option<f64>, rust: f64, unit: fn(f64) -> f64, suffix: &str| match numpy {
        Some(numpy) => format!("{:.3} {suffix} | {:.0}× faster", unit(numpy), numpy / rust),
        None => "— | —".to_string(),
    };
    let numpy = baseline.as_ref().ok();
    let numpy_iteration = |name: &str| numpy.and_then(|b| b["iterations"][name].as_f64());
    println!("| measurement | median | numpy, same run | ratio | target |");
    println!("|---|---|---|---|---|");
    println!(
        "| one APF iteration, map1 (1 box) | {:.3} µs | {} | ≤ 2 µs |",
        us(iteration_map1),
        against(numpy_iteration("map1"), iteration_map1, us, "µs")
    );
    println!(
        "| one APF iteration, 10 boxes ({:.2}× map1) | {:.3} µs | {} | — |",
        iteration_ten / iteration_map1,
        us(iteration_ten),
        against(numpy_iteration("ten"), iteration_ten, us, "µs")
    );
    println!(
        "| whole map3 course plan, defaults ({}, {} iterations, {} random walks) | {:.3} ms | {} | ≤ 3.08 ms (500× under the report's 1.54 s) |",
        outcome.status.as_str(),
        outcome.diagnostics.iterations,
        outcome.diagnostics.random_walks,
        ms(plan_map3),
        against(
            numpy.and_then(|b| b["plan"]["seconds"].as_f64()),
            plan_map3,
            ms,
            "ms"
        )
    );
    match &baseline {
        Ok(b) => println!(
            "\nnumpy {}: its map3 plan ended {} after {} iterations and {} random walks.",
            b["numpy"].as_str().unwrap_or("?"),
            b["plan"]["status"].as_str().unwrap_or("?"),
            b["plan"]["iterations"],
            b["plan"]["random_walks"]
        ),
        Err(why) => println!("\nnumpy baseline skipped: {why}"),
    }
    println!(
        "The lab report says its map3 plan took 1.54 s (its own start and goal, its machine, its Python): quoted, not a measured ratio."
    );
    print_primitive_queries();
}
