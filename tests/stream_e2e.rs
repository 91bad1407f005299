//! End to end: the planning service on a loopback port, and the real `panda-stream` binary
//! streaming its plans into the simulated Panda; signals mid-motion; a broken trajectory;
//! the plan response's trajectory over HTTP.

use crate::common::panda_stream::{joints, panda_stream};
use crate::common::service::Service;
use crate::common::{
    GOAL, START, VIA, assert_within_robot_limits, distance_to_polyline, panda_with, plan_through,
};
use panda_planner::api::trajectory::TrajectoryReport;
use panda_planner::core::collision::LinkModel;
use panda_planner::core::planner::PlanningProblem;
use panda_planner::core::robot::{JointLimits, JointVector, RobotProfile};
use panda_planner::core::scene::{COURSE_PAIRS, builtin_map};
use panda_planner_client::plan::ReceivedPlan;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Stdio};

/// A file in this test run's own temporary folder; each test removes its files once its
/// checks pass, and leaves them for a look when they fail.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("panda-stream-e2e-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A pair the service plans to `reached`: map, start, goal, seed.
#[derive(Debug, Clone)]
struct Reached {
    label: String,
    map: &'static str,
    start: [f64; 7],
    goal: [f64; 7],
    seed: u64,
}

fn reaches(
    service: &Service,
    map: &'static str,
    start: [f64; 7],
    goal: [f64; 7],
    seed: u64,
) -> bool {
    let (status, body) =
        service.plan(&json!({"map": map, "start": start, "goal": goal, "seed": seed}));
    status == 200 && body["status"] == "reached"
}

/// `panda-stream --json` fetching `pair` from `service` (with its seed) and streaming it to
/// the simulator in dry-run mode, logging every command to `log` as NDJSON.
fn stream_to_simulator(
    service: &Service,
    pair: &Reached,
    log: &std::path::Path,
) -> std::process::Output {
    Command::new(panda_stream())
        .args([
            "--server",
            &service.url(),
            "--backend",
            "sim",
            "--map",
            pair.map,
            "--json",
        ])
        .arg(format!("--start={}", joints(&pair.start)))
        .arg(format!("--goal={}", joints(&pair.goal)))
        .args([
            "--seed",
            &pair.seed.to_string(),
            "--format",
            "ndjson",
            "--dry-run",
        ])
        .arg(log)
        .output()
        .unwrap()
}

/// The course pairs the service reaches (a few seeds each); while fewer than `wanted` do,
/// seeded random pairs on the built-in maps that it reaches.
fn reached_pairs(service: &Service, wanted: usize) -> Vec<Reached> {
    let mut found = Vec::new();
    for pair in &COURSE_PAIRS {
        if let Some(seed) =
            (0..3).find(|&seed| reaches(service, pair.map, pair.start, pair.goal, seed))
        {
            found.push(Reached {
                label: pair.name.into(),
                map: pair.map,
                start: pair.start,
                goal: pair.goal,
                seed,
            });
        }
    }
    let limits = RobotProfile::panda().limits;
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let maps = ["map1", "map2", "map3", "map4", "map5"];
    for attempt in 0..400 {
        if found.len() >= wanted {
            break;
        }
        let map = maps[attempt % maps.len()];
        let start: [f64; 7] =
            std::array::from_fn(|j| rng.random_range(limits.lower[j]..=limits.upper[j]));
        let goal: [f64; 7] = std::array::from_fn(|j| {
            (start[j] + rng.random_range(-1.0..=1.0)).clamp(limits.lower[j], limits.upper[j])
        });
        let valid = PlanningProblem::new(
            RobotProfile::panda(),
            builtin_map(map).unwrap().scene(),
            LinkModel::default(),
            start.into(),
            goal.into(),
        )
        .is_ok();
        if valid && reaches(service, map, start, goal, attempt as u64) {
            found.push(Reached {
                label: format!("{map} random pair {attempt}"),
                map,
                start,
                goal,
                seed: attempt as u64,
            });
        }
    }
    found
}

/// The positions of an NDJSON command log.
fn logged_positions(file: &PathBuf) -> Vec<JointVector> {
    std::fs::read_to_string(file)
        .unwrap()
        .lines()
        .map(|line| {
            let command: Value = serde_json::from_str(line).unwrap();
            let q: Vec<f64> = serde_json::from_value(command["position"].clone()).unwrap();
            JointVector::from_column_slice(&q)
        })
        .collect()
}

