//! The trajectory contract, over many seeded plans on the built-in maps: the samples,
//! differentiated at 1 ms by backward differences as the robot does, never exceed a position,
//! velocity, acceleration or jerk limit; no sample touches an obstacle; the trajectory starts
//! at the start and ends at the goal.

use crate::common;
use panda_planner::core::collision::LinkModel;
use panda_planner::core::planner::apf::{ApfParams, ApfPlanner};
use panda_planner::core::planner::{PlanningProblem, Status, Termination};
use panda_planner::core::robot::{DOF, JointLimits, JointVector, RobotProfile};
use panda_planner::core::scene::builtin_map;
use panda_planner::core::time_law::Scaling;
use panda_planner::core::trajectory::{TimedPath, TrajectoryOptions};

use crate::common::assert_within_robot_limits;
use crate::common::dense_check::problem::recheck_trajectory;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const MAP3_START: [f64; 7] = [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707];
const MAP3_GOAL: [f64; 7] = [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707];

/// A plan that reached its goal, with what is needed to check its trajectory.
struct ReachedPlan {
    label: String,
    problem: PlanningProblem,
    path: Vec<JointVector>,
    seed: u64,
}

fn plan(map: &str, start: JointVector, goal: JointVector, seed: u64) -> Option<ReachedPlan> {
    let scene = builtin_map(map).unwrap().scene();
    let problem = PlanningProblem::new(
        RobotProfile::panda(),
        scene,
        LinkModel::default(),
        start,
        goal,
    )
    .ok()?;
    let planner = ApfPlanner::new(ApfParams::default()).unwrap();
    let outcome = planner.solve(&problem, seed, &Termination::unbounded());
    (outcome.status == Status::Reached).then(|| ReachedPlan {
        label: format!("{map} seed {seed} start {start:?} goal {goal:?}"),
        problem,
        path: outcome.path,
        seed,
    })
}

fn random_configuration(rng: &mut ChaCha8Rng, limits: &JointLimits) -> JointVector {
    JointVector::from_fn(|j, _| rng.random_range(limits.lower[j]..=limits.upper[j]))
}

/// A goal up to `reach` rad per joint from `start`, inside the limits.
fn nearby_configuration(
    rng: &mut ChaCha8Rng,
    start: &JointVector,
    reach: f64,
    limits: &JointLimits,
) -> JointVector {
    let mut goal = JointVector::from_fn(|j, _| start[j] + rng.random_range(-reach..=reach));
    limits.clamp(&mut goal);
    goal
}

/// The map3 course pair when it reaches, and seeded random pairs on every built-in map
/// (anywhere in the joint ranges, and goals within 1 rad per joint of their start, which the
/// potential field reaches more often), kept when they reach: up to `per_map` per map.
fn reached_plans(per_map: usize) -> Vec<ReachedPlan> {
    let mut plans: Vec<ReachedPlan> = (0..4)
        .find_map(|seed| plan("map3", MAP3_START.into(), MAP3_GOAL.into(), seed))
        .into_iter()
        .collect();
    let limits = RobotProfile::panda().limits;
    for (m, map) in ["map1", "map2", "map3", "map4", "map5", "emptyMap"]
        .into_iter()
        .enumerate()
    {
        let mut rng = ChaCha8Rng::seed_from_u64(1000 + m as u64);
        let mut kept = 0;
        for attempt in 0..per_map * 25 {
            if kept == per_map {
                break;
            }
            let start = random_configuration(&mut rng, &limits);
            let goal = if attempt % 2 == 0 {
                random_configuration(&mut rng, &limits)
            } else {
                nearby_configuration(&mut rng, &start, 1.0, &limits)
            };
            if let Some(reached) = plan(map, start, goal, attempt as u64) {
                plans.push(reached);
                kept += 1;
            }
        }
        assert!(kept > 0, "{map}: no random pair reached");
    }
    plans
}

#[test]
fn sampled_trajectories_stay_within_the_robots_limits_and_clear_of_obstacles() {
    let plans = reached_plans(4);
    assert!(plans.len() >= 12, "only {} plans reached", plans.len());
    let limits = RobotProfile::panda().limits;
    for plan in &plans {
        let checker = plan.problem.checker();
        let timed = TimedPath::new(
            &plan.path,
            checker,
            &limits,
            &TrajectoryOptions::default(),
            plan.seed,
            &Termination::unbounded(),
        )
        .unwrap_or_else(|e| panic!("{}: {e}", plan.label));
        let samples: Vec<_> = timed.trajectory.commands().unwrap().collect();
        let positions: Vec<JointVector> = samples.iter().map(|s| s.position).collect();
        eprintln!(
            "{}: {} path rows -> {} waypoints, {:.3} s, {} samples",
            plan.label,
            plan.path.len(),
            timed.trajectory.waypoints().len(),
            timed.trajectory.duration(),
            samples.len()
        );
        assert_eq!(positions[0], plan.problem.start(), "{}", plan.label);
        assert!(
            (positions[positions.len() - 1] - plan.problem.goal()).norm() < 1e-9,
            "{}",
            plan.label
        );
        let last = samples.last().unwrap();
        assert_eq!((last.velocity.norm(), last.acceleration.norm()), (0.0, 0.0));
        assert_within_robot_limits(&plan.label, &positions, &limits);
        for (k, q) in positions.iter().enumerate() {
            let state = checker.check_state(q);
            assert!(
                state.is_free(),
                "{}: sample {k} touches box {:?}",
                plan.label,
                state.clearance
            );
        }
    }
}

