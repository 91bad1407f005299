//! The sampling and hybrid planners on the course pairs and on a large random scene: they
//! reach the goal, every path they return is collision-free for the link model asked for
//! when re-checked densely (independently of the planners' own motion checks), the same seed
//! gives the same path, and the outcome says which planner produced the path and where the
//! time went.

use crate::common::dense_check::problem::problem_check;
use panda_planner::core::collision::{LinkModel, LinkShape};
use panda_planner::core::planner::apf::{ApfParams, ApfPlanner};
use panda_planner::core::planner::auto::{AUTO_FIELD_ITERATIONS, AUTO_RANDOM_WALKS};
use panda_planner::core::planner::rrt::{RrtConnect, RrtParams};
use panda_planner::core::planner::{
    Method, Outcome, Planner, PlannerChoice, PlanningProblem, StageKind, Status, Termination,
};
use panda_planner::core::robot::{DOF, JointVector, RobotProfile};
use panda_planner::core::scene::{BoxObstacle, Scene, builtin_map, course_pair};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// The course pairs these tests plan (the MEAM 520 Lab 4 demo scripts): the two official demo
/// pairs (map1, map2) and the Fall 2023 student pairs for map3 and map4 (orlando21lara
/// `rrt_demo.py`), which are inside the joint limits and collision-free at both ends with
/// both link models (checked by the first test).
const PAIR_NAMES: [&str; 4] = ["map1-demo", "map2-demo", "map3-student-2", "map4-student-2"];

/// The map, start and goal of the `index`-th of [`PAIR_NAMES`].
fn pair(index: usize) -> (&'static str, [f64; 7], [f64; 7]) {
    let pair = course_pair(PAIR_NAMES[index]).expect("a course pair");
    (pair.map, pair.start, pair.goal)
}

fn pairs() -> impl Iterator<Item = (&'static str, [f64; 7], [f64; 7])> {
    (0..PAIR_NAMES.len()).map(pair)
}

fn problem(map: &str, start: [f64; 7], goal: [f64; 7], model: LinkModel) -> PlanningProblem {
    let scene = builtin_map(map).unwrap().scene();
    let (start, goal) = (JointVector::from(start), JointVector::from(goal));
    PlanningProblem::new(RobotProfile::panda(), scene, model, start, goal)
        .unwrap_or_else(|e| panic!("{map} with {model:?}: {e}"))
}

fn plan(choice: PlannerChoice, problem: &PlanningProblem, seed: u64) -> Outcome {
    let planner = Planner::new(choice, ApfParams::default(), RrtParams::default()).unwrap();
    planner.solve(
        problem,
        seed,
        &Termination::with_timeout(Duration::from_secs(20)),
    )
}

/// Checks every row against the limits and every segment with the tests' dense re-check
/// (its own shapes of the problem's link model, states at most 0.5 mm of arm motion apart,
/// well under map1's 6.35 mm plate, the thinnest box of the course maps).
fn assert_collision_free(problem: &PlanningProblem, path: &[JointVector], what: &str) {
    let limits = &problem.robot().limits;
    for (row, q) in path.iter().enumerate() {
        for j in 0..DOF {
            assert!(
                (limits.lower[j]..=limits.upper[j]).contains(&q[j]),
                "{what}: row {row} leaves joint {}'s limits: {q}",
                j + 1
            );
        }
    }
    problem_check(problem)
        .check_segments(path)
        .unwrap_or_else(|finding| panic!("{what}: {finding}"));
}

fn assert_reaches(problem: &PlanningProblem, outcome: &Outcome, what: &str) {
    assert_eq!(
        outcome.status,
        Status::Reached,
        "{what}: {}",
        outcome.summary(problem.checker().obstacles())
    );
    assert_eq!(outcome.path.first(), Some(&problem.start()), "{what}");
    assert_eq!(outcome.path.last(), Some(&problem.goal()), "{what}");
    assert_collision_free(problem, &outcome.path, what);
}

