//! `cargo bench --bench planners`: the three planners on the course pairs and on generated
//! scenes of 5 to 1000 boxes, and the cost of one clearance query with and without the broad
//! phase. Prints markdown tables; every scene, problem and plan is seeded, so reruns plan
//! the same problems (only the times vary with the machine).
//!
//! Generated problems: boxes with centres in a shell 0.3–0.8 m from the base axis and
//! 0–1 m high, sides scaled with `n^(-1/3)` so every scene fills about the same volume; start
//! and goal drawn inside the joint limits until both are free and the straight joint-space
//! motion between them is blocked. Times are wall-clock around `Planner::new` + `solve`
//! (checker and broad-phase construction included), each plan under a 2 s deadline.
//!
//! Lab scenes: the same kind of problems among 5 oriented boxes (turned at random) and among
//! 5 cylinders; and MotionBenchMaker-style table, shelf and cage scenes (`core` `lab`), one
//! problem a scene, whose start and goal are pick poses ([`PickPoses`]: hand within 5 cm of
//! an obstacle, free for the robot's collision meshes). Those meshes are read from
//! `web/dist/robot` (`scripts/dashboard-assets.sh` installs them); without them the bench
//! says so and skips the table, shelf and cage rows. A pick pose the capsule model refuses
//! makes the problem not accepted: rows count solved over accepted problems, and the label
//! says how many of the drawn problems were accepted.
//!
//! Meshes rows: the 5-box generated problems and the table, shelf and cage problems again
//! with the `meshes` link model (the robot's collision meshes as exact solids), which
//! accepts every pick pose; skipped like the lab rows without the meshes.
//!
//! Below a table, the plans of its `rrt_connect` and `auto` rows (and of the pipeline's) that
//! did not reach are named by row, problem index, seed, status and time: the problems are
//! seeded, so a miss (say a deadline missed on a slow host) can be drawn and planned again.
//!
//! `PLANNERS_QUICK=1` runs a tenth of the problems. Arguments after `--` pick sections by
//! key (`course`, `generated`, `pipeline`, `checks`, `shortcuts`, `lab`, `meshes`, `query`): `cargo bench --bench planners -- lab`. Run without `--bench` (as
//! `cargo test --all-targets` does), it only smoke-tests itself on a handful of problems.

#[path = "common/seeded_problems.rs"]
mod seeded_problems;

use nalgebra::{Translation3, UnitQuaternion, Vector3};
use panda_planner::core::collision::arm_boxes::{
    arm_clearance_broad_phase, arm_clearance_exhaustive,
};
use panda_planner::core::collision::arm_meshes::{ArmMeshes, LoadedMeshes};
use panda_planner::core::collision::arm_spheres::SphereCover;
use panda_planner::core::collision::segment_obstacle::segment_distance;
use panda_planner::core::collision::spheres_obstacles::ObstacleLanes;
use panda_planner::core::collision::{Clearance, LinkModel, Obstacles};
use panda_planner::core::lab::{PickPoses, SceneKind};
use panda_planner::core::pipeline::{self, PlanJob};
use panda_planner::core::planner::apf::ApfParams;
use panda_planner::core::planner::outcome::path_length;
use panda_planner::core::planner::rrt::RrtParams;
use panda_planner::core::planner::{
    Outcome, Planner, PlannerChoice, PlanningProblem, StageKind, Status, Termination,
};
use panda_planner::core::robot::{JointVector, LINKS, RobotProfile, forward_kinematics};
use panda_planner::core::scene::{
    BUILTIN_MAPS, COURSE_PAIRS, Cylinder, Obstacle, Pose, Scene, builtin_map, course_pair,
};
use panda_planner::core::time_law::CONTROL_PERIOD;
use panda_planner::core::trajectory::{Trajectory, TrajectoryOptions};
use panda_planner::robot_meshes::installed_arm_meshes;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use seeded_problems::{blocked_problems, generated_problems, generated_scene};
use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

const DEADLINE: Duration = Duration::from_secs(2);
const CHOICES: [PlannerChoice; 3] = [
    PlannerChoice::Apf,
    PlannerChoice::RrtConnect,
    PlannerChoice::Auto,
];

