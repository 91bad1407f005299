//! Every endpoint answers with the documented shape; course pairs plan end to end.

use super::util::{MAP3_GOAL, MAP3_START, TestServer, map3_request};
use serde_json::{Value, json};

#[tokio::test(flavor = "multi_thread")]
async fn map3_course_pair_reaches_the_goal_with_path_and_diagnostics() {
    let server = TestServer::start().await;
    let response = server.post_plan(&map3_request()).await;
    assert_eq!(response.status(), 200);
    assert_eq!(response.headers()["content-type"], "application/json");
    let body: Value = response.json().await.unwrap();
    assert_eq!(body["status"], "reached", "{}", body["message"]);
    server.recheck(&map3_request(), &body);
    let path = body["path"].as_array().unwrap();
    assert_eq!(path.first().unwrap(), &json!(MAP3_START));
    assert_eq!(path.last().unwrap(), &json!(MAP3_GOAL));
    let d = &body["diagnostics"];
    assert!(d["iterations"].as_u64().unwrap() > 0);
    assert_eq!(d["seed"], 0);
    assert!(d["min_clearance"]["distance"].as_f64().unwrap() > 0.0);
    assert_eq!(d["min_clearance"]["box"], 0);
    assert!(d["final_error"].as_f64().unwrap() < d["params"]["tolerance"].as_f64().unwrap());
    assert!(d["planning_time_ms"].as_f64().unwrap() > 0.0);
    server.stop().await;
}

/// The stage names of a `Server-Timing` header and their durations, ms.
fn server_timing(header: &str) -> Vec<(String, f64)> {
    header
        .split(", ")
        .map(|entry| {
            let (name, dur) = entry.split_once(";dur=").expect("name;dur=ms");
            (name.to_string(), dur.parse().expect("a number of ms"))
        })
        .collect()
}

