//! The potential-field planner on the course pairs and the seed report's pairs: each test
//! asserts what happens and why, plus determinism and stopping at a deadline.

use crate::common::dense_check::problem::problem_check;
use panda_planner::core::collision::LinkModel;
use panda_planner::core::planner::apf::{ApfParams, ApfPlanner};
use panda_planner::core::planner::{
    CONTACT_MARGIN, Hazard, Outcome, PlanningProblem, ProblemError, Status, Termination,
};
use panda_planner::core::robot::{JointVector, RobotProfile};
use panda_planner::core::scene::{COURSE_PAIRS, builtin_map, course_pair};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

fn problem(map: &str, start: [f64; 7], goal: [f64; 7]) -> Result<PlanningProblem, ProblemError> {
    let scene = builtin_map(map).expect("built-in map").scene();
    PlanningProblem::new(
        RobotProfile::panda(),
        scene,
        LinkModel::default(),
        JointVector::from(start),
        JointVector::from(goal),
    )
}

fn plan(problem: &PlanningProblem, seed: u64) -> Outcome {
    ApfPlanner::new(ApfParams::default())
        .unwrap()
        .solve(problem, seed, &Termination::unbounded())
}

fn course(name: &str) -> PlanningProblem {
    PlanningProblem::course(course_pair(name).unwrap()).unwrap()
}

/// Every row of the path is free and every step between rows is a free motion, by the
/// tests' dense re-check (states at most 0.5 mm of arm motion apart).
fn assert_path_is_free(problem: &PlanningProblem, outcome: &Outcome) {
    problem_check(problem)
        .check_segments(&outcome.path)
        .unwrap_or_else(|finding| panic!("{finding}"));
}

#[test]
fn every_course_pair_is_inside_the_limits_and_collision_free() {
    for pair in &COURSE_PAIRS {
        PlanningProblem::course(pair).unwrap_or_else(|e| panic!("{}: {e}", pair.name));
    }
}

#[test]
fn map3_course_pair_reaches_the_goal_exactly_on_a_free_path() {
    let problem = course("map3-demo");
    let outcome = plan(&problem, 0);
    assert_eq!(
        outcome.status,
        Status::Reached,
        "{}",
        outcome.summary(problem.checker().obstacles())
    );
    assert_eq!(outcome.path.first(), Some(&problem.start()));
    assert_eq!(outcome.path.last(), Some(&problem.goal()));
    assert!(outcome.diagnostics.final_error < ApfParams::default().tolerance);
    let clearance = outcome.diagnostics.min_clearance.unwrap();
    assert!(clearance.clearance.distance > 0.0);
    assert_eq!(clearance.clearance.obstacle, 0);
    assert_path_is_free(&problem, &outcome);
}

#[test]
fn map1_course_pair_fails_as_the_report_warns_and_says_why() {
    // The straight line crosses the 6 mm plate (notes §5); the field alone ends in a
    // collision or a local minimum, which is the hybrid planner's job to fix.
    let problem = course("map1-demo");
    let outcome = plan(&problem, 0);
    match outcome.status {
        Status::Collision => {
            let contact = outcome
                .diagnostics
                .contact
                .expect("a collision names its contact");
            let Hazard::Box(contact) = contact else {
                panic!("map1's plate, not {contact:?}");
            };
            assert_eq!(contact.obstacle, 0);
            assert!(contact.distance <= CONTACT_MARGIN);
        }
        Status::LocalMinimum => assert!(
            outcome.diagnostics.random_walks > 0
                || outcome
                    .summary(problem.checker().obstacles())
                    .contains("local minimum")
        ),
        other => panic!(
            "unexpected {other:?}: {}",
            outcome.summary(problem.checker().obstacles())
        ),
    }
    assert_path_is_free(&problem, &outcome);
}

#[test]
fn map2_course_pair_ends_with_its_cause_and_a_free_partial_path() {
    let problem = course("map2-demo");
    let outcome = plan(&problem, 0);
    assert_ne!(outcome.status, Status::Timeout);
    if outcome.status == Status::Collision {
        let contact = outcome
            .diagnostics
            .contact
            .expect("a collision names its contact");
        assert!(
            matches!(contact, Hazard::Box(c) if c.obstacle < 2),
            "{contact:?}"
        );
    }
    if outcome.status == Status::Reached {
        assert_eq!(outcome.path.last(), Some(&problem.goal()));
    }
    assert_path_is_free(&problem, &outcome);
}