#[test]
fn the_pairs_are_inside_the_limits_and_collision_free_with_both_link_models() {
    for (map, start, goal) in pairs() {
        for model in [LinkModel::SEGMENTS, LinkModel::CAPSULES] {
            problem(map, start, goal, model);
        }
    }
}

#[test]
fn auto_solves_every_pair_with_both_link_models_on_collision_free_paths() {
    for (map, start, goal) in pairs() {
        for model in [LinkModel::SEGMENTS, LinkModel::CAPSULES] {
            let problem = problem(map, start, goal, model);
            let outcome = plan(PlannerChoice::Auto, &problem, 1);
            let what = format!("auto on {map} with {:?}", model.shape());
            assert_reaches(&problem, &outcome, &what);
            let d = &outcome.diagnostics;
            let clearance = d.min_clearance.expect("these maps have boxes");
            assert!(clearance.clearance.distance > 0.0, "{what}: {clearance:?}");
            let staged: Duration = d.stages.iter().map(|s| s.time).sum();
            assert!(staged <= d.planning_time, "{what}: {:?}", d.stages);
        }
    }
}

#[test]
fn rrt_connect_solves_every_pair_on_collision_free_paths() {
    for (map, start, goal) in pairs() {
        let problem = problem(map, start, goal, LinkModel::CAPSULES);
        let outcome = plan(PlannerChoice::RrtConnect, &problem, 3);
        assert_reaches(&problem, &outcome, &format!("rrt_connect on {map}"));
        assert_eq!(outcome.diagnostics.planner, Method::RrtConnect);
        let kinds: Vec<StageKind> = outcome.diagnostics.stages.iter().map(|s| s.kind).collect();
        assert_eq!(kinds, [StageKind::RrtConnect, StageKind::Shortcut]);
    }
}

#[test]
fn the_same_seed_gives_the_same_path() {
    let (map, start, goal) = pair(1);
    for choice in [PlannerChoice::Auto, PlannerChoice::RrtConnect] {
        let problem = problem(map, start, goal, LinkModel::CAPSULES);
        let first = plan(choice, &problem, 7);
        let second = plan(choice, &problem, 7);
        assert_eq!(first.status, Status::Reached);
        assert_eq!(first.path, second.path, "{choice:?}");
        assert_eq!(first.diagnostics.iterations, second.diagnostics.iterations);
        let other = plan(choice, &problem, 8);
        assert_ne!(first.path, other.path, "{choice:?}: the seed should matter");
    }
}

#[test]
fn auto_hands_over_to_rrt_connect_when_the_field_stops_and_says_so() {
    // Within the field's reach inside `auto` (1.06 rad apart), but map2's walls stop it.
    let pair = course_pair("map2-student").unwrap();
    let (map, start, goal) = (pair.map, pair.start, pair.goal);
    let problem = problem(map, start, goal, LinkModel::SEGMENTS);
    let field = ApfPlanner::new(ApfParams::default()).unwrap().solve(
        &problem,
        1,
        &Termination::unbounded(),
    );
    assert_ne!(
        field.status,
        Status::Reached,
        "map2 is where the field gets stuck"
    );
    let outcome = plan(PlannerChoice::Auto, &problem, 1);
    let d = &outcome.diagnostics;
    assert_eq!(d.planner, Method::RrtConnect);
    let stages: Vec<(StageKind, Status)> = d.stages.iter().map(|s| (s.kind, s.status)).collect();
    assert!(
        matches!(
            stages.as_slice(),
            [
                (
                    StageKind::Apf,
                    Status::Collision | Status::LocalMinimum | Status::MaxIterations
                ),
                (StageKind::RrtConnect, Status::Reached),
                (StageKind::Shortcut, Status::Reached),
            ]
        ),
        "{stages:?}"
    );
    assert!(
        outcome
            .summary(problem.checker().obstacles())
            .starts_with("apf stopped ("),
        "{}",
        outcome.summary(problem.checker().obstacles())
    );
    let auto = Planner::new(
        PlannerChoice::Auto,
        ApfParams::default(),
        RrtParams::default(),
    );
    let reported = *auto.unwrap().apf_params();
    assert_eq!(
        (reported.max_iterations, reported.max_random_walks),
        (AUTO_FIELD_ITERATIONS, AUTO_RANDOM_WALKS),
        "auto's field runs within its budget"
    );
    assert!(d.stages[0].iterations <= AUTO_FIELD_ITERATIONS);
}

