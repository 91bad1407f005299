//! The final dense check: many seeded plans through the whole pipeline (every planner,
//! built-in maps and generated scenes, both profiles, with and without the floor, 10 ms and
//! 1 ms samples) of which none is returned failing it, re-checked independently; and
//! trajectories made to break each rule, which it reports with the sample, the check and by
//! how much.

use crate::common::dense_check::plan::recheck_plan;
use crate::common::dense_check::problem::problem_check;
use crate::common::{SELF_COLLIDING, assert_within_robot_limits};
use panda_planner::api::{PlanJob, PlanResponse, RequestLimits, parse_plan_request, plan_job};
use panda_planner::config::ServeConfig;
use panda_planner::core::collision::LinkModel;
use panda_planner::core::pipeline;
use panda_planner::core::planner::{Hazard, PlanningProblem, Termination, ValidityChecker};
use panda_planner::core::robot::{JointLimits, JointVector, RobotProfile};
use panda_planner::core::scene::{BUILTIN_MAPS, Floor, Scene, builtin_map, course_pair};
use panda_planner::core::time_law::{CONTROL_PERIOD, MotionLimits};
use panda_planner::core::trajectory::final_check::{Failure, Quantity, Violation};
use panda_planner::core::trajectory::{Trajectory, final_check};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

fn random_in(limits: &panda_planner::core::robot::JointLimits, rng: &mut ChaCha8Rng) -> [f64; 7] {
    std::array::from_fn(|j| rng.random_range(limits.lower[j]..=limits.upper[j]))
}

/// A request body on a map (a built-in name or inline boxes) for one planner.
struct Round<'a> {
    map: Value,
    start: [f64; 7],
    goal: [f64; 7],
    seed: u64,
    planner: &'a str,
    robot: &'a str,
    floor: bool,
    sample_period: f64,
}

impl Round<'_> {
    fn request(&self) -> Value {
        json!({"map": self.map, "start": self.start, "goal": self.goal, "seed": self.seed,
               "planner": self.planner, "robot": self.robot, "floor": self.floor,
               "sample_period": self.sample_period, "timeout_ms": 2000})
    }
}

/// Boxes in a shell around the arm, like the planners' benchmark.
fn generated_boxes(rng: &mut ChaCha8Rng, count: usize) -> Value {
    let boxes: Vec<[f64; 6]> = (0..count)
        .map(|_| {
            let radius = rng.random_range(0.35..0.8);
            let angle = rng.random_range(-3.1..3.1);
            let (x, y, z) = (
                radius * f64::cos(angle),
                radius * f64::sin(angle),
                rng.random_range(0.0..0.9),
            );
            let side = rng.random_range(0.03..0.12);
            [x, y, z, x + side, y + side, z + side]
        })
        .collect();
    json!({ "boxes": boxes })
}

/// Checks a reached response's trajectory independently of the final check: the dense
/// re-check of the request and the response (every 1 ms command integrated from the
/// response's segments, the robot's backward differences, every segment at 0.5 mm of arm
/// motion, the reported clearances) and, when the response is sampled at 1 ms (what a robot
/// client streams), the response's own samples too, within the limits and free by the same
/// re-check.
fn recheck(job: &PlanJob, request: &Value, body: &Value, label: &str) {
    assert!(
        recheck_plan(request, body, &ServeConfig::for_tests().assets_dir),
        "a reached plan"
    );
    let trajectory = &body["trajectory"];
    let limits = &job.problem.robot().limits;
    if trajectory["sample_period"] == CONTROL_PERIOD {
        let returned: Vec<JointVector> = trajectory["samples"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| serde_json::from_value::<[f64; 7]>(s["position"].clone()).unwrap())
            .map(JointVector::from)
            .collect();
        assert_eq!(
            returned[0],
            job.problem.start(),
            "{label}: the samples' start"
        );
        let label = format!("{label}, returned 1 ms samples");
        assert_within_robot_limits(&label, &returned, limits);
        problem_check(&job.problem)
            .check_samples(&returned)
            .unwrap_or_else(|finding| panic!("{label}: {finding}"));
    }
}

const PLANNERS: [&str; 3] = ["apf", "rrt_connect", "auto"];

/// Plans, and of them reached, per planner of [`PLANNERS`].
#[derive(Debug, Default, Clone, Copy)]
struct Tally {
    plans: usize,
    reached: usize,
}