#[test]
fn seed_report_map1_goal_breaks_joint_6s_lower_limit() {
    let err = problem(
        "map1",
        [0.0, -1.0, 0.0, -2.0, 0.0, 1.57, 0.0],
        [-1.2, 1.57, 1.57, -2.07, 0.0, -1.57, 0.7],
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "goal[5] = -1.57 is below joint 6's lower limit -0.0175"
    );
}

#[test]
fn seed_report_map1_second_start_breaks_joint_4s_upper_limit() {
    // The second map1 case: start = 0 (q4 = 0 > -0.0698); its goal has 8 values, which the
    // API refuses first (tests/service), and whose first seven are checked here.
    let err = problem("map1", [0.0; 7], [-1.0, 0.0, 0.0, -2.07, 0.0, -1.57, 1.57]).unwrap_err();
    assert_eq!(
        err.to_string(),
        "start[3] = 0 is above joint 4's upper limit -0.0698"
    );
}

#[test]
fn seed_report_map3_pair_breaks_joint_6s_lower_limit() {
    let err = problem(
        "map3",
        [0.1, 0.4, -1.25, -2.1, 0.4, -1.0, 0.0],
        [-2.0, 1.5, 0.5, -2.1, 0.5, -1.0, -1.57],
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "start[5] = -1 is below joint 6's lower limit -0.0175"
    );
}

#[test]
fn seed_report_map4_goal_breaks_joint_4s_upper_limit() {
    let err = problem(
        "map4",
        [0.0, 0.4, 0.0, -2.5, 0.0, 2.7, 0.707],
        [0.0, -0.4, 0.0, 2.5, 0.0, -2.7, -0.707],
    )
    .unwrap_err();
    assert_eq!(
        err.to_string(),
        "goal[3] = 2.5 is above joint 4's upper limit -0.0698"
    );
}

#[test]
fn seed_report_map2_pair_is_the_course_demo_and_is_valid() {
    let seed_pair = problem(
        "map2",
        [0.0, 0.4, 0.0, -2.5, 0.0, 2.7, 0.707],
        [1.9, 1.57, -1.57, -1.57, 1.57, 1.57, 0.707],
    )
    .unwrap();
    assert_eq!(seed_pair.start(), course("map2-demo").start());
}

#[test]
fn a_start_touching_a_box_is_refused_naming_the_box_and_link() {
    let err = problem(
        "map3",
        [0.0, 0.5, 0.0, -1.57, 0.0, 1.57, 0.785],
        [0.0, 0.0, 0.0, -1.57, 0.0, 1.57, 0.785],
    )
    .unwrap_err();
    assert!(
        matches!(
            &err,
            ProblemError::InCollision {
                field: "start",
                obstacle,
                ..
            } if obstacle == "box 0"
        ),
        "{err}"
    );
    assert_eq!(
        err.to_string(),
        "start is in collision with box 0 (link joint7-end_effector)"
    );
}

#[test]
fn a_non_finite_joint_value_is_refused() {
    let err = problem(
        "map3",
        [0.0, f64::NAN, 0.0, -1.57, 0.0, 1.57, 0.785],
        [0.0, 0.0, 0.0, -1.57, 0.0, 1.57, 0.785],
    )
    .unwrap_err();
    assert_eq!(err.to_string(), "start[1] = NaN is not a finite number");
}

#[test]
fn the_same_seed_gives_the_same_path_bit_for_bit_and_another_seed_may_differ() {
    for name in ["map1-demo", "map2-demo", "map3-demo", "map4-student-2"] {
        let problem = course(name);
        let a = plan(&problem, 3);
        let b = plan(&problem, 3);
        assert_eq!(a.status, b.status, "{name}");
        assert_eq!(
            a.path, b.path,
            "{name}: the same seed must give the same path"
        );
        assert_eq!(a.diagnostics.random_walks, b.diagnostics.random_walks);
    }
}