fn report(stdout: &[u8]) -> Value {
    serde_json::from_slice(stdout).unwrap_or_else(|e| {
        panic!(
            "not a JSON report ({e}): {}",
            String::from_utf8_lossy(stdout)
        )
    })
}

/// `panda-stream --json` exited 1 with a `refused` report whose message contains `because`.
fn assert_refused(code: Option<i32>, r: &Value, because: &str) {
    assert_eq!(
        (code, r["outcome"].as_str()),
        (Some(1), Some("refused")),
        "{r}"
    );
    let message = r["message"].as_str().unwrap();
    assert!(message.contains(because), "{r}");
}

#[test]
fn panda_stream_takes_the_services_plans_to_the_goal_in_the_simulator() {
    let service = Service::start();
    let pairs = reached_pairs(&service, 3);
    assert!(
        pairs.len() >= 3,
        "only {} pairs reach: {pairs:?}",
        pairs.len()
    );
    let limits = RobotProfile::panda().limits;
    for pair in pairs.iter().take(4) {
        let log = scratch(&format!("{}.ndjson", pair.label.replace(' ', "-")));
        let output = stream_to_simulator(&service, pair, &log);
        let r = report(&output.stdout);
        assert_eq!(output.status.code(), Some(0), "{}: {r}", pair.label);
        assert_eq!(r["outcome"], "reached", "{}", pair.label);
        assert!(r["final_error"].as_f64().unwrap() < 1e-9);
        assert!(r["late_cycles"].is_u64() && r["worst_cycle_ms"].as_f64().unwrap() > 0.0);
        let sent = logged_positions(&log);
        assert_eq!(sent.len() as u64, r["commands_sent"].as_u64().unwrap());
        // JSON carries the numbers to within an ulp.
        assert!(
            (sent[0] - JointVector::from(pair.start)).norm() < 1e-12,
            "{}",
            pair.label
        );
        assert!(
            (sent[sent.len() - 1] - JointVector::from(pair.goal)).norm() < 1e-9,
            "{}",
            pair.label
        );
        assert_within_robot_limits(&pair.label, &sent, &limits);
        let problem = PlanningProblem::new(
            RobotProfile::panda(),
            builtin_map(pair.map).unwrap().scene(),
            LinkModel::default(),
            pair.start.into(),
            pair.goal.into(),
        )
        .unwrap();
        let checker = problem.checker();
        assert!(
            sent.iter().all(|q| checker.check_state(q).is_free()),
            "{}: a command touches a box",
            pair.label
        );
        std::fs::remove_file(&log).unwrap();
    }
}

/// The commands the real `panda-stream` sends the simulator for a plan it fetched in the
/// default, sample-free form are bit for bit the 1 ms samples the service evaluates for the
/// same request with `sample_period` 0.001: the command stream its final check approved
/// (`diagnostics.final_check.samples` of them).
#[test]
fn panda_stream_sends_bit_for_bit_the_commands_the_final_check_approved() {
    let service = Service::start();
    let pair = reached_pairs(&service, 1)
        .into_iter()
        .next()
        .expect("a pair reaches");
    let log = scratch("bit-for-bit.ndjson");
    let output = stream_to_simulator(&service, &pair, &log);
    let r = report(&output.stdout);
    assert_eq!(r["outcome"], "reached", "{}: {r}", pair.label);
    let sent = logged_positions(&log);

    let request = json!({"map": pair.map, "start": pair.start, "goal": pair.goal,
                         "seed": pair.seed, "sample_period": 0.001});
    let (status, sampled) = service.plan(&request);
    assert_eq!((status, sampled["status"].as_str()), (200, Some("reached")));
    let served: Vec<JointVector> = sampled["trajectory"]["samples"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let q: [f64; 7] = serde_json::from_value(s["position"].clone()).unwrap();
            JointVector::from(q)
        })
        .collect();
    let checked = sampled["diagnostics"]["final_check"]["samples"]
        .as_u64()
        .unwrap();
    assert_eq!(
        (sent.len(), served.len()),
        (checked as usize, checked as usize),
        "{}",
        pair.label
    );
    if let Some(k) = (0..sent.len()).find(|&k| sent[k] != served[k]) {
        panic!(
            "{}: command {k} is {:?}, the approved sample {:?}",
            pair.label, sent[k], served[k]
        );
    }
    // The default answer carries no samples, only what defines the motion.
    let (_, compact) = service.plan(&json!({"map": pair.map, "start": pair.start,
                                            "goal": pair.goal, "seed": pair.seed}));
    assert_eq!(compact["trajectory"]["samples"], Value::Null);
    assert_eq!(compact["trajectory"]["sample_period"], Value::Null);
    assert_eq!(
        compact["trajectory"]["segments"],
        sampled["trajectory"]["segments"]
    );
    std::fs::remove_file(&log).unwrap();
}