/// One planner's results over a set of problems.
#[derive(Default)]
struct Tally {
    solved: usize,
    runs: usize,
    times_ms: Vec<f64>,
    lengths: Vec<f64>,
    apf_ms: Vec<f64>,
    sampling_ms: Vec<f64>,
    shortcut_ms: Vec<f64>,
    /// Plans the potential field's stage brought to the goal (for `auto`: without RRT-Connect).
    field_reached: usize,
    /// The plans that did not reach, named so that each can be drawn and planned again.
    misses: Vec<Miss>,
}

/// One plan that did not reach: which problem of the row, its seed, how it ended and when.
struct Miss {
    problem: usize,
    seed: u64,
    status: Status,
    ms: f64,
}

impl std::fmt::Display for Miss {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "problem {} seed {}: {} after {:.1} ms",
            self.problem,
            self.seed,
            self.status.as_str(),
            self.ms
        )
    }
}

impl Tally {
    fn add(&mut self, problem: usize, seed: u64, outcome: &Outcome, elapsed: Duration) {
        self.runs += 1;
        let ms = elapsed.as_secs_f64() * 1e3;
        self.times_ms.push(ms);
        if outcome.status == Status::Reached {
            self.solved += 1;
            self.lengths.push(outcome.diagnostics.path_length);
        } else {
            self.misses.push(Miss {
                problem,
                seed,
                status: outcome.status,
                ms,
            });
        }
        let field_stage = outcome.diagnostics.stages.first();
        if field_stage.is_some_and(|s| s.kind == StageKind::Apf && s.status == Status::Reached) {
            self.field_reached += 1;
        }
        for (kind, times) in [
            (StageKind::Apf, &mut self.apf_ms),
            (StageKind::RrtConnect, &mut self.sampling_ms),
            (StageKind::Shortcut, &mut self.shortcut_ms),
        ] {
            let stage = outcome.diagnostics.stages.iter().find(|s| s.kind == kind);
            times.extend(stage.map(|s| s.time.as_secs_f64() * 1e3));
        }
    }

    fn row(&mut self, label: &str, choice: PlannerChoice) -> String {
        let success = 100.0 * self.solved as f64 / self.runs.max(1) as f64;
        format!(
            "| {label} | {} | {}/{} ({success:.1}%) | {} | {:.3} | {:.3} | {} | {} / {} / {} |",
            choice.as_str(),
            self.solved,
            self.runs,
            self.field_reached,
            quantile(&mut self.times_ms, 0.5),
            quantile(&mut self.times_ms, 0.95),
            median_or_dash(&mut self.lengths, 2),
            median_or_dash(&mut self.apf_ms, 3),
            median_or_dash(&mut self.sampling_ms, 3),
            median_or_dash(&mut self.shortcut_ms, 3),
        )
    }

    /// The row's unsolved plans, for the planners that sample (the field alone is expected
    /// to stall, and its row's count says how often): `None` when they solved every one.
    fn misses_line(&self, label: &str, choice: PlannerChoice) -> Option<String> {
        if choice == PlannerChoice::Apf || self.misses.is_empty() {
            return None;
        }
        let misses: Vec<String> = self.misses.iter().map(Miss::to_string).collect();
        Some(format!(
            "- {label}, {}: {}",
            choice.as_str(),
            misses.join("; ")
        ))
    }
}

/// After a table: the plans of its sampling planners' rows that did not reach, each named by
/// its row, problem index and seed, or nothing when every one reached.
fn print_misses(lines: &[String]) {
    if !lines.is_empty() {
        println!(
            "\nNot reached (index of the problem in its row, its seed, the status, the time):\n"
        );
        for line in lines {
            println!("{line}");
        }
    }
}

/// The median with `digits` decimals, or a dash when there are no values.
fn median_or_dash(values: &mut [f64], digits: usize) -> String {
    if values.is_empty() {
        "–".to_string()
    } else {
        format!("{:.digits$}", quantile(values, 0.5))
    }
}

fn quantile(values: &mut [f64], q: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    values.sort_by(f64::total_cmp);
    values[((values.len() - 1) as f64 * q).round() as usize]
}

fn header() {
    println!(
        "| problems | planner | solved | reached by the field | median ms | p95 ms | median path length (rad) | median ms of each stage that ran: apf / rrt_connect / shortcut |"
    );
    println!("|---|---|---|---|---|---|---|---|");
}