/// Checks one response of a round: a returned trajectory belongs to a reached plan whose
/// final check passed and passes the independent recheck; a plan that did not reach
/// returns none; no plan fails the check. Returns whether it reached.
fn assert_never_returned_failing(
    job: &PlanJob,
    request: &Value,
    response: &Value,
    robot: &str,
    label: &str,
) -> bool {
    let status = response["status"].as_str().unwrap();
    let check = &response["diagnostics"]["final_check"];
    assert_eq!(response["robot"], robot, "{label}");
    assert_ne!(
        status, "final_check_failed",
        "{label}: {}",
        response["message"]
    );
    if check["passed"] == false {
        assert!(
            status != "reached" && response["trajectory"].is_null(),
            "{label}: a failing check returned as {status}"
        );
    }
    if status != "reached" {
        assert!(
            response["trajectory"].is_null() && response["trajectory_error"].is_string(),
            "{label}: {status} returned a trajectory"
        );
        return false;
    }
    assert_eq!(check["passed"], true, "{label}");
    assert!(
        !response["trajectory"].is_null(),
        "{label}: {}",
        response["trajectory_error"]
    );
    recheck(job, request, response, label);
    true
}

#[test]
fn no_returned_trajectory_fails_the_final_check() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let mut tallies = [Tally::default(); PLANNERS.len()];
    let mut fine_sampled = 0;
    // Every (planner, profile, floor) combination in turn; the maps and 1 ms sampling
    // (every fifth round) cycle across them.
    for round in 0..600u64 {
        let planner = round as usize % PLANNERS.len();
        let robot = ["panda", "fr3"][(round / 3 % 2) as usize];
        let floor = round / 6 % 2 == 1;
        let sample_period = if round % 5 == 4 { CONTROL_PERIOD } else { 0.01 };
        let profile = RobotProfile::from_name(robot).unwrap();
        let block = (round / 12) as usize;
        let map = if block % 4 == 3 {
            generated_boxes(&mut rng, 10)
        } else {
            json!(BUILTIN_MAPS[block % BUILTIN_MAPS.len()].name)
        };
        let body = Round {
            map,
            start: random_in(&profile.limits, &mut rng),
            goal: random_in(&profile.limits, &mut rng),
            seed: round,
            planner: PLANNERS[planner],
            robot,
            floor,
            sample_period,
        }
        .request();
        let Ok(job) = plan_job(
            parse_plan_request(body.to_string().as_bytes()).unwrap(),
            &RequestLimits::default(),
        ) else {
            continue;
        };
        tallies[planner].plans += 1;
        let termination = Termination::with_timeout(job.timeout);
        let result = pipeline::run(&job, &termination, 1000);
        let response = serde_json::to_value(PlanResponse::new(&job, &result)).unwrap();
        let label = format!(
            "round {round} ({}, {robot}, floor {floor}, sample period {sample_period})",
            PLANNERS[planner]
        );
        if assert_never_returned_failing(&job, &body, &response, robot, &label) {
            tallies[planner].reached += 1;
            fine_sampled += usize::from(sample_period == CONTROL_PERIOD);
        }
    }
    // Measured (this build, seed 8): 377 plans ran of 600 rounds (the others' start or goal
    // is refused); apf reached 24 of 149 (16 %: random pairs leave the potential field in
    // local minima), rrt_connect 105 of 105 and auto 123 of 123; 55 reached plans were
    // sampled at 1 ms; 5.6 s in release. The floors are half of that, or less.
    let plans: usize = tallies.iter().map(|t| t.plans).sum();
    assert!(plans >= 250, "{plans} plans ran: {tallies:?}");
    for ((name, tally), percent) in PLANNERS.iter().zip(tallies).zip([8, 50, 50]) {
        assert!(
            tally.plans >= 50 && tally.reached * 100 >= percent * tally.plans,
            "{name}: {} of {} plans reached, fewer than {percent} %",
            tally.reached,
            tally.plans
        );
    }
    assert!(
        fine_sampled >= 25,
        "{fine_sampled} reached plans sampled at 1 ms"
    );
}

fn trajectory_through(waypoints: &[[f64; 7]], limits: &MotionLimits) -> Trajectory {
    let path: Vec<JointVector> = waypoints.iter().map(|&w| w.into()).collect();
    Trajectory::new(&path, limits)
}