/// A path on map1 whose direct start–goal motion crosses the 6.35 mm plate, going around it
/// through a via configuration instead, in 0.02 rad steps like a planner's path. Found by a
/// seeded search.
fn detour_around_the_plate() -> (PlanningProblem, Vec<JointVector>) {
    common::detours::map1_detours(1).remove(0)
}

#[test]
fn shortcuts_never_cut_through_map1s_plate() {
    let (problem, path) = detour_around_the_plate();
    let checker = problem.checker();
    let limits = RobotProfile::panda().limits;
    let timed = TimedPath::new(
        &path,
        checker,
        &limits,
        &TrajectoryOptions::default(),
        7,
        &Termination::unbounded(),
    )
    .unwrap();
    let waypoints = timed.trajectory.waypoints();
    assert!(
        waypoints.len() >= 3,
        "the direct motion is blocked, so a detour remains: {waypoints:?}"
    );
    assert!(
        waypoints.len() < path.len() / 10,
        "{} of {} rows kept",
        waypoints.len(),
        path.len()
    );
    let length = |p: &[JointVector]| p.windows(2).map(|w| (w[1] - w[0]).norm()).sum::<f64>();
    assert!(length(waypoints) <= length(&path) + 1e-9);
    for w in waypoints.windows(2) {
        assert!(
            checker
                .check_motion(&checker.check_state(&w[0]), &w[1])
                .is_ok()
        );
    }
    let positions: Vec<JointVector> = timed
        .trajectory
        .commands()
        .unwrap()
        .map(|s| s.position)
        .collect();
    assert_within_robot_limits("map1 detour", &positions, &limits);
    recheck_trajectory("map1 detour", &problem, &timed.trajectory);
}

#[test]
fn the_same_seed_gives_the_same_trajectory() {
    let (problem, path) = detour_around_the_plate();
    let checker = problem.checker();
    let limits = RobotProfile::panda().limits;
    let options = TrajectoryOptions::default();
    let first = TimedPath::new(
        &path,
        checker,
        &limits,
        &options,
        3,
        &Termination::unbounded(),
    )
    .unwrap();
    let again = TimedPath::new(
        &path,
        checker,
        &limits,
        &options,
        3,
        &Termination::unbounded(),
    )
    .unwrap();
    assert_eq!(first, again);
}

#[test]
fn scaling_factors_bound_the_peaks_and_slow_the_motion() {
    let (problem, path) = detour_around_the_plate();
    let checker = problem.checker();
    let limits = RobotProfile::panda().limits;
    let full = TimedPath::new(
        &path,
        checker,
        &limits,
        &TrajectoryOptions::default(),
        0,
        &Termination::unbounded(),
    )
    .unwrap();
    let scaling = Scaling {
        velocity: 0.3,
        acceleration: 0.2,
    };
    let options = TrajectoryOptions {
        scaling,
        sample_period: Some(0.004),
    };
    let slow = TimedPath::new(
        &path,
        checker,
        &limits,
        &options,
        0,
        &Termination::unbounded(),
    )
    .unwrap();
    assert_eq!(
        slow.trajectory.waypoints(),
        full.trajectory.waypoints(),
        "scaling does not change the path"
    );
    // Every regime slows by at least 0.2^(-1/3), the jerk-limited one's factor.
    let (slow_duration, full_duration) = (slow.trajectory.duration(), full.trajectory.duration());
    assert!(slow_duration >= full_duration * 0.2f64.powf(-1.0 / 3.0));
    assert!(full.sampled.is_none(), "no samples unless asked for");
    let peaks = slow.trajectory.peaks();
    for j in 0..DOF {
        assert!(
            peaks.velocity[j] <= 0.3 * limits.velocity[j],
            "joint {}",
            j + 1
        );
        assert!(
            peaks.acceleration[j] <= 0.2 * limits.acceleration[j],
            "joint {}",
            j + 1
        );
        assert!(peaks.jerk[j] <= 0.2 * limits.jerk[j], "joint {}", j + 1);
    }
    let times: Vec<f64> = slow.sampled.unwrap().samples.iter().map(|s| s.t).collect();
    assert!(
        times
            .windows(2)
            .all(|w| ((w[1] - w[0]) - 0.004).abs() < 1e-12)
    );
    let end = *times.last().unwrap();
    assert!(end >= slow_duration && end < slow_duration + 0.004);
}