fn endless() -> (PlanningProblem, ApfPlanner) {
    let pair = course_pair("map3-demo").unwrap();
    let problem = problem("emptyMap", pair.start, pair.goal).unwrap();
    let params = ApfParams {
        tolerance: 1e-9,
        minimum_progress: 0.0,
        max_iterations: 1_000_000_000,
        ..ApfParams::default()
    };
    (problem, ApfPlanner::new(params).unwrap())
}

#[test]
fn a_deadline_stops_the_planner_with_its_partial_path() {
    let (problem, planner) = endless();
    let started = Instant::now();
    let outcome = planner.solve(
        &problem,
        0,
        &Termination::with_timeout(Duration::from_millis(100)),
    );
    assert_eq!(outcome.status, Status::Timeout);
    assert!(started.elapsed() >= Duration::from_millis(100));
    assert_eq!(
        outcome.path.len() as u64,
        outcome.diagnostics.iterations + 1
    );
    assert_eq!(outcome.path[0], problem.start());
}

/// How long the thread whose `/proc` directory is `thread` has run on a CPU (the first
/// field of Linux's schedstat).
fn cpu_time(thread: &std::path::Path) -> Duration {
    let schedstat =
        std::fs::read_to_string(thread.join("schedstat")).expect("the thread's schedstat");
    Duration::from_nanos(
        schedstat
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap(),
    )
}

#[test]
fn a_cancel_flag_stops_the_planner_from_another_thread() {
    let (problem, planner) = endless();
    let flag = Arc::new(AtomicBool::new(false));
    // The flag goes up once this thread, which plans, has run 20 ms on a CPU since here:
    // setting up the run takes microseconds, so by then the planner is iterating, however
    // the host schedules it.
    let planning =
        std::path::Path::new("/proc").join(std::fs::read_link("/proc/thread-self").unwrap());
    let before = cpu_time(&planning);
    let raiser = {
        let flag = Arc::clone(&flag);
        std::thread::spawn(move || {
            let deadline = Instant::now() + Duration::from_secs(10);
            while cpu_time(&planning) - before < Duration::from_millis(20) {
                assert!(
                    Instant::now() < deadline,
                    "the planner did not run for 10 s"
                );
                std::thread::sleep(Duration::from_millis(1));
            }
            flag.store(true, Ordering::Relaxed);
        })
    };
    let termination = Termination::with_timeout(Duration::from_secs(30)).with_cancel_flag(flag);
    let outcome = planner.solve(&problem, 0, &termination);
    raiser.join().unwrap();
    assert_eq!(outcome.status, Status::Cancelled);
    assert!(outcome.diagnostics.iterations > 0);
}

#[test]
fn the_iteration_cap_ends_a_plan_that_cannot_converge() {
    let (problem, _) = endless();
    let params = ApfParams {
        tolerance: 1e-9,
        minimum_progress: 0.0,
        max_iterations: 250,
        ..ApfParams::default()
    };
    let outcome = ApfPlanner::new(params)
        .unwrap()
        .solve(&problem, 0, &Termination::unbounded());
    assert_eq!(outcome.status, Status::MaxIterations);
    assert_eq!(outcome.diagnostics.iterations, 250);
    assert_eq!(outcome.path.len(), 251);
}

#[test]
fn an_oscillating_arm_is_a_local_minimum_escaped_by_random_walks() {
    // With ε larger than two steps, every step pattern looks stalled: the planner must
    // walk, and once the walks run out, stop with local_minimum naming how many it made.
    let problem = course("map3-demo");
    let params = ApfParams {
        minimum_progress: 1.0,
        max_random_walks: 3,
        ..ApfParams::default()
    };
    let outcome = ApfPlanner::new(params)
        .unwrap()
        .solve(&problem, 0, &Termination::unbounded());
    assert_eq!(outcome.status, Status::LocalMinimum);
    assert_eq!(outcome.diagnostics.random_walks, 3);
    assert_eq!(
        outcome.summary(problem.checker().obstacles()),
        "stopped: local minimum after 3 random walks"
    );
    assert_path_is_free(&problem, &outcome);
}
