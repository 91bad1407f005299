//! Every kind of bad input gets a problem document naming the field and the rule, never a
//! 500, and none disturbs a plan running beside it.

use super::util::{MAP3_GOAL, MAP3_START, TestServer, endless_request, map3_request, problem};
use panda_planner::config::ServeConfig;
use serde_json::{Value, json};

async fn post_raw(server: &TestServer, content_type: &str, body: &str) -> reqwest::Response {
    server
        .client
        .post(server.url("/v1/plan"))
        .header("content-type", content_type)
        .body(body.to_string())
        .send()
        .await
        .unwrap()
}

fn with(field: &str, value: Value) -> Value {
    let mut request = map3_request();
    request[field] = value;
    request
}

/// (request, expected status, text the detail must contain)
fn bad_requests() -> Vec<(Value, u16, &'static str)> {
    vec![
        (
            with("goal", json!([1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707, -2.0])),
            422,
            "goal: expected 7 joint values, got 8",
        ),
        (
            with("start", json!([0.0, 1.0])),
            422,
            "start: expected 7 joint values, got 2",
        ),
        (
            with("start", json!("0,0,0")),
            400,
            "start: invalid type: string",
        ),
        (
            with("start", json!([0.0, -1.0, 0.0, -2.0, 0.0, 1.57, "x"])),
            400,
            "start[6]: invalid type: string",
        ),
        (
            with("seed", json!(-1)),
            400,
            "seed: invalid value: integer `-1`",
        ),
        (with("extra", json!(1)), 400, "unknown field `extra`"),
        (
            json!({ "map": "map3", "start": MAP3_START }),
            400,
            "missing field `goal`",
        ),
        (
            with("goal", json!([-1.2, 1.57, 1.57, -2.07, 0.0, -1.57, 0.7])),
            422,
            "goal[5] = -1.57 is below joint 6's lower limit -0.0175",
        ),
        (
            with("start", json!([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])),
            422,
            "start[3] = 0 is above joint 4's upper limit -0.0698",
        ),
        (
            with("goal", json!([0.0, 0.5, 0.0, -1.57, 0.0, 1.57, 0.785])),
            422,
            "goal is in collision with box 0",
        ),
        (
            with("map", json!("map9")),
            422,
            "map: unknown built-in map \"map9\"",
        ),
        (
            with("map", json!({ "text": "# m\nblock 0 0 0 1 1\n" })),
            422,
            "map.text: line 2: a block needs 6 values",
        ),
        (
            with("map", json!({ "text": "block 0 0 0 1 1 zero" })),
            422,
            "map.text: line 1: \"zero\" is not a number",
        ),
        (
            with("map", json!({ "boxes": [[1.0, 0.0, 0.0, 0.0, 1.0, 1.0]] })),
            422,
            "map.boxes[0]: x_min = 1 is greater than x_max = 0",
        ),
        (
            with("map", json!({ "boxes": [[1.0, 0.0, 0.0]] })),
            422,
            "map.boxes[0]: expected 6 values",
        ),
        (
            with("map", json!({ "walls": [] })),
            400,
            "map: expected a built-in map name, {\"boxes\": [...]}",
        ),
        (
            with("map", json!(7)),
            400,
            "map: invalid type: number, expected a built-in map name",
        ),
        (
            with(
                "map",
                json!({ "boxes": [[0.0, 0.0, 0.0, 1.0, 1.0, "one"]] }),
            ),
            400,
            "map: boxes[0][5]: invalid type: string \"one\", expected f64",
        ),
        (
            with("params", json!({ "step_size": 0 })),
            422,
            "params.step_size = 0: must be > 0 and <= 1",
        ),
        (
            with("params", json!({ "walk_size": -1 })),
            422,
            "params.walk_size = -1: must be > 0 and <= 6.3",
        ),
        (
            with("params", json!({ "max_iterations": 2_000_000_000u64 })),
            422,
            "params.max_iterations = 2000000000",
        ),
        (
            with("params", json!({ "attractive_gain": [1, 2, 3] })),
            422,
            "params.attractive_gain: expected 10 values",
        ),
        (
            with("params", json!({ "repulsive_gain": "big" })),
            400,
            "params.repulsive_gain: a number or an array of 10 numbers",
        ),
        (
            with("params", json!({ "stepsize": 0.1 })),
            400,
            "params.stepsize: unknown field `stepsize`, expected one of `step_size`",
        ),
        (
            with("timeout_ms", json!(0)),
            422,
            "timeout_ms = 0: must be between 1 and 60000",
        ),
        (
            with("timeout_ms", json!(60_001)),
            422,
            "timeout_ms = 60001: must be between 1 and 60000",
        ),
        (
            with("link_radius", json!(-0.1)),
            422,
            "link_radius = -0.1: must be >= 0 and <= 0.5",
        ),
    ]
}