#[tokio::test(flavor = "multi_thread")]
async fn each_stage_of_a_plan_is_timed_in_diagnostics_and_the_server_timing_header() {
    let server = TestServer::start().await;
    let response = server.post_plan(&map3_request()).await;
    assert_eq!(response.status(), 200);
    let timing = server_timing(response.headers()["server-timing"].to_str().unwrap());
    let body: Value = response.json().await.unwrap();
    assert_eq!(body["status"], "reached", "{}", body["message"]);
    server.recheck(&map3_request(), &body);
    let names: Vec<&str> = timing.iter().map(|(name, _)| name.as_str()).collect();
    assert_eq!(
        names,
        [
            "validation",
            "planning",
            "shortcut",
            "timing",
            "final_check",
            "serialisation"
        ]
    );
    assert!(timing.iter().all(|(_, ms)| *ms >= 0.0), "{timing:?}");
    let times = &body["diagnostics"]["stage_times"];
    let stage = |key: &str| times[key].as_f64().unwrap();
    assert!(
        stage("validation_ms") > 0.0 && stage("planning_ms") > 0.0,
        "{times}"
    );
    assert!(stage("final_check_ms") > 0.0, "{times}");
    assert_eq!(
        stage("final_check_ms"),
        body["diagnostics"]["final_check"]["time_ms"]
            .as_f64()
            .unwrap()
    );
    // The header carries the body's figures (to 1 µs) and the serialisation besides.
    for (name, ms) in &timing[..5] {
        assert!(
            (stage(&format!("{name}_ms")) - ms).abs() <= 0.0005,
            "{name}: {times}"
        );
    }
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn the_default_answer_carries_the_trajectory_without_samples_and_is_small() {
    let server = TestServer::start().await;
    let compact = server
        .post_plan(&map3_request())
        .await
        .bytes()
        .await
        .unwrap();
    let mut sampled_request = map3_request();
    sampled_request["sample_period"] = json!(0.001);
    let sampled = server
        .post_plan(&sampled_request)
        .await
        .bytes()
        .await
        .unwrap();
    let (c, s): (Value, Value) = (
        serde_json::from_slice(&compact).unwrap(),
        serde_json::from_slice(&sampled).unwrap(),
    );
    assert!(server.recheck(&map3_request(), &c), "a reached plan");
    assert!(server.recheck(&sampled_request, &s), "a reached plan");
    let trajectory = &c["trajectory"];
    assert_eq!(
        (&trajectory["samples"], &trajectory["sample_period"]),
        (&Value::Null, &Value::Null)
    );
    let waypoints = trajectory["waypoints"].as_array().unwrap().len();
    assert_eq!(
        trajectory["segments"].as_array().unwrap().len(),
        waypoints - 1
    );
    assert_eq!(trajectory["segments"], s["trajectory"]["segments"]);
    let samples = s["trajectory"]["samples"].as_array().unwrap().len();
    assert_eq!(
        samples as u64,
        s["diagnostics"]["final_check"]["samples"].as_u64().unwrap()
    );
    // The trajectory is the size of its content: segments, not 1 ms samples (the path
    // rows, up to the server's row limit, are the same in both).
    let size = |v: &Value| serde_json::to_vec(v).unwrap().len();
    let (compact_trajectory, sampled_trajectory) = (size(trajectory), size(&s["trajectory"]));
    assert!(
        compact_trajectory * 10 < sampled_trajectory && compact.len() < sampled.len(),
        "trajectory {compact_trajectory} bytes by default, {sampled_trajectory} with 1 ms samples"
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn inline_boxes_and_course_text_give_the_same_plan_as_the_builtin_map() {
    let server = TestServer::start().await;
    let by_name = server.plan_ok(&map3_request()).await;
    let mut boxes = map3_request();
    boxes["map"] = json!({ "boxes": [[0.2, -0.1, 0.05, 0.6, 0.1, 0.45]] });
    let by_boxes = server.plan_ok(&boxes).await;
    let mut text = map3_request();
    text["map"] = json!({ "text": "# map3\nblock 0.2 -0.1  0.05  0.6  0.1  0.45\n" });
    let by_text = server.plan_ok(&text).await;
    assert_eq!(by_name["path"], by_boxes["path"]);
    assert_eq!(by_name["path"], by_text["path"]);
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn long_paths_are_thinned_keeping_first_and_last_rows() {
    let mut config = panda_planner::config::ServeConfig::for_tests();
    config.max_path_rows = 10;
    let server = TestServer::with_config(config).await;
    let body = server.plan_ok(&map3_request()).await;
    let rows = &body["path_rows"];
    assert_eq!(rows["returned"], 10);
    assert_eq!(rows["thinned"], true);
    assert!(rows["total"].as_u64().unwrap() > 10);
    let path = body["path"].as_array().unwrap();
    assert_eq!(path.len(), 10);
    assert_eq!(path[0], json!(MAP3_START));
    assert_eq!(path[9], json!(MAP3_GOAL));
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn same_seed_same_path_and_seed_is_reported() {
    let server = TestServer::start().await;
    let mut request = map3_request();
    request["seed"] = json!(42);
    let a = server.plan_ok(&request).await;
    let b = server.plan_ok(&request).await;
    assert_eq!(a["path"], b["path"]);
    assert_eq!(a["diagnostics"]["seed"], 42);
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn maps_list_and_each_map_with_boxes_and_text() {
    let server = TestServer::start().await;
    let list: Value = server.get("/v1/maps").await.json().await.unwrap();
    let names: Vec<&str> = list["maps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    // The course maps first; the lab examples after them (tests/service/lab_examples.rs).
    assert_eq!(
        names[..6],
        ["map1", "map2", "map3", "map4", "map5", "emptyMap"]
    );
    let map2: Value = server.get("/v1/maps/map2").await.json().await.unwrap();
    assert_eq!(
        map2["boxes"],
        json!([
            [0.18, 0.19665, -0.25, 0.69, 0.20335, 0.65],
            [0.18, -0.20335, -0.25, 0.69, -0.19665, 0.65]
        ])
    );
    assert!(
        map2["text"]
            .as_str()
            .unwrap()
            .contains("block .18 0.19665  -0.25 0.69  0.20335  0.65")
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn robot_reports_limits_control_points_and_links() {
    let server = TestServer::start().await;
    let robot: Value = server.get("/v1/robot").await.json().await.unwrap();
    assert_eq!(robot["name"], "panda");
    assert_eq!(robot["joint_limits"]["lower"][5], -0.0175);
    assert_eq!(robot["joint_limits"]["jerk"][0], 7500.0);
    let points = robot["control_points"].as_array().unwrap();
    assert_eq!(points.len(), 10);
    assert_eq!(points[9]["name"], "end_effector");
    let ee: Vec<f64> = points[9]["position"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert!(
        (ee[0] - 0.5545).abs() < 1e-4 && ee[1].abs() < 1e-9 && (ee[2] - 0.5215).abs() < 1e-4,
        "{ee:?}"
    );
    assert_eq!(robot["links"].as_array().unwrap().len(), 8);
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn health_readiness_and_openapi() {
    let server = TestServer::start().await;
    let health = server.get("/healthz").await;
    assert_eq!(health.status(), 200);
    let ready: Value = server.get("/readyz").await.json().await.unwrap();
    assert_eq!(ready["status"], "ready");
    assert_eq!(ready["busy"], 0);
    let served = server.get("/openapi.json").await.text().await.unwrap();
    assert_eq!(
        served,
        include_str!("../../openapi/openapi.json"),
        "GET /openapi.json must serve openapi/openapi.json byte for byte"
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn metrics_count_requests_plans_and_pool_state() {
    let server = TestServer::start().await;
    server.plan_ok(&map3_request()).await;
    server.get("/v1/maps/nope").await.bytes().await.unwrap();
    let response = server.get("/metrics").await;
    assert!(
        response.headers()["content-type"]
            .to_str()
            .unwrap()
            .starts_with("application/openmetrics-text")
    );
    let text = response.text().await.unwrap();
    for expected in [
        r#"panda_planner_http_requests_total{route="/v1/plan",method="POST",status="200"} 1"#,
        r#"panda_planner_http_requests_total{route="/v1/maps/{name}",method="GET",status="404"} 1"#,
        r#"panda_planner_plans_total{status="reached"} 1"#,
        r#"panda_planner_plan_duration_seconds_count{status="reached"} 1"#,
        "panda_planner_plan_queue_depth 0",
        "panda_planner_plan_workers_busy 0",
    ] {
        assert!(text.contains(expected), "missing {expected:?} in\n{text}");
    }
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn request_ids_are_echoed_or_generated() {
    let server = TestServer::start().await;
    let echoed = server
        .client
        .get(server.url("/healthz"))
        .header("x-request-id", "lab-42")
        .send()
        .await
        .unwrap();
    assert_eq!(echoed.headers()["x-request-id"], "lab-42");
    let generated = server.get("/healthz").await;
    assert_eq!(
        generated.headers()["x-request-id"].to_str().unwrap().len(),
        36
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn cors_allows_configured_origins_only() {
    let mut config = panda_planner::config::ServeConfig::for_tests();
    config.cors_origins = "http://dashboard.lab".parse().unwrap();
    let server = TestServer::with_config(config).await;
    let preflight = server
        .client
        .request(reqwest::Method::OPTIONS, server.url("/v1/plan"))
        .header("origin", "http://dashboard.lab")
        .header("access-control-request-method", "POST")
        .header("access-control-request-headers", "content-type")
        .send()
        .await
        .unwrap();
    assert_eq!(
        preflight.headers()["access-control-allow-origin"],
        "http://dashboard.lab"
    );
    let other = server
        .client
        .get(server.url("/healthz"))
        .header("origin", "http://evil.example")
        .send()
        .await
        .unwrap();
    assert!(other.headers().get("access-control-allow-origin").is_none());
    server.stop().await;
}

#[test]
fn an_origin_no_browser_sends_stops_the_start_naming_the_flag_and_the_value() {
    let serve = || {
        let mut command = std::process::Command::new(env!("CARGO_BIN_EXE_panda-planner"));
        command
            .args(["serve", "--addr", "127.0.0.1:0"])
            .env_remove("PANDA_PLANNER_CORS_ORIGINS");
        command
    };
    let by_flag = serve()
        .args([
            "--cors-origins",
            "http://dashboard.lab,https://lab.example/",
        ])
        .output()
        .unwrap();
    let by_variable = serve()
        .env(
            "PANDA_PLANNER_CORS_ORIGINS",
            "http://dashboard.lab,https://lab.example/",
        )
        .output()
        .unwrap();
    for output in [by_flag, by_variable] {
        assert!(!output.status.success(), "{output:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        for named in [
            "--cors-origins",
            "PANDA_PLANNER_CORS_ORIGINS",
            "\"https://lab.example/\" is not an origin",
        ] {
            assert!(stderr.contains(named), "{named}: {stderr}");
        }
    }
}

#[tokio::test(flavor = "multi_thread")]
async fn every_course_pair_answers_what_the_in_process_planner_answers() {
    use panda_planner::core::planner::apf::{ApfParams, ApfPlanner};
    use panda_planner::core::planner::{PlanningProblem, Termination};
    use panda_planner::core::scene::COURSE_PAIRS;
    let server = TestServer::start().await;
    for pair in &COURSE_PAIRS {
        let request =
            json!({ "map": pair.map, "start": pair.start, "goal": pair.goal, "planner": "apf" });
        let body = server.plan_ok(&request).await;
        let problem = PlanningProblem::course(pair).unwrap();
        let outcome = ApfPlanner::new(ApfParams::default()).unwrap().solve(
            &problem,
            0,
            &Termination::unbounded(),
        );
        assert_eq!(
            body["status"],
            outcome.status.as_str(),
            "{}: {}",
            pair.name,
            body["message"]
        );
        assert_eq!(
            body["path_rows"]["total"],
            outcome.path.len(),
            "{}",
            pair.name
        );
        assert_eq!(body["path"][0], json!(pair.start), "{}", pair.name);
    }
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_vanishing_velocity_scaling_factor_gives_no_trajectory_and_says_why() {
    let server = TestServer::start().await;
    let mut request = map3_request();
    request["max_velocity_scaling_factor"] = json!(5e-324);
    let response = server.post_plan(&request).await;
    assert_eq!(response.status(), 200);
    let body: Value = response.json().await.unwrap();
    assert_eq!(body["status"], "reached");
    assert!(body["trajectory"].is_null(), "{}", body["trajectory"]);
    assert!(
        body["trajectory_error"]
            .as_str()
            .unwrap()
            .contains("more than the limit of 120000"),
        "{}",
        body["trajectory_error"]
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn every_path_row_carries_its_distance_to_the_goal_and_its_clearance() {
    let mut config = panda_planner::config::ServeConfig::for_tests();
    config.max_path_rows = 100_000;
    let server = TestServer::with_config(config).await;
    let body = server.plan_ok(&map3_request()).await;
    assert_eq!(body["path_rows"]["thinned"], false);
    let rows = body["path"].as_array().unwrap().len();
    let numbers = |field: &str| -> Vec<f64> {
        body[field]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let distance = numbers("path_distance_to_goal");
    let clearance = numbers("path_clearance");
    assert_eq!((distance.len(), clearance.len()), (rows, rows));
    let start_to_goal = MAP3_START
        .iter()
        .zip(MAP3_GOAL)
        .map(|(s, g)| (s - g).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(
        (distance[0] - start_to_goal).abs() < 1e-12,
        "{}",
        distance[0]
    );
    assert_eq!(
        *distance.last().unwrap(),
        0.0,
        "a reached path ends at the goal"
    );
    let d = &body["diagnostics"];
    let lowest = d["min_clearance"]["distance"].as_f64().unwrap();
    let at = d["min_clearance"]["path_index"].as_u64().unwrap() as usize;
    assert_eq!(clearance[at], lowest, "the row the diagnostics name");
    assert!(clearance.iter().all(|&c| c >= lowest), "no row is closer");

    let mut free = map3_request();
    free["map"] = json!("emptyMap");
    let body = server.plan_ok(&free).await;
    assert_eq!(body["status"], "reached");
    let clearance = body["path_clearance"].as_array().unwrap();
    assert_eq!(clearance.len(), body["path"].as_array().unwrap().len());
    assert!(
        clearance.iter().all(Value::is_null),
        "no boxes, no clearance"
    );
    server.stop().await;
}