/// A lab's scene as a MoveIt collision-object file: panda-stream plans among it through the
/// service and every command it sends keeps clear of the objects.
#[test]
fn panda_stream_plans_among_moveit_collision_objects_from_a_file() {
    let service = Service::start();
    let document = json!({ "collision_objects": [{
        "header": { "frame_id": "world" }, "id": "can",
        "pose": { "position": { "x": 0.76, "y": 0.0, "z": 0.45 }, "orientation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0 } },
        "primitives": [{ "type": "CYLINDER", "dimensions": [0.2, 0.04] }, { "type": 1, "dimensions": [0.3, 0.2, 0.3] }],
        "primitive_poses": [
            { "position": { "x": 0.0, "y": 0.0, "z": 0.0 } },
            { "position": { "x": -0.34, "y": 0.0, "z": -0.25 },
              "orientation": { "x": 0.0, "y": 0.0, "z": 0.258_819_045_102_520_8, "w": 0.965_925_826_289_068_3 } }]
    }]});
    let scene_file = scratch("cell.json");
    std::fs::write(&scene_file, document.to_string()).unwrap();
    let log = scratch("cell.ndjson");
    let (start, goal) = (
        [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707],
        [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707],
    );
    let output = Command::new(panda_stream())
        .args(["--server", &service.url(), "--backend", "sim", "--map"])
        .arg(&scene_file)
        .arg("--json")
        .arg(format!("--start={}", joints(&start)))
        .arg(format!("--goal={}", joints(&goal)))
        .args(["--format", "ndjson", "--dry-run"])
        .arg(&log)
        .output()
        .unwrap();
    let r = report(&output.stdout);
    assert_eq!(output.status.code(), Some(0), "{r}");
    assert_eq!(r["outcome"], "reached", "{r}");
    let sent = logged_positions(&log);
    let map: panda_planner::api::map::MapSpec = serde_json::from_value(document).unwrap();
    let scene = panda_planner::api::convert::scene(&map, 10).unwrap();
    let problem = PlanningProblem::new(
        RobotProfile::panda(),
        scene,
        LinkModel::default(),
        start.into(),
        goal.into(),
    )
    .unwrap();
    let checker = problem.checker();
    assert!(
        sent.iter().all(|q| checker.check_state(q).is_free()),
        "a command touches an object"
    );
    std::fs::remove_file(&log).unwrap();
    std::fs::remove_file(&scene_file).unwrap();
}

fn write_plan(name: &str, plan: &ReceivedPlan) -> PathBuf {
    let file = scratch(name);
    let document =
        json!({"status": plan.status, "message": plan.message, "trajectory": plan.trajectory});
    std::fs::write(&file, serde_json::to_vec(&document).unwrap()).unwrap();
    file
}

#[test]
fn a_broken_trajectory_is_refused_by_the_simulator_with_the_robots_error() {
    let broken = write_plan(
        "broken.json",
        &plan_through(&[START, VIA, GOAL], &panda_with("acceleration", 2.0)),
    );
    let output = Command::new(panda_stream())
        .args(["--backend", "sim", "--json", "--plan"])
        .arg(&broken)
        .output()
        .unwrap();
    let r = report(&output.stdout);
    assert_eq!(output.status.code(), Some(1), "{r}");
    assert_eq!(r["outcome"], "robot_error");
    assert_eq!(
        r["robot_errors"],
        json!(["joint_motion_generator_velocity_discontinuity"])
    );
    assert!(r["message"].as_str().unwrap().contains("joint 1"), "{r}");
    std::fs::remove_file(&broken).unwrap();
}

#[test]
fn a_start_offset_of_1e_3_rad_is_refused_before_anything_moves() {
    let plan = write_plan(
        "good.json",
        &plan_through(&[START, GOAL], &RobotProfile::panda().limits),
    );
    let mut away = START;
    away[1] += 1e-3;
    let output = Command::new(panda_stream())
        .args(["--backend", "sim", "--plan"])
        .arg(&plan)
        .arg(format!("--sim-start={}", joints(&away)))
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&output.stdout);
    assert_eq!(output.status.code(), Some(1), "{text}");
    assert!(text.contains("outcome:        refused"), "{text}");
    assert!(
        text.contains("joint 2 is 0.001000 rad from the trajectory's start"),
        "{text}"
    );
    assert!(text.contains("commands sent:  0"), "{text}");
    std::fs::remove_file(&plan).unwrap();
}