#[test]
fn auto_skips_the_field_where_it_cannot_arrive_within_its_budget() {
    // 3.47 rad apart: more than the field's 100 steps of 0.03 rad plus its 0.05 tolerance.
    let start = [0.0, 0.4, 0.0, -2.5, 0.0, 2.7, 0.707];
    let goal = [1.9, 1.57, -1.57, -1.57, 1.57, 1.57, 0.707];
    for map in ["emptyMap", "map2"] {
        let problem = problem(map, start, goal, LinkModel::CAPSULES);
        let auto = Planner::new(
            PlannerChoice::Auto,
            ApfParams::default(),
            RrtParams::default(),
        )
        .unwrap();
        let Planner::Auto(hybrid) = &auto else {
            panic!("auto builds the hybrid planner");
        };
        assert!(!hybrid.field_can_arrive(&problem), "{map}");
        // The bound holds: the field alone within the same budget ends short of the goal by
        // at least the distance it could not cover, even where nothing is in its way.
        let budget = *auto.apf_params();
        let field = ApfPlanner::new(budget)
            .unwrap()
            .solve(&problem, 1, &Termination::unbounded());
        assert_ne!(field.status, Status::Reached, "{map}");
        let uncovered = (problem.start() - problem.goal()).norm()
            - budget.max_iterations as f64 * budget.step_size;
        assert!(field.diagnostics.final_error >= uncovered - 1e-9, "{map}");

        let outcome = auto.solve(&problem, 1, &Termination::unbounded());
        let kinds: Vec<StageKind> = outcome.diagnostics.stages.iter().map(|s| s.kind).collect();
        assert_eq!(kinds, [StageKind::RrtConnect, StageKind::Shortcut], "{map}");
        assert_eq!(
            outcome.path,
            plan(PlannerChoice::RrtConnect, &problem, 1).path
        );
    }
}

#[test]
fn auto_keeps_the_potential_field_path_where_the_field_reaches() {
    let scene = builtin_map("map3").unwrap().scene();
    let start = JointVector::from([0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.7]);
    let goal = JointVector::from([0.0, -0.2, 0.0, -1.7, 0.0, 1.6, 0.7]);
    let problem = PlanningProblem::new(
        RobotProfile::panda(),
        scene,
        LinkModel::SEGMENTS,
        start,
        goal,
    )
    .unwrap();
    let params = ApfParams {
        tolerance: 0.2,
        ..ApfParams::default()
    };
    let solve = |choice| {
        let planner = Planner::new(choice, params, RrtParams::default()).unwrap();
        planner.solve(&problem, 2, &Termination::unbounded())
    };
    let (field, auto) = (solve(PlannerChoice::Apf), solve(PlannerChoice::Auto));
    assert_eq!(
        field.status,
        Status::Reached,
        "{}",
        field.summary(problem.checker().obstacles())
    );
    assert_eq!(field.diagnostics.random_walks, 0);
    assert_eq!(auto.diagnostics.planner, Method::Apf);
    assert_eq!(auto.path, field.path);
    let kinds: Vec<StageKind> = auto.diagnostics.stages.iter().map(|s| s.kind).collect();
    assert_eq!(kinds, [StageKind::Apf]);
}

#[test]
fn rrt_connect_stops_at_the_deadline_and_on_cancellation_with_a_free_partial_path() {
    let (map, start, goal) = pair(1);
    let problem = problem(map, start, goal, LinkModel::CAPSULES);
    let planner = RrtConnect::new(RrtParams::default()).unwrap();
    let _apf = ApfParams::default();
    let timed_out = planner.solve(&problem, 1, &Termination::with_timeout(Duration::ZERO));
    assert_eq!(timed_out.status, Status::Timeout);
    let flag = Arc::new(AtomicBool::new(true));
    let cancelled = Termination::unbounded().with_cancel_flag(flag);
    let cancelled = planner.solve(&problem, 1, &cancelled);
    assert_eq!(cancelled.status, Status::Cancelled);
    for outcome in [timed_out, cancelled] {
        assert_eq!(outcome.path.first(), Some(&problem.start()));
        assert_collision_free(&problem, &outcome.path, "a stopped plan");
    }
}