/// Plans problem `index` of a row, `problem`, with `seed` and adds the plan to `tally`.
fn run(
    choice: PlannerChoice,
    (index, problem): (usize, &PlanningProblem),
    seed: u64,
    tally: &mut Tally,
) {
    let started = Instant::now();
    let planner = Planner::new(choice, ApfParams::default(), RrtParams::default()).unwrap();
    let outcome = planner.solve(problem, seed, &Termination::with_timeout(DEADLINE));
    tally.add(index, seed, &outcome, started.elapsed());
}

/// One row per planner and course map; returns the misses' lines.
fn course_pairs(model: LinkModel, seeds: u64) -> Vec<String> {
    let mut misses = Vec::new();
    for map in BUILTIN_MAPS.iter().map(|m| m.name) {
        let problems: Vec<PlanningProblem> = COURSE_PAIRS
            .iter()
            .filter(|pair| pair.map == map)
            .filter_map(|pair| {
                let scene = BUILTIN_MAPS.iter().find(|m| m.name == map)?.scene();
                let (start, goal) = (JointVector::from(pair.start), JointVector::from(pair.goal));
                PlanningProblem::new(RobotProfile::panda(), scene, model, start, goal).ok()
            })
            .collect();
        if problems.is_empty() {
            continue;
        }
        for choice in CHOICES {
            let mut tally = Tally::default();
            for problem in problems.iter().enumerate() {
                for seed in 0..seeds {
                    run(choice, problem, seed, &mut tally);
                }
            }
            let label = format!("{map}: {} pairs × {seeds} seeds", problems.len());
            println!("{}", tally.row(&label, choice));
            misses.extend(tally.misses_line(&label, choice));
        }
    }
    misses
}

/// One row per planner and scene size, one seed a problem; returns the misses' lines.
fn generated(model: LinkModel, sizes: &[(usize, usize)]) -> Vec<String> {
    let mut misses = Vec::new();
    for &(count, problems) in sizes {
        let set = generated_problems(count, problems, model, count as u64);
        let label = format!("{count} boxes: {problems} problems");
        misses.extend(rows_of(&label, &set, &CHOICES));
    }
    misses
}

