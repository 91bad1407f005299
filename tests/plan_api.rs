//! The `planner`, `link_model`, `robot` and `floor` request fields through the real
//! interfaces: the service on a loopback port with a real HTTP client, and the
//! `panda-planner plan` process.

use crate::common::dense_check::plan::recheck_plan;
use panda_planner::config::ServeConfig;
use panda_planner::http::{AppState, serve};
use panda_planner::robot_meshes::installed_mesh_dir;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};
use std::process::Command;
use tokio::net::TcpListener;
use tokio::sync::oneshot;

const MAP2_START: [f64; 7] = [0.0, 0.4, 0.0, -2.5, 0.0, 2.7, 0.707];
const MAP2_GOAL: [f64; 7] = [1.9, 1.57, -1.57, -1.57, 1.57, 1.57, 0.707];

/// A service on an ephemeral loopback port; dropping the sender stops it.
async fn start_service() -> (String, oneshot::Sender<()>) {
    let config = ServeConfig::for_tests();
    let listener = TcpListener::bind(config.addr).await.unwrap();
    let base = format!("http://{}", listener.local_addr().unwrap());
    let (stop, stopped) = oneshot::channel::<()>();
    tokio::spawn(serve(listener, AppState::new(&config), async {
        let _ = stopped.await;
    }));
    (base, stop)
}

async fn post_plan(base: &str, body: &Value) -> (u16, Value) {
    panda_planner_client::trust::install_ring_provider();
    let response = reqwest::Client::new()
        .post(format!("{base}/v1/plan"))
        .json(body)
        .send()
        .await
        .unwrap();
    let status = response.status().as_u16();
    let plan = response.json().await.unwrap();
    recheck_plan(body, &plan, &ServeConfig::for_tests().assets_dir);
    (status, plan)
}