#[tokio::test(flavor = "multi_thread")]
async fn each_bad_request_names_the_field_and_the_rule() {
    let server = TestServer::start().await;
    for (request, status, detail) in bad_requests() {
        let (code, body) = problem(server.post_plan(&request).await).await;
        assert_eq!(code, status, "{request}: {body}");
        let text = body["detail"].as_str().unwrap();
        assert!(
            text.contains(detail),
            "{request}\n  expected detail containing {detail:?}\n  got {text:?}"
        );
    }
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn malformed_json_and_out_of_range_numbers_are_400() {
    let server = TestServer::start().await;
    let (code, body) =
        problem(post_raw(&server, "application/json", "{\"map\": \"map3\", ").await).await;
    assert_eq!(code, 400);
    assert!(
        body["detail"]
            .as_str()
            .unwrap()
            .contains("EOF while parsing"),
        "{body}"
    );
    let huge = r#"{"map":"map3","start":[1e999,0,0,-1,0,1,0],"goal":[0,0,0,-1,0,1,0]}"#;
    let (code, body) = problem(post_raw(&server, "application/json", huge).await).await;
    assert_eq!(code, 400);
    assert!(
        body["detail"]
            .as_str()
            .unwrap()
            .contains("start[0]: number out of range"),
        "{body}"
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn wrong_content_type_is_415_and_missing_is_415() {
    let server = TestServer::start().await;
    let body = map3_request().to_string();
    let (code, problem_body) = problem(post_raw(&server, "text/plain", &body).await).await;
    assert_eq!(code, 415);
    assert_eq!(
        problem_body["detail"],
        "content-type: expected application/json"
    );
    let response = server
        .client
        .post(server.url("/v1/plan"))
        .body(body.clone())
        .send()
        .await
        .unwrap();
    assert_eq!(problem(response).await.0, 415);
    let charset = post_raw(&server, "application/json; charset=utf-8", &body).await;
    assert_eq!(charset.status(), 200);
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn oversized_bodies_are_413_and_too_many_boxes_422() {
    let mut config = ServeConfig::for_tests();
    config.max_body_bytes = 2048;
    config.max_boxes = 3;
    let server = TestServer::with_config(config).await;
    let big_text = format!("# {}\nblock 0 0 0 1 1 1\n", "x".repeat(4096));
    let (code, body) = problem(
        server
            .post_plan(&with("map", json!({ "text": big_text })))
            .await,
    )
    .await;
    assert_eq!(code, 413, "{body}");
    let boxes = json!({ "boxes": vec![[2.0, 2.0, 2.0, 2.1, 2.1, 2.1]; 4] });
    let (code, body) = problem(server.post_plan(&with("map", boxes)).await).await;
    assert_eq!(code, 422);
    assert_eq!(body["detail"], "map: 4 boxes is more than the limit of 3");
    let text = "block 2 2 2 3 3 3\n".repeat(4);
    let (code, body) = problem(
        server
            .post_plan(&with("map", json!({ "text": text })))
            .await,
    )
    .await;
    assert_eq!(code, 422);
    assert_eq!(body["detail"], "map: 4 boxes is more than the limit of 3");
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn unknown_routes_methods_and_maps_are_problem_documents() {
    let server = TestServer::start().await;
    let (code, body) = problem(server.get("/v1/nothing").await).await;
    assert_eq!(
        (code, body["detail"].as_str().unwrap()),
        (404, "path: no route for /v1/nothing")
    );
    let (code, body) = problem(server.get("/v1/plan").await).await;
    assert_eq!(
        (code, body["detail"].as_str().unwrap()),
        (405, "method: GET is not allowed on /v1/plan")
    );
    let (code, body) = problem(server.get("/v1/maps/map9").await).await;
    assert_eq!(
        (code, body["detail"].as_str().unwrap()),
        (404, "map: no built-in map named \"map9\"")
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn bad_requests_do_not_disturb_a_plan_running_beside_them() {
    let server = TestServer::start().await;
    let running = {
        let client = server.client.clone();
        let url = server.url("/v1/plan");
        tokio::spawn(async move {
            client
                .post(url)
                .json(&endless_request(800))
                .send()
                .await
                .unwrap()
        })
    };
    super::util::until_busy(&server.addr.to_string(), 1).await;
    for (request, status, _) in bad_requests() {
        assert_eq!(server.post_plan(&request).await.status(), status);
    }
    let response = running.await.unwrap();
    assert_eq!(response.status(), 200);
    let body: Value = response.json().await.unwrap();
    assert_eq!(body["status"], "timeout");
    let good = server
        .plan_ok(&json!({ "map": "map3", "start": MAP3_START, "goal": MAP3_GOAL }))
        .await;
    assert_eq!(good["status"], "reached");
    server.stop().await;
}