/// The whole pipeline as `POST /v1/plan` runs it (`core::pipeline::run`: plan, shorten,
/// time, final check) with `auto` and capsules on the generated 5-box problems: each stage's
/// median, and how much the trajectory stage's shortening takes off the path the planner
/// (RRT-Connect with its own shortcuts, or the field) returned.
fn pipeline_stages(problems: usize) {
    let set = generated_problems(5, problems, LinkModel::CAPSULES, 5);
    let mut stage_ms: [Vec<f64>; 5] = Default::default();
    let (mut planned, mut shortened, mut gain_percent) = (Vec::new(), Vec::new(), Vec::new());
    let (mut durations, mut misses) = (Vec::new(), Vec::new());
    let mut reached = 0;
    for (seed, problem) in set.into_iter().enumerate() {
        let job = PlanJob {
            problem,
            planner: Planner::new(
                PlannerChoice::Auto,
                ApfParams::default(),
                RrtParams::default(),
            )
            .unwrap(),
            seed: seed as u64,
            timeout: DEADLINE,
            trajectory: TrajectoryOptions::default(),
        };
        let started = Instant::now();
        let result = pipeline::run(&job, &Termination::with_timeout(DEADLINE), 100);
        let whole = started.elapsed();
        let Ok(timed) = &result.trajectory else {
            let miss = Miss {
                problem: seed,
                seed: seed as u64,
                status: result.outcome.status,
                ms: whole.as_secs_f64() * 1e3,
            };
            misses.push(format!("- {miss}"));
            continue;
        };
        reached += 1;
        let times = result.times;
        for (into, time) in stage_ms.iter_mut().zip([
            times.planning,
            times.shortcut,
            times.timing,
            times.final_check,
            whole,
        ]) {
            into.push(time.as_secs_f64() * 1e3);
        }
        let before = result.outcome.diagnostics.path_length;
        let after = path_length(timed.trajectory.waypoints());
        planned.push(before);
        shortened.push(after);
        durations.push(timed.trajectory.duration());
        gain_percent.push(100.0 * (before - after) / before);
    }
    println!(
        "| problems | reached with a trajectory | planning ms | shortening ms | timing ms | final check ms | whole ms | planner's path (rad) | after shortening (rad) | shortening takes off (%) | trajectory (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let [planning, shortcut, timing, check, whole] = &mut stage_ms;
    println!(
        "| 5 boxes: {problems} problems | {reached}/{problems} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
        median_or_dash(planning, 3),
        median_or_dash(shortcut, 3),
        median_or_dash(timing, 3),
        median_or_dash(check, 3),
        median_or_dash(whole, 3),
        median_or_dash(&mut planned, 2),
        median_or_dash(&mut shortened, 2),
        median_or_dash(&mut gain_percent, 1),
        median_or_dash(&mut durations, 3),
    );
    print_misses(&misses);
}

/// The whole pipeline with the checks' lower bounds against the same pipeline with every
/// motion step measured exactly ([`PlanningProblem::with_exact_checks`]), side by side, and
/// the final check against measuring every 1 ms sample of the same trajectory: on the
/// generated 5-box problems (`auto`, capsules) and on the map3 course pair (`apf`, the
/// course's segments, 20 seeds). The bounds change no decision on these problems (the row
/// counts the paths that came out the same both ways); only the time differs.
fn checks_with_and_without_bounds(problems: usize) {
    println!(
        "| problems | planner | same path both ways | planning ms, bounds / exact | final check ms, bounds / exact / every sample measured | whole ms, bounds / exact | whole, exact ÷ bounds |"
    );
    println!("|---|---|---|---|---|---|---|");
    let generated = generated_problems(5, problems, LinkModel::CAPSULES, 5);
    let label = format!("5 boxes: {problems} problems");
    compare_checks(
        &label,
        PlannerChoice::Auto,
        generated.into_iter().enumerate(),
    );
    let pair = course_pair("map3-demo").expect("map3's course pair");
    let map3 = PlanningProblem::new(
        RobotProfile::panda(),
        builtin_map("map3").expect("map3").scene(),
        LinkModel::SEGMENTS,
        pair.start.into(),
        pair.goal.into(),
    )
    .expect("map3's pair is valid");
    let seeds = (problems / 15).max(1);
    let label = format!("map3 pair × {seeds} seeds");
    compare_checks(
        &label,
        PlannerChoice::Apf,
        (0..seeds).map(|seed| (seed, map3.clone())),
    );
}

/// One row of [`checks_with_and_without_bounds`]: `choice` on each (seed, problem).
fn compare_checks(
    label: &str,
    choice: PlannerChoice,
    problems: impl Iterator<Item = (usize, PlanningProblem)>,
) {
    // planning, final check, whole: bounded then exact; then every sample measured.
    let mut ms: [Vec<f64>; 7] = Default::default();
    let mut same_paths = 0;
    for (seed, problem) in problems {
        let job = |problem: PlanningProblem| PlanJob {
            problem,
            planner: Planner::new(choice, ApfParams::default(), RrtParams::default()).unwrap(),
            seed: seed as u64,
            timeout: DEADLINE,
            trajectory: TrajectoryOptions::default(),
        };
        let (bounded, exact) = (job(problem.clone()), job(problem.with_exact_checks()));
        let mut run = |job: &PlanJob, column: usize| {
            let started = Instant::now();
            let result = pipeline::run(job, &Termination::with_timeout(DEADLINE), 100);
            let whole = started.elapsed().as_secs_f64() * 1e3;
            let times = result.times;
            for (offset, value) in [
                (times.planning + times.shortcut).as_secs_f64() * 1e3,
                times.final_check.as_secs_f64() * 1e3,
                whole,
            ]
            .into_iter()
            .enumerate()
            {
                ms[column + 2 * offset].push(value);
            }
            result.trajectory.ok().map(|timed| timed.trajectory)
        };
        let (Some(trajectory), Some(exact_trajectory)) = (run(&bounded, 0), run(&exact, 1)) else {
            continue;
        };
        same_paths += usize::from(trajectory.waypoints() == exact_trajectory.waypoints());
        let checker = bounded.problem.checker();
        let started = Instant::now();
        let free: usize = trajectory
            .samples(CONTROL_PERIOD)
            .map(|c| usize::from(checker.check_state(&c.position).is_free()))
            .sum();
        black_box(free);
        ms[6].push(started.elapsed().as_secs_f64() * 1e3);
    }
    let median = |v: &mut Vec<f64>| median_or_dash(v, 3);
    let [pb, pe, cb, ce, wb, we, every] = &mut ms;
    let ratio = quantile(we, 0.5) / quantile(wb, 0.5);
    println!(
        "| {label} | {} | {same_paths}/{} | {} / {} | {} / {} / {} | {} / {} | {ratio:.2} |",
        choice.as_str(),
        every.len(),
        median(pb),
        median(pe),
        median(cb),
        median(ce),
        median(every),
        median(wb),
        median(we),
    );
}

/// What RRT-Connect's random shortcuts buy: `auto` on the generated 5-box problems
/// (capsules) with 0, 25, 50 and 100 (the default) shortcut attempts after the greedy
/// reduction, the planning time, the path length, the waypoints and the time the robot takes
/// along the path at its full limits of each.
fn shortcut_attempts(problems: usize) {
    let set = generated_problems(5, problems, LinkModel::CAPSULES, 5);
    println!(
        "| attempts | solved | planning ms | path length (rad) | waypoints | trajectory (s) |"
    );
    println!("|---|---|---|---|---|---|");
    for attempts in [0, 25, 50, 100] {
        let (mut ms, mut lengths) = (Vec::new(), Vec::new());
        let (mut waypoints, mut durations) = (Vec::new(), Vec::new());
        for (seed, problem) in set.iter().enumerate() {
            let rrt = RrtParams {
                shortcut_attempts: attempts,
                ..RrtParams::default()
            };
            let planner = Planner::new(PlannerChoice::Auto, ApfParams::default(), rrt).unwrap();
            let started = Instant::now();
            let outcome = planner.solve(problem, seed as u64, &Termination::with_timeout(DEADLINE));
            ms.push(started.elapsed().as_secs_f64() * 1e3);
            if outcome.status == Status::Reached {
                lengths.push(outcome.diagnostics.path_length);
                waypoints.push(outcome.path.len() as f64);
                let timed = Trajectory::new(&outcome.path, &problem.envelope());
                durations.push(timed.duration());
            }
        }
        println!(
            "| {attempts} | {}/{problems} | {} | {} | {} | {} |",
            lengths.len(),
            median_or_dash(&mut ms, 3),
            median_or_dash(&mut lengths, 3),
            median_or_dash(&mut waypoints, 0),
            median_or_dash(&mut durations, 3),
        );
    }
}

/// The planners that the lab rows compare: the field alone rarely gets out of a shelf, but
/// its row shows how rarely.
const LAB_CHOICES: [PlannerChoice; 3] = [
    PlannerChoice::Auto,
    PlannerChoice::RrtConnect,
    PlannerChoice::Apf,
];

/// The kind of posed primitive filling a generated scene.
#[derive(Clone, Copy)]
enum Primitive {
    OrientedBox,
    Cylinder,
}

/// `count` primitives of `primitive` in the shell of [`generated_scene`], each turned by a
/// uniformly random rotation, with ids.
fn primitive_scene(rng: &mut ChaCha8Rng, primitive: Primitive, count: usize) -> Scene {
    let side = 0.2 * (5.0 / count as f64).cbrt();
    let objects = (0..count)
        .map(|i| {
            let (radius, angle) = (
                rng.random_range(0.3..0.8f64),
                rng.random_range(-std::f64::consts::PI..std::f64::consts::PI),
            );
            let centre = Vector3::new(
                radius * angle.cos(),
                radius * angle.sin(),
                rng.random_range(0.0..1.0),
            );
            let axis = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let turn = UnitQuaternion::from_scaled_axis(
                axis.normalize() * rng.random_range(0.0..std::f64::consts::PI),
            );
            let pose = Pose::from_parts(Translation3::from(centre), turn);
            let size: [f64; 3] = std::array::from_fn(|_| rng.random_range(0.5 * side..1.5 * side));
            let obstacle = match primitive {
                Primitive::OrientedBox => Obstacle::posed_box(size, pose).unwrap(),
                Primitive::Cylinder => {
                    Obstacle::Cylinder(Cylinder::new(size[0] * 2.0, size[1] / 2.0, pose).unwrap())
                }
            };
            (Some(format!("object_{i}")), obstacle)
        })
        .collect();
    Scene::objects(objects)
}

/// Problems among 5 posed primitives: start and goal free, the straight line blocked.
fn primitive_problems(primitive: Primitive, problems: usize, seed: u64) -> Vec<PlanningProblem> {
    blocked_problems(problems, LinkModel::CAPSULES, seed, |rng| {
        primitive_scene(rng, primitive, 5)
    })
}

/// Prints one row per planner of `choices` over `problems`, problem `i` planned with seed
/// `i`; returns the misses' lines.
fn rows_of(label: &str, problems: &[PlanningProblem], choices: &[PlannerChoice]) -> Vec<String> {
    let mut misses = Vec::new();
    for &choice in choices {
        let mut tally = Tally::default();
        for (index, problem) in problems.iter().enumerate() {
            run(choice, (index, problem), index as u64, &mut tally);
        }
        println!("{}", tally.row(label, choice));
        misses.extend(tally.misses_line(label, choice));
    }
    misses
}

/// One problem in each of `scenes` scenes of `kind`, start and goal pick poses; returns the
/// problems `model` accepts and how many were drawn.
fn lab_problems(
    kind: SceneKind,
    scenes: u64,
    meshes: &ArmMeshes,
    model: LinkModel,
) -> (Vec<PlanningProblem>, u64) {
    let limits = RobotProfile::panda().limits;
    let (mut accepted, mut drawn) = (Vec::new(), 0);
    for seed in 0..scenes {
        let scene = kind.generate(seed);
        let mut poses = PickPoses::new(&scene, meshes, &limits, seed);
        let (Some(start), Some(goal)) = (poses.next(1_000_000), poses.next(1_000_000)) else {
            println!(
                "({} {seed}: no pick pose in 1e6 draws; left out)",
                kind.name()
            );
            continue;
        };
        drawn += 1;
        accepted
            .extend(PlanningProblem::new(RobotProfile::panda(), scene, model, start, goal).ok());
    }
    (accepted, drawn)
}

/// The robot's collision meshes `scripts/dashboard-assets.sh` installed, or `None` saying
/// which rows are skipped.
fn installed_meshes(rows: &str) -> Option<LoadedMeshes> {
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("web/dist");
    installed_arm_meshes(&assets)
        .inspect_err(|error| println!("\n{rows} skipped: {error}"))
        .ok()
}

/// The lab rows; returns the misses' lines.
fn lab_scenes(scale: &dyn Fn(usize) -> usize) -> Vec<String> {
    let mut misses = Vec::new();
    for (name, primitive) in [
        ("oriented boxes", Primitive::OrientedBox),
        ("cylinders", Primitive::Cylinder),
    ] {
        let count = scale(100);
        let problems = primitive_problems(primitive, count, 17);
        let label = format!("5 {name}: {count} problems");
        misses.extend(rows_of(&label, &problems, &LAB_CHOICES));
    }
    if let Some(meshes) = installed_meshes("Table, shelf and cage rows") {
        misses.extend(pick_pose_rows(scale, meshes.meshes(), LinkModel::CAPSULES));
    }
    misses
}

/// One row per planner and scene kind over pick-pose problems that `model` accepts; returns
/// the misses' lines.
fn pick_pose_rows(
    scale: &dyn Fn(usize) -> usize,
    meshes: &ArmMeshes,
    model: LinkModel,
) -> Vec<String> {
    let mut misses = Vec::new();
    for kind in SceneKind::ALL {
        let (problems, drawn) = lab_problems(kind, scale(50) as u64, meshes, model);
        let label = format!(
            "{}: {}/{drawn} pick-pose problems accepted",
            kind.name(),
            problems.len()
        );
        misses.extend(rows_of(&label, &problems, &LAB_CHOICES));
    }
    misses
}

/// The three ways of answering one clearance query, timed in nanoseconds per query.
struct CheckCost {
    every_pair: f64,
    exhaustive: f64,
    broad_phase: f64,
}

/// The median over `batches` batches of the time per query of `query` over `configurations`.
fn time_per_query(
    configurations: &[JointVector],
    batches: usize,
    query: &dyn Fn(&JointVector) -> f64,
) -> f64 {
    let size = configurations.len().div_ceil(batches);
    let mut per_query: Vec<f64> = configurations
        .chunks(size)
        .map(|batch| {
            let started = Instant::now();
            let sum: f64 = batch.iter().map(query).sum();
            black_box(sum);
            started.elapsed().as_secs_f64() * 1e9 / batch.len() as f64
        })
        .collect();
    quantile(&mut per_query, 0.5)
}

/// One clearance query (forward kinematics included) at random configurations among
/// `count` generated boxes: every link–box pair measured, the exhaustive query (bounds, then
/// the closed forms they do not rule out) and the broad-phase query.
fn check_cost(count: usize, queries: usize) -> CheckCost {
    let mut rng = ChaCha8Rng::seed_from_u64(1000 + count as u64);
    let scene = generated_scene(&mut rng, count);
    let obstacles = Obstacles::with_broad_phase(&scene, true);
    let broad_phase = obstacles.broad_phase().unwrap();
    let limits = RobotProfile::panda().limits;
    let configurations: Vec<JointVector> = (0..queries)
        .map(|_| JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j])))
        .collect();
    let model = LinkModel::SEGMENTS;
    let every_pair = |q: &JointVector| {
        let arm = forward_kinematics(q);
        let mut smallest = f64::INFINITY;
        for link in &LINKS {
            let (a, b) = (&arm.points[link.from], &arm.points[link.to]);
            for shape in &obstacles.shapes {
                smallest = smallest.min(segment_distance(a, b, shape));
            }
        }
        smallest
    };
    let distance = |c: Option<Clearance>| c.map_or(0.0, |c| c.distance);
    let few = &configurations[..(queries / 10).max(1)];
    CheckCost {
        every_pair: time_per_query(few, 5, &every_pair),
        exhaustive: time_per_query(&configurations, 10, &|q| {
            distance(arm_clearance_exhaustive(
                &forward_kinematics(q),
                &obstacles,
                model,
            ))
        }),
        broad_phase: time_per_query(&configurations, 10, &|q| {
            distance(arm_clearance_broad_phase(
                &forward_kinematics(q),
                &obstacles,
                broad_phase,
                model,
            ))
        }),
    }
}

