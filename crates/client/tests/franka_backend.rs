//! `panda-stream --backend franka` as an operator runs it: with the `franka` feature it
//! reports a robot it cannot reach before sending any command; without it, it says how to
//! build it. These live with the client crate so that Cargo builds the binary under test
//! with this crate's features (`cargo test -p panda-planner-client --features franka`).

use panda_planner_api::trajectory::TrajectoryReport;
use panda_planner_core::robot::{JointVector, RobotProfile};
use panda_planner_core::time_law::MotionLimits;
use panda_planner_core::trajectory::Trajectory;
use serde_json::{Value, json};
use std::path::PathBuf;
use std::process::{Command, Output};

const START: [f64; 7] = [-0.5, 0.2, 0.3, -2.0, 0.1, 1.8, 0.5];
const GOAL: [f64; 7] = [0.9, 0.3, -0.4, -2.2, -0.2, 1.6, 0.9];

/// A reached plan from START to GOAL timed for the Panda, written where `panda-stream
/// --plan` reads it.
fn plan_file(name: &str) -> PathBuf {
    let path = [JointVector::from(START), JointVector::from(GOAL)];
    let limits = MotionLimits::streaming(&RobotProfile::panda().limits);
    let trajectory = Trajectory::new(&path, &limits);
    let report = TrajectoryReport::new(&trajectory, None);
    let document =
        json!({"status": "reached", "message": "made by the test", "trajectory": report});
    let dir = std::env::temp_dir().join(format!("panda-stream-franka-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join(name);
    std::fs::write(&file, serde_json::to_vec(&document).unwrap()).unwrap();
    file
}

/// `panda-stream --backend franka` against an address where no robot answers.
fn stream_to_an_absent_robot(plan: &PathBuf) -> Output {
    Command::new(env!("CARGO_BIN_EXE_panda-stream"))
        .args([
            "--backend",
            "franka",
            "--robot",
            "127.0.0.1:9",
            "--profile",
            "panda",
        ])
        .args(["--no-realtime", "--json", "--plan"])
        .arg(plan)
        .output()
        .unwrap()
}

fn report(output: &Output) -> Value {
    serde_json::from_slice(&output.stdout).unwrap_or_else(|e| {
        panic!(
            "not a JSON report ({e}): {}",
            String::from_utf8_lossy(&output.stdout)
        )
    })
}

#[cfg(feature = "franka")]
#[test]
fn the_franka_backend_reports_a_robot_it_cannot_reach() {
    let plan = plan_file("franka.json");
    let output = stream_to_an_absent_robot(&plan);
    let r = report(&output);
    assert_eq!(
        (output.status.code(), r["outcome"].as_str()),
        (Some(1), Some("robot_error")),
        "{r}"
    );
    assert!(
        r["message"]
            .as_str()
            .unwrap()
            .contains("cannot connect to the robot at 127.0.0.1:9"),
        "{r}"
    );
    assert_eq!(r["commands_sent"], 0);
    std::fs::remove_file(&plan).unwrap();
}

#[cfg(not(feature = "franka"))]
#[test]
fn without_the_franka_feature_the_franka_backend_says_how_to_get_it() {
    let plan = plan_file("no-franka.json");
    let output = stream_to_an_absent_robot(&plan);
    let r = report(&output);
    assert_eq!(output.status.code(), Some(1), "{r}");
    assert!(
        r["message"].as_str().unwrap().contains("--features franka"),
        "{r}"
    );
    std::fs::remove_file(&plan).unwrap();
}