#[test]
fn a_plan_made_for_another_profile_is_refused_and_streams_to_a_robot_of_its_profile() {
    let waypoints = [
        [-0.5, 0.2, 0.3, -2.0, 0.1, 1.8, 0.5],
        [0.6, -0.3, -0.4, -1.5, 0.3, 2.4, -0.3],
    ];
    let received = plan_through(&waypoints, &RobotProfile::fr3().limits);
    let file = scratch("fr3.json");
    let document = json!({"status": received.status, "message": received.message,
        "trajectory": received.trajectory, "robot": "fr3"});
    std::fs::write(&file, serde_json::to_vec(&document).unwrap()).unwrap();
    let run = |profile: &str| {
        let output = Command::new(panda_stream())
            .args(["--backend", "sim", "--json", "--profile", profile, "--plan"])
            .arg(&file)
            .output()
            .unwrap();
        (output.status.code(), report(&output.stdout))
    };
    let (code, r) = run("panda");
    assert_refused(
        code,
        &r,
        "the plan was made for the fr3 profile but the robot is panda",
    );
    assert_eq!(r["commands_sent"], 0);
    let (code, r) = run("fr3");
    assert_eq!(
        (code, r["outcome"].as_str()),
        (Some(0), Some("reached")),
        "{r}"
    );
    std::fs::remove_file(&file).unwrap();
}

#[test]
fn a_start_tolerance_above_1e_3_rad_is_a_bad_argument() {
    let output = Command::new(panda_stream())
        .args([
            "--backend",
            "sim",
            "--plan",
            "unused.json",
            "--start-tolerance",
            "0.01",
        ])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    let text = String::from_utf8_lossy(&output.stderr);
    assert!(text.contains("must be > 0 and <= 0.001"), "{text}");
}

#[test]
fn an_unreachable_service_is_reported() {
    let output = Command::new(panda_stream())
        .args([
            "--server",
            "http://127.0.0.1:9",
            "--backend",
            "sim",
            "--map",
            "map1",
            "--json",
        ])
        .arg(format!("--start={}", joints(&START)))
        .arg(format!("--goal={}", joints(&GOAL)))
        .output()
        .unwrap();
    assert_refused(
        output.status.code(),
        &report(&output.stdout),
        "cannot reach the planning service at http://127.0.0.1:9/v1/plan",
    );
}

/// A service with tokens: panda-stream without one is refused with the service's 401, and
/// with one, from `--token-file` or `PANDA_STREAM_TOKEN`, gets its plan and streams it.
#[test]
fn panda_stream_sends_its_token_to_a_service_that_asks_for_one() {
    const TOKEN: &str = "robot-pc-token-0123456789";
    let mut config = panda_planner::config::ServeConfig::for_tests();
    config.access = config
        .access
        .with_tokens_text(&format!("{TOKEN} plan"))
        .unwrap();
    let service = Service::with_config(config);
    let token_file = scratch("token");
    std::fs::write(&token_file, format!("{TOKEN}\n")).unwrap();
    let run = |token_file: Option<&PathBuf>, token_var: Option<&str>| {
        let mut command = Command::new(panda_stream());
        command
            .args([
                "--server",
                &service.url(),
                "--backend",
                "sim",
                "--map",
                "map3",
                "--json",
            ])
            .arg("--start=-1.2,0.4,0.7,-1.5,-0.2,1.8,0.707")
            .arg("--goal=1.2,0.4,-0.7,-1.5,0.2,1.8,0.707")
            .env_remove("PANDA_STREAM_TOKEN")
            .env_remove("PANDA_STREAM_TOKEN_FILE");
        if let Some(file) = token_file {
            command.arg("--token-file").arg(file);
        }
        if let Some(token) = token_var {
            command.env("PANDA_STREAM_TOKEN", token);
        }
        command.output().unwrap()
    };
    let refused = run(None, None);
    assert_refused(
        refused.status.code(),
        &report(&refused.stdout),
        "the planning service refused the request (401): authorization: this service needs",
    );
    let wrong = run(None, Some("not-the-token-0123456789"));
    assert_refused(wrong.status.code(), &report(&wrong.stdout), "(401)");
    for (file, var) in [(Some(&token_file), None), (None, Some(TOKEN))] {
        let output = run(file, var);
        let r = report(&output.stdout);
        assert_eq!(output.status.code(), Some(0), "{r}");
        assert_eq!(r["outcome"], "reached", "{r}");
        assert!(!String::from_utf8_lossy(&output.stderr).contains(TOKEN));
    }
    std::fs::remove_file(&token_file).unwrap();
}