fn stage_names(diagnostics: &Value) -> Vec<&str> {
    diagnostics["stages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|stage| stage["stage"].as_str().unwrap())
        .collect()
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn plans_default_to_auto_with_the_meshes_if_installed_else_capsules_and_report_the_stages() {
    let (base, _stop) = start_service().await;
    let body = json!({"map": "map2", "start": MAP2_START, "goal": MAP2_GOAL, "seed": 3});
    let (status, plan) = post_plan(&base, &body).await;
    assert_eq!(status, 200, "{plan}");
    assert_eq!(plan["status"], "reached", "{plan}");
    let diagnostics = &plan["diagnostics"];
    assert_eq!(diagnostics["planner"], "rrt_connect");
    // The test server's assets are the checkout's web/dist: the meshes when installed.
    let installed = installed_mesh_dir(&ServeConfig::for_tests().assets_dir).is_some();
    let default = if installed { "meshes" } else { "capsules" };
    assert_eq!(diagnostics["link_model"], default);
    // map2's pair is 3.47 rad apart, beyond the 100 field steps of 0.03 rad (plus the
    // tolerance) that `auto` allows the field: RRT-Connect plans alone.
    assert_eq!(stage_names(diagnostics), ["rrt_connect", "shortcut"]);
    assert!(diagnostics["min_clearance"]["distance"].as_f64().unwrap() > 0.0);

    let body = json!({"map": "map2", "start": MAP2_START, "goal": MAP2_GOAL, "planner": "apf"});
    let (status, plan) = post_plan(&base, &body).await;
    assert_eq!(status, 200, "{plan}");
    assert_eq!(plan["diagnostics"]["planner"], "apf");
    assert_eq!(plan["diagnostics"]["link_model"], "segments");
    assert_eq!(stage_names(&plan["diagnostics"]), ["apf"]);
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn unknown_planners_and_link_models_are_refused_naming_the_field() {
    let (base, _stop) = start_service().await;
    let cases = [
        (
            json!({"planner": "rrt"}),
            "planner: unknown planner \"rrt\"",
        ),
        (
            json!({"link_model": "capsule"}),
            "link_model: unknown link model \"capsule\"",
        ),
        (json!({"link_radius": -0.1}), "link_radius = -0.1"),
        (json!({"planner": 3}), "planner: invalid type"),
    ];
    for (extra, expected) in cases {
        let mut body = json!({"map": "map1", "start": [0, -1, 0, -2, 0, 1.57, 0], "goal": [0, -1, 0, -2, 0, 1.57, 0]});
        body.as_object_mut()
            .unwrap()
            .extend(extra.as_object().unwrap().clone());
        let (status, problem) = post_plan(&base, &body).await;
        assert!((400..500).contains(&status), "{status} {problem}");
        let detail = problem["detail"].as_str().unwrap();
        assert!(
            detail.starts_with(expected),
            "{detail:?} should start with {expected:?}"
        );
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_thousand_box_scene_is_accepted_and_planned() {
    let (base, _stop) = start_service().await;
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let boxes: Vec<[f64; 6]> = (0..1000)
        .map(|_| {
            let (radius, angle) = (
                rng.random_range(0.4..1.2f64),
                rng.random_range(-3.1..3.1f64),
            );
            let (x, y, z) = (
                radius * angle.cos(),
                radius * angle.sin(),
                rng.random_range(-0.3..1.3),
            );
            let half = rng.random_range(0.003..0.01);
            [x - half, y - half, z - half, x + half, y + half, z + half]
        })
        .collect();
    let start = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let goal = [1.2, 0.3, -0.4, -1.6, 0.3, 2.0, 0.2];
    for planner in ["rrt_connect", "auto"] {
        let body = json!({
            "map": {"boxes": boxes}, "start": start, "goal": goal,
            "planner": planner, "link_model": "segments", "timeout_ms": 20000,
        });
        let (status, plan) = post_plan(&base, &body).await;
        assert_eq!(status, 200, "{planner}: {plan}");
        assert_eq!(plan["status"], "reached", "{planner}: {}", plan["message"]);
    }
    let too_many: Vec<[f64; 6]> = boxes.iter().cycle().take(1001).copied().collect();
    let body = json!({"map": {"boxes": too_many}, "start": start, "goal": goal});
    let (status, problem) = post_plan(&base, &body).await;
    assert!((400..500).contains(&status), "{status} {problem}");
    assert!(
        problem["detail"]
            .as_str()
            .unwrap()
            .contains("more than the limit of 1000")
    );
}

fn cli_plan(extra: &[&str]) -> (Option<i32>, Value, String) {
    let start = "--start=0,0.4,0,-2.5,0,2.7,0.707";
    let goal = "--goal=1.9,1.57,-1.57,-1.57,1.57,1.57,0.707";
    let output = Command::new(env!("CARGO_BIN_EXE_panda-planner"))
        .args(["plan", "--map", "map2", start, goal])
        .args(extra)
        .output()
        .unwrap();
    let document = serde_json::from_slice(&output.stdout).unwrap_or(Value::Null);
    (
        output.status.code(),
        document,
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

#[test]
fn the_cli_takes_the_planner_and_link_model_flags() {
    let (code, plan, stderr) = cli_plan(&[
        "--planner",
        "rrt_connect",
        "--link-model",
        "segments",
        "--seed",
        "2",
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    assert_eq!(plan["diagnostics"]["planner"], "rrt_connect");
    assert_eq!(plan["diagnostics"]["link_model"], "segments");
    assert_eq!(
        stage_names(&plan["diagnostics"]),
        ["rrt_connect", "shortcut"]
    );

    let (code, problem, stderr) = cli_plan(&["--planner", "astar"]);
    assert_eq!(code, Some(2));
    assert!(
        problem["detail"]
            .as_str()
            .unwrap()
            .starts_with("planner: unknown planner \"astar\"")
    );
    assert!(stderr.contains("planner: unknown planner"), "{stderr}");
    let (code, problem, _) = cli_plan(&["--link-model=spheres"]);
    assert_eq!(code, Some(2));
    assert!(
        problem["detail"]
            .as_str()
            .unwrap()
            .starts_with("link_model: unknown link model")
    );
}

#[test]
fn the_cli_takes_the_robot_and_floor_flags() {
    // The map2 pair is inside the Panda's ranges; its goal's joint 2 (1.57) is above the
    // FR3's 1.5133.
    let (code, problem, stderr) = cli_plan(&["--robot", "fr3"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert_eq!(
        problem["detail"],
        "goal[1] = 1.57 is above joint 2's upper limit 1.5133"
    );
    let (code, problem, _) = cli_plan(&["--link-model", "segments", "--floor", "0.05"]);
    assert_eq!(code, Some(2));
    assert!(
        problem["detail"]
            .as_str()
            .unwrap()
            .starts_with("start is below the floor: link "),
        "{problem}"
    );
    let (code, problem, _) = cli_plan(&["--floor=-1"]);
    assert_eq!(code, Some(2));
    assert!(
        problem["detail"]
            .as_str()
            .unwrap()
            .starts_with("floor.height: floor height -1 m"),
        "{problem}"
    );
    let (code, plan, stderr) = cli_plan(&["--link-model", "segments", "--seed", "2"]);
    assert_eq!(code, Some(0), "{stderr}");
    assert_eq!(plan["robot"], "panda");
    assert_eq!(plan["diagnostics"]["final_check"]["passed"], true);
}

#[test]
fn the_cli_plans_the_best_of_its_attempts_as_the_service_does() {
    let flags = ["--planner", "rrt_connect", "--seed", "3"];
    let (code, best, stderr) = cli_plan(&[&flags[..], &["--attempts", "3"]].concat());
    assert_eq!(code, Some(0), "{stderr}");
    let report = &best["diagnostics"]["attempts"];
    assert_eq!(
        (report["requested"].clone(), report["ran"].clone()),
        (3.into(), 3.into())
    );
    let seeds: Vec<u64> = report["attempts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["seed"].as_u64().unwrap())
        .collect();
    assert_eq!(seeds, [3, 4, 5]);
    let winner = report["winner_seed"].as_u64().unwrap().to_string();
    let (_, alone, _) = cli_plan(&["--planner", "rrt_connect", "--seed", &winner]);
    assert_eq!(
        alone["path"], best["path"],
        "the winning seed plans the same path alone"
    );
    assert!(alone["diagnostics"]["attempts"].is_null());

    let (code, problem, _) = cli_plan(&["--attempts", "0"]);
    assert_eq!(code, Some(2));
    assert_eq!(problem["detail"], "attempts = 0: must be between 1 and 16");
    let (code, problem, _) = cli_plan(&["--attempts", "2", "--best-by", "speed"]);
    assert_eq!(code, Some(2));
    assert_eq!(
        problem["detail"],
        "best_by: unknown criterion \"speed\" (expected one of path_length, duration)"
    );
}