/// The random shortcuts never lengthen a path and keep it free; over a few seeds (the greedy
/// reduction before them already leaves some paths as short as they get) they shorten the
/// paths in all.
#[test]
fn shortcutting_shortens_the_path_and_keeps_it_free() {
    let (map, start, goal) = pair(0);
    let problem = problem(map, start, goal, LinkModel::SEGMENTS);
    let solve = |shortcut_attempts, seed| {
        let params = RrtParams {
            shortcut_attempts,
            ..RrtParams::default()
        };
        RrtConnect::new(params)
            .unwrap()
            .solve(&problem, seed, &Termination::unbounded())
    };
    let (mut raw_total, mut short_total) = (0.0, 0.0);
    for seed in 0..8 {
        let (raw, short) = (
            solve(0, seed),
            solve(RrtParams::default().shortcut_attempts, seed),
        );
        assert_eq!(raw.status, Status::Reached);
        assert_reaches(&problem, &short, "shortcut path");
        let (raw_length, short_length) =
            (raw.diagnostics.path_length, short.diagnostics.path_length);
        assert!(
            short_length <= raw_length,
            "seed {seed}: {short_length} vs {raw_length}"
        );
        raw_total += raw_length;
        short_total += short_length;
    }
    assert!(short_total < raw_total, "{short_total} vs {raw_total}");
}

/// 1000 boxes of 1 to 4 cm in a shell around the arm, and a start and goal that are free.
fn cluttered_problem(seed: u64) -> PlanningProblem {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let boxes: Vec<BoxObstacle> = (0..1000)
        .map(|_| {
            let (radius, angle) = (
                rng.random_range(0.3..0.8f64),
                rng.random_range(-3.1..3.1f64),
            );
            let centre = [
                radius * angle.cos(),
                radius * angle.sin(),
                rng.random_range(0.0..1.0),
            ];
            let half = rng.random_range(0.005..0.02);
            BoxObstacle::from_bounds(std::array::from_fn(|i| {
                centre[i % 3] + if i < 3 { -half } else { half }
            }))
            .unwrap()
        })
        .collect();
    let limits = RobotProfile::panda().limits;
    let scene = Scene::new(boxes);
    loop {
        let mut sample =
            || JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]));
        let (start, goal) = (sample(), sample());
        let shape = LinkModel::new(LinkShape::Segments, 0.0).unwrap();
        if let Ok(problem) =
            PlanningProblem::new(RobotProfile::panda(), scene.clone(), shape, start, goal)
        {
            return problem;
        }
    }
}

#[test]
fn auto_solves_a_thousand_box_scene_on_a_collision_free_path() {
    let problem = cluttered_problem(5);
    let outcome = plan(PlannerChoice::Auto, &problem, 1);
    assert_eq!(
        outcome.status,
        Status::Reached,
        "{}",
        outcome.summary(problem.checker().obstacles())
    );
    assert_eq!(
        (outcome.path.first(), outcome.path.last()),
        (Some(&problem.start()), Some(&problem.goal()))
    );
    assert_collision_free(&problem, &outcome.path, "auto among 1000 boxes");
}

#[test]
fn the_dense_recheck_refuses_the_straight_line_through_map1s_plate() {
    let (map, start, goal) = pair(0);
    let problem = problem(map, start, goal, LinkModel::SEGMENTS);
    let straight = [problem.start(), problem.goal()];
    let refused = std::panic::catch_unwind(|| assert_collision_free(&problem, &straight, "line"));
    assert!(refused.is_err(), "the straight line crosses the plate");
}