/// Streams a slow plan, sends `signal` once the motion is under way, and checks that the arm
/// came to rest on its path within the limits, short of the goal.
fn stop_mid_motion(signal: &str) {
    let limits = RobotProfile::panda().limits;
    let slow = plan_through(&[START, VIA, GOAL], &panda_with("velocity", 0.15));
    let waypoints: Vec<JointVector> = slow
        .trajectory
        .as_ref()
        .unwrap()
        .waypoints
        .iter()
        .map(|&w| w.into())
        .collect();
    let plan = write_plan(&format!("slow-{signal}.json"), &slow);
    let log = scratch(&format!("stopped-{signal}.ndjson"));
    let mut child = Command::new(panda_stream())
        .args(["--backend", "sim", "--json", "--format", "ndjson", "--plan"])
        .arg(&plan)
        .arg("--dry-run")
        .arg(&log)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stderr = BufReader::new(child.stderr.take().unwrap());
    let mut line = String::new();
    stderr.read_line(&mut line).unwrap();
    assert!(line.starts_with("panda-stream: streaming"), "{line}");
    // panda-stream reports no progress while it streams, and the simulator sends one command
    // per millisecond of wall time: 0.8 s after streaming begins the arm is under way,
    // which the checks below confirm from the commands it sent.
    std::thread::sleep(std::time::Duration::from_millis(800));
    // The shell's own `kill`, so the test needs no procps.
    let killed = Command::new("sh")
        .args(["-c", &format!("kill -{signal} {}", child.id())])
        .status()
        .unwrap();
    assert!(killed.success());
    let output = child.wait_with_output().unwrap();
    let r = report(&output.stdout);
    assert_eq!(output.status.code(), Some(3), "{signal}: {r}");
    assert_eq!(r["outcome"], "stopped", "{signal}");
    assert!(
        r["commands_sent"].as_u64() < r["commands_planned"].as_u64(),
        "{signal}: {r}"
    );
    let sent = logged_positions(&log);
    assert_within_robot_limits(signal, &sent, &limits);
    let (last, before) = (sent[sent.len() - 1], sent[sent.len() - 2]);
    // At rest: the last command's velocity is nearly zero, and holding it (which the limit
    // check above includes) breaks no limit.
    let speed = (last - before).norm() / 0.001;
    assert!(
        speed < 0.01,
        "{signal}: the last command moves at {speed} rad/s"
    );
    assert!(
        (last - JointVector::from(GOAL)).norm() > 0.1,
        "{signal}: the arm went on to the goal"
    );
    assert!(
        (last - JointVector::from(START)).norm() > 0.05,
        "{signal}: the signal came before the arm was under way"
    );
    assert!(
        sent.iter()
            .all(|q| distance_to_polyline(q, &waypoints) < 1e-9),
        "{signal}: a command left the path"
    );
    std::fs::remove_file(&plan).unwrap();
    std::fs::remove_file(&log).unwrap();
}

#[test]
fn ctrl_c_mid_motion_brings_the_arm_to_rest_on_its_path() {
    stop_mid_motion("INT");
}

#[test]
fn a_lost_session_mid_motion_brings_the_arm_to_rest_on_its_path() {
    // A closed terminal or a dropped SSH session sends SIGHUP; SIGTERM is a service stop.
    stop_mid_motion("HUP");
    stop_mid_motion("TERM");
}

fn slow_limits_hold(
    report: &TrajectoryReport,
    limits: &JointLimits,
    velocity: f64,
    acceleration: f64,
) {
    for j in 0..7 {
        assert!(report.peak_velocity[j] <= velocity * limits.velocity[j]);
        assert!(report.peak_acceleration[j] <= acceleration * limits.acceleration[j]);
        assert!(report.peak_jerk[j] <= acceleration * limits.jerk[j]);
    }
}