fn checker(scene: Scene, start: [f64; 7], profile: RobotProfile) -> ValidityChecker {
    let problem = PlanningProblem::new(
        profile,
        scene,
        LinkModel::CAPSULES,
        start.into(),
        start.into(),
    )
    .unwrap();
    problem.checker().clone()
}

#[test]
fn a_trajectory_through_a_box_fails_at_the_first_sample_in_contact() {
    // The map1 course pair: the straight motion crosses the plate (notes §5).
    let pair = course_pair("map1-demo").unwrap();
    let scene = builtin_map("map1").unwrap().scene();
    let (above, below) = (pair.start, pair.goal);
    let panda = RobotProfile::panda();
    let checker = checker(scene, above, panda.clone());
    let trajectory = trajectory_through(&[above, below], &MotionLimits::streaming(&panda.limits));
    let check = final_check(&trajectory, &checker, &panda.limits);
    let failure = check.failure.expect("the plate is in the way");
    let Violation::Collision(Hazard::Box(contact)) = failure.violation else {
        panic!("{failure:?}");
    };
    assert_eq!((failure.check(), contact.obstacle), ("collision", 0));
    assert!(failure.excess() >= 0.0);
    let before = trajectory
        .at((failure.sample - 1) as f64 * CONTROL_PERIOD)
        .position;
    assert!(
        checker.check_state(&before).is_free(),
        "the sample before is free"
    );
    assert!(
        failure
            .describe(checker.obstacles())
            .to_string()
            .contains(&format!(
                "sample {} (t = {:.3} s): the arm touches box 0 (link ",
                failure.sample,
                failure.t()
            ))
    );
    // The check runs on after the failure: the deepest contact is later, inside the plate,
    // and it is the smallest clearance over every sample.
    let deepest = (0..check.samples)
        .map(|k| {
            let q = trajectory.at(k as f64 * CONTROL_PERIOD).position;
            (checker.check_state(&q).clearance.unwrap().distance, k)
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap();
    let reported = check.min_clearance.unwrap();
    assert_eq!((reported.value.distance, reported.sample), deepest);
    assert!(
        reported.sample > failure.sample,
        "{deepest:?} after {failure:?}"
    );
}

#[test]
fn a_panda_timed_trajectory_breaks_the_fr3_velocity_limit_and_says_by_how_much() {
    // Inside both profiles' ranges; timed for the Panda, checked as the FR3.
    let start = [-0.5, 0.2, 0.3, -2.0, 0.1, 1.8, 0.5];
    let goal = [0.6, -0.9, -0.4, -1.5, 0.3, 2.4, -0.3];
    let (panda, fr3) = (RobotProfile::panda(), RobotProfile::fr3());
    let trajectory = trajectory_through(&[start, goal], &MotionLimits::streaming(&panda.limits));
    let check = final_check(
        &trajectory,
        &checker(Scene::default(), start, fr3.clone()),
        &fr3.limits,
    );
    let failure = check
        .failure
        .expect("the Panda moves faster than the FR3 may");
    let (quantity, joint, value, limit) = broken_limit(&failure, "Panda-timed under FR3");
    assert!(
        matches!(quantity, Quantity::Velocity | Quantity::Acceleration),
        "{failure:?}"
    );
    assert_eq!(
        limit,
        if quantity == Quantity::Velocity {
            fr3.limits.velocity[joint - 1]
        } else {
            10.0
        }
    );
    assert!(value.abs() > limit && (failure.excess() - (value.abs() - limit)).abs() < 1e-12);
    // Timed for the FR3 it passes.
    let timed = trajectory_through(&[start, goal], &MotionLimits::streaming(&fr3.limits));
    assert!(
        final_check(
            &timed,
            &checker(Scene::default(), start, fr3.clone()),
            &fr3.limits
        )
        .passed()
    );
}

/// The limit a failed check broke: which quantity, the 1-based joint, the value and the
/// limit; panics (naming `label`) when the failure was a collision.
fn broken_limit(failure: &Failure, label: &str) -> (Quantity, usize, f64, f64) {
    match failure.violation {
        Violation::Limit {
            quantity,
            joint,
            value,
            limit,
        } => (quantity, joint, value, limit),
        Violation::Collision(_) => panic!("{label}: expected a limit, got {failure:?}"),
    }
}

/// `profile`'s limits with every limit of one kind multiplied by `factor`.
fn limits_with(profile: &RobotProfile, kind: Quantity, factor: f64) -> JointLimits {
    let mut limits = profile.limits;
    let values = match kind {
        Quantity::Velocity => &mut limits.velocity,
        Quantity::Acceleration => &mut limits.acceleration,
        Quantity::Jerk => &mut limits.jerk,
        Quantity::Position => panic!("no rate limit"),
    };
    values.iter_mut().for_each(|v| *v *= factor);
    limits
}

/// The first 1 ms sample, joint and rate that break `limits`, found without the checker:
/// backward differences of the samples, the robot at rest at the start before them and
/// holding the end for three cycles after; at a sample the joints in order and, per joint,
/// velocity, acceleration, jerk (the order the final check reports in).
fn first_rate_excess(
    trajectory: &Trajectory,
    limits: &JointLimits,
) -> (usize, &'static str, usize, f64) {
    let samples = (trajectory.duration() / CONTROL_PERIOD - 1e-9).ceil() as usize + 1;
    let q: Vec<JointVector> = (0..samples)
        .map(|k| trajectory.at(k as f64 * CONTROL_PERIOD).position)
        .collect();
    let at = |k: isize| q[k.clamp(0, samples as isize - 1) as usize];
    let v = |k: isize| (at(k) - at(k - 1)) / CONTROL_PERIOD;
    let a = |k: isize| (v(k) - v(k - 1)) / CONTROL_PERIOD;
    for k in 0..(samples + 3) as isize {
        let jerk = (a(k) - a(k - 1)) / CONTROL_PERIOD;
        for j in 0..7 {
            for (name, value, limit) in [
                ("velocity", v(k)[j], limits.velocity[j]),
                ("acceleration", a(k)[j], limits.acceleration[j]),
                ("jerk", jerk[j], limits.jerk[j]),
            ] {
                if value.abs() > limit {
                    return (k as usize, name, j + 1, value);
                }
            }
        }
    }
    panic!("no rate beyond the limits");
}

/// Times the straight motion between two configurations inside both profiles' ranges with
/// one kind of limit of each profile multiplied by `factor`, and checks it against the
/// profile: the check named `kind` fails first, at the sample and joint the robot's own
/// differences break first, naming the profile's limit and a positive excess.
fn assert_too_fast_fails_on(kind: Quantity, factor: f64) {
    let start = [-0.5, 0.2, 0.3, -2.0, 0.1, 1.8, 0.5];
    let goal = [0.6, -0.9, -0.4, -1.5, 0.3, 2.4, -0.3];
    for profile in RobotProfile::all() {
        let label = format!("{} x{factor} on {}", kind.as_str(), profile.name);
        let too_fast = MotionLimits::streaming(&limits_with(&profile, kind, factor));
        let trajectory = trajectory_through(&[start, goal], &too_fast);
        let free = checker(Scene::default(), start, profile.clone());
        let check = final_check(&trajectory, &free, &profile.limits);
        let failure = check.failure.unwrap_or_else(|| panic!("{label}: passed"));
        let (quantity, joint, value, limit) = broken_limit(&failure, &label);
        assert_eq!(failure.check(), kind.as_str(), "{label}: {failure:?}");
        assert_eq!(quantity, kind, "{label}: {failure:?}");
        let (sample, name, first_joint, first_value) =
            first_rate_excess(&trajectory, &profile.limits);
        assert_eq!(
            (failure.sample, failure.check(), joint, value),
            (sample, name, first_joint, first_value),
            "{label}: the first sample the robot would refuse"
        );
        let profile_limit = match kind {
            Quantity::Acceleration => profile.limits.acceleration[joint - 1],
            _ => profile.limits.jerk[joint - 1],
        };
        assert_eq!(limit, profile_limit, "{label}: the profile's limit");
        assert!(
            failure.sample > 0 && failure.excess() > 0.0,
            "{label}: {failure:?}"
        );
        assert!(
            (failure.excess() - (value.abs() - limit)).abs() < 1e-9,
            "{label}: {failure:?}"
        );
        let text = failure.describe(free.obstacles()).to_string();
        assert!(
            text.starts_with(&format!(
                "sample {} (t = {:.3} s): joint {joint} {} ",
                failure.sample,
                failure.t(),
                kind.as_str()
            )),
            "{label}: {text}"
        );
        // Timed within the profile's own limits the same motion passes.
        let timed = trajectory_through(&[start, goal], &MotionLimits::streaming(&profile.limits));
        let check = final_check(
            &timed,
            &checker(Scene::default(), start, profile.clone()),
            &profile.limits,
        );
        assert!(check.passed(), "{label}: {:?}", check.failure);
    }
}

#[test]
fn a_trajectory_timed_with_three_times_the_jerk_fails_on_jerk_naming_joint_sample_and_excess() {
    // Velocity and acceleration at the profile's: only the jerk can break. Measured: the
    // Panda's joint 2 (the slowest to accelerate for this motion) at sample 2, 5138 rad/s³
    // against 3750; the FR3's joint 1 at sample 2, 6851 against 5000.
    assert_too_fast_fails_on(Quantity::Jerk, 3.0);
}

#[test]
fn a_trajectory_timed_with_twice_the_acceleration_fails_on_acceleration_naming_joint_sample_and_excess()
 {
    // Velocity and jerk at the profile's: the jerk-limited ramps stay within the jerk limit.
    // Measured: the Panda's joint 2 at sample 4, -11.25 rad/s² against 7.5; the FR3's joint 1
    // at sample 4, 15.0 against 10.
    assert_too_fast_fails_on(Quantity::Acceleration, 2.0);
}

#[test]
fn a_waypoint_outside_the_fr3_range_fails_on_position_naming_the_joint() {
    let start = [-0.5, 0.2, 0.3, -2.0, 0.1, 1.8, 0.5];
    let low_wrist = [-0.5, 0.2, 0.3, -2.0, 0.1, 0.5, 0.5];
    let (panda, fr3) = (RobotProfile::panda(), RobotProfile::fr3());
    let trajectory = trajectory_through(&[start, low_wrist], &MotionLimits::streaming(&fr3.limits));
    let check = final_check(
        &trajectory,
        &checker(Scene::default(), start, panda),
        &fr3.limits,
    );
    let failure = check.failure.unwrap();
    assert_eq!(failure.check(), "position");
    let (_, joint, _, limit) = broken_limit(&failure, "outside the FR3 range");
    assert_eq!((joint, limit), (6, 0.8521));
    // The first sample past the limit, at most one cycle of the FR3's joint-6 velocity beyond.
    let step = fr3.limits.velocity[5] * CONTROL_PERIOD;
    assert!(
        failure.sample > 0 && failure.excess() > 0.0 && failure.excess() <= step,
        "{failure:?}"
    );
}

#[test]
fn self_collision_and_the_floor_fail_the_check_too() {
    let panda = RobotProfile::panda();
    let free = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let limits = MotionLimits::streaming(&panda.limits);
    let into_itself = trajectory_through(&[free, SELF_COLLIDING], &limits);
    let check = final_check(
        &into_itself,
        &checker(Scene::default(), free, panda.clone()),
        &panda.limits,
    );
    assert_eq!(check.failure.unwrap().check(), "self_collision");
    let low = [0.0, 1.2, 0.0, -1.0, 0.0, 2.0, 0.785];
    let floored = Scene::default().with_floor(Some(Floor::COURSE));
    let check = final_check(
        &trajectory_through(&[free, low], &limits),
        &checker(floored, free, panda.clone()),
        &panda.limits,
    );
    let failure = check.failure.unwrap();
    assert_eq!(failure.check(), "floor", "{failure:?}");
    assert!(check.min_floor_clearance.unwrap().value.distance <= 0.0);
}

#[test]
fn a_passing_check_names_the_closest_pair_along_the_whole_trajectory() {
    let scene = builtin_map("map3").unwrap().scene();
    let start = [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707];
    let goal = [-1.6, 0.3, 0.7, -1.7, -0.2, 1.9, 0.707];
    let panda = RobotProfile::panda();
    let checker = checker(scene, start, panda.clone());
    let trajectory = trajectory_through(&[start, goal], &MotionLimits::streaming(&panda.limits));
    let check = final_check(&trajectory, &checker, &panda.limits);
    assert!(check.passed(), "{:?}", check.failure);
    let closest = check.min_clearance.unwrap();
    let brute = (0..check.samples)
        .map(|k| {
            checker
                .check_state(&trajectory.at(k as f64 * CONTROL_PERIOD).position)
                .clearance
                .unwrap()
                .distance
        })
        .fold(f64::INFINITY, f64::min);
    assert_eq!(closest.value.distance, brute);
    assert_eq!(closest.t(), closest.sample as f64 * CONTROL_PERIOD);
    assert_eq!(
        check.samples,
        (trajectory.duration() / CONTROL_PERIOD - 1e-9).ceil() as usize + 1
    );
}