/// Forward kinematics alone, then with the exact capsule clearance (exhaustive) and with the
/// sphere cover's SIMD bound, ns per query at random configurations among `count` boxes.
fn cover_cost(count: usize, queries: usize) -> [f64; 3] {
    let mut rng = ChaCha8Rng::seed_from_u64(2000 + count as u64);
    let scene = generated_scene(&mut rng, count);
    let obstacles = Obstacles::with_broad_phase(&scene, false);
    let limits = RobotProfile::panda().limits;
    let configurations: Vec<JointVector> = (0..queries)
        .map(|_| JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j])))
        .collect();
    let model = LinkModel::CAPSULES;
    let cover = SphereCover::new(model).unwrap();
    let lanes = ObstacleLanes::new(&obstacles).unwrap();
    [
        time_per_query(&configurations, 10, &|q| forward_kinematics(q).points[9].x),
        time_per_query(&configurations, 10, &|q| {
            arm_clearance_exhaustive(&forward_kinematics(q), &obstacles, model)
                .map_or(0.0, |c| c.distance)
        }),
        time_per_query(&configurations, 10, &|q| {
            lanes.lower_bound(cover.place(&forward_kinematics(q)))
        }),
    ]
}

fn main() {
    let smoke = !std::env::args().any(|arg| arg == "--bench");
    let quick = std::env::var_os("PLANNERS_QUICK").is_some();
    let scale = |n: usize| match (smoke, quick) {
        (true, _) => n.div_ceil(100),
        (false, true) => n.div_ceil(10),
        (false, false) => n,
    };
    let machine = std::thread::available_parallelism().map_or(1, |n| n.get());
    let run = match (smoke, quick) {
        (true, _) => ", smoke run",
        (false, true) => ", quick run",
        (false, false) => "",
    };
    // `cargo bench --bench planners -- lab` runs only the sections whose key contains `lab`.
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|arg| !arg.starts_with("--"))
        .collect();
    let wanted = |key: &str| filter.is_empty() || filter.iter().any(|f| key.contains(f.as_str()));
    println!("# panda-planner planners bench ({machine} cores{run})\n");

    if wanted("course") {
        println!("## Course pairs, segment model (the course's)\n");
        header();
        print_misses(&course_pairs(LinkModel::SEGMENTS, scale(20) as u64));
        println!("\n## Course pairs, capsule model (the real arm's)\n");
        header();
        print_misses(&course_pairs(LinkModel::CAPSULES, scale(20) as u64));
    }

    if wanted("generated") {
        println!("\n## Generated scenes, segment model\n");
        header();
        let misses = generated(
            LinkModel::SEGMENTS,
            &[
                (5, scale(300)),
                (10, scale(100)),
                (100, scale(100)),
                (if smoke { 100 } else { 1000 }, scale(50)),
            ],
        );
        print_misses(&misses);
        println!("\n## Generated scenes, capsule model\n");
        header();
        print_misses(&generated(
            LinkModel::CAPSULES,
            &[(5, scale(300)), (10, scale(100)), (100, scale(50))],
        ));
    }

    if wanted("pipeline") {
        println!(
            "\n## The whole pipeline, auto, capsule model: stage medians and what the trajectory stage's shortening takes off\n"
        );
        pipeline_stages(scale(300));
    }

    if wanted("shortcuts") {
        println!(
            "\n## What RRT-Connect's random shortcuts buy: auto, capsule model, 5 boxes, medians\n"
        );
        shortcut_attempts(scale(300));
    }

    if wanted("checks") {
        println!(
            "\n## The pipeline with the checks' lower bounds and measured exactly, auto, capsule model, medians per plan\n"
        );
        checks_with_and_without_bounds(scale(300));
    }

    if wanted("lab") {
        println!(
            "\n## Lab scenes, capsule model: posed primitives, and table / shelf / cage with pick poses free for the meshes\n"
        );
        header();
        print_misses(&lab_scenes(&scale));
    }

    if wanted("meshes")
        && let Some(meshes) = installed_meshes("Meshes rows")
    {
        let model = LinkModel::with_meshes(meshes, 0.0).unwrap();
        println!("\n## Generated scenes, meshes model (the robot's collision meshes)\n");
        header();
        print_misses(&generated(model, &[(5, scale(300))]));
        println!(
            "\n## Lab scenes, meshes model: table / shelf / cage with pick poses free for the meshes\n"
        );
        header();
        print_misses(&pick_pose_rows(&scale, meshes.meshes(), model));
    }

    if !wanted("query") {
        return;
    }
    println!("\n## One clearance query (forward kinematics + arm vs every box), segment model\n");
    println!(
        "| boxes | every pair measured ns | exhaustive ns | broad phase ns | exhaustive / broad phase |"
    );
    println!("|---|---|---|---|---|");
    let costs: Vec<(usize, CheckCost)> = [10, 30, 100, 300, 1000]
        .into_iter()
        .map(|count| (count, check_cost(count, scale(20_000))))
        .collect();
    for (count, cost) in &costs {
        println!(
            "| {count} | {:.0} | {:.0} | {:.0} | {:.1} |",
            cost.every_pair,
            cost.exhaustive,
            cost.broad_phase,
            cost.exhaustive / cost.broad_phase
        );
    }
    println!(
        "\n## One clearance query, capsule model: the exact clearance against the sphere cover's SIMD bound\n"
    );
    println!(
        "| boxes | forward kinematics alone ns | with the exact clearance ns | with the cover's bound ns | exact / bound |"
    );
    println!("|---|---|---|---|---|");
    for count in [5, 10, 30, 100] {
        let [fk, exact, bound] = cover_cost(count, scale(20_000));
        println!(
            "| {count} | {fk:.0} | {exact:.0} | {bound:.0} | {:.2} |",
            exact / bound
        );
    }
    let (first, last) = (&costs[0].1, &costs[costs.len() - 1].1);
    println!(
        "\nFrom 10 to 1000 boxes (100× the boxes) one query costs {:.1}× more measuring every pair, {:.1}× more exhaustively and {:.1}× more through the broad phase.",
        last.every_pair / first.every_pair,
        last.exhaustive / first.exhaustive,
        last.broad_phase / first.broad_phase
    );
}