#[test]
fn the_plan_response_carries_the_trajectory_over_http() {
    let service = Service::start();
    let pair = reached_pairs(&service, 1)
        .into_iter()
        .next()
        .expect("a pair reaches");
    let limits = RobotProfile::panda().limits;
    let request = json!({
        "map": pair.map, "start": pair.start, "goal": pair.goal, "seed": pair.seed,
        "max_velocity_scaling_factor": 0.5, "max_acceleration_scaling_factor": 0.25, "sample_period": 0.01,
    });
    let (status, body) = service.plan(&request);
    assert_eq!((status, body["status"].as_str()), (200, Some("reached")));
    assert_eq!(body["trajectory_error"], Value::Null);
    let trajectory: TrajectoryReport = serde_json::from_value(body["trajectory"].clone()).unwrap();
    let spec = service.get("/openapi.json");
    let schema = &spec["components"]["schemas"]["Trajectory"];
    let mut documented: Vec<&str> = schema["required"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| k.as_str().unwrap())
        .collect();
    let mut answered: Vec<&str> = body["trajectory"]
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    documented.sort();
    answered.sort();
    assert_eq!(
        documented, answered,
        "openapi/openapi.json documents the trajectory the service answers"
    );
    assert_eq!(trajectory.sample_period, Some(0.01));
    let samples = trajectory.samples.as_ref().unwrap();
    let first = JointVector::from(samples[0].position);
    assert_eq!(first, JointVector::from(pair.start));
    let last = samples.last().unwrap();
    assert!(last.t >= trajectory.duration && last.t < trajectory.duration + 0.01);
    assert_eq!((last.velocity, last.acceleration), ([0.0; 7], [0.0; 7]));
    assert_eq!(JointVector::from(trajectory.waypoints[0]), first);
    slow_limits_hold(&trajectory, &limits, 0.5, 0.25);

    let (status, failed) = service.plan(&json!({"map": pair.map, "start": pair.start, "goal": pair.goal, "planner": "apf", "params": {"max_iterations": 1}}));
    assert_eq!(
        (status, failed["status"].as_str()),
        (200, Some("max_iterations"))
    );
    assert_eq!(failed["trajectory"], Value::Null);
    assert_eq!(
        failed["trajectory_error"],
        "no trajectory: the plan ended with status max_iterations"
    );

    for (field, value, rule) in [
        (
            "max_velocity_scaling_factor",
            json!(0),
            "max_velocity_scaling_factor = 0: must be > 0 and <= 1",
        ),
        (
            "max_acceleration_scaling_factor",
            json!(1.5),
            "max_acceleration_scaling_factor = 1.5: must be > 0 and <= 1",
        ),
        (
            "sample_period",
            json!(0),
            "sample_period = 0: must be between 0.0001 and 1 (seconds)",
        ),
    ] {
        let mut bad = json!({"map": pair.map, "start": pair.start, "goal": pair.goal});
        bad[field] = value;
        let (status, problem) = service.plan(&bad);
        assert_eq!(
            (status, problem["detail"].as_str()),
            (422, Some(rule)),
            "{field}"
        );
    }
}

#[test]
fn joint_values_starting_with_a_minus_sign_parse_with_or_without_equals() {
    let plan = write_plan(
        "hyphen.json",
        &plan_through(&[START, GOAL], &RobotProfile::panda().limits),
    );
    for form in [
        vec![format!("--sim-start={}", joints(&START))],
        vec!["--sim-start".into(), joints(&START)],
    ] {
        let output = Command::new(panda_stream())
            .args(["--backend", "sim", "--json", "--plan"])
            .arg(&plan)
            .args(&form)
            .output()
            .unwrap();
        let r = report(&output.stdout);
        assert_eq!(
            (output.status.code(), r["outcome"].as_str()),
            (Some(0), Some("reached")),
            "{form:?}: {r}"
        );
    }
    let output = Command::new(panda_stream())
        .args(["--backend", "sim", "--plan"])
        .arg(&plan)
        .args(["--sim-start", "-1,2"])
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&output.stderr)
            .contains("expected 7 comma-separated joint values, got 2")
    );
    std::fs::remove_file(&plan).unwrap();
}
