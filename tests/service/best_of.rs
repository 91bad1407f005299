//! Best-of-N plan requests (`attempts`, `best_by`) over real sockets: the winner against the
//! same seeds planned one by one, determinism, bad values, the shared deadline, hang-up and
//! the share of the workers one request may hold.

use super::util::{
    TestServer, endless_request, plan_and_hang_up, pool_config, pool_drains, problem, readyz_until,
};
use panda_planner::config::ServeConfig;
use serde_json::{Value, json};
use std::time::{Duration, Instant};

fn config(workers: u16) -> ServeConfig {
    pool_config(workers, 4)
}

/// RRT-Connect on map2 around its boxes: every seed finds another path, so the attempts
/// differ in length and duration.
fn sampled_request(seed: u64) -> Value {
    json!({
        "map": "map2",
        "start": [0.0, 0.4, 0.0, -2.5, 0.0, 2.7, 0.707],
        "goal": [1.9, 1.57, -1.57, -1.57, 1.57, 1.57, 0.707],
        "planner": "rrt_connect", "seed": seed, "timeout_ms": 20000
    })
}

fn with(mut body: Value, extra: Value) -> Value {
    for (key, value) in extra.as_object().unwrap() {
        body[key] = value.clone();
    }
    body
}

fn f64_at(body: &Value, pointer: &str) -> f64 {
    body.pointer(pointer)
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("{pointer} in {body}"))
}

/// The measure `best_by` ranks a single answer by.
fn measure(body: &Value, best_by: &str) -> f64 {
    match best_by {
        "path_length" => f64_at(body, "/diagnostics/path_length"),
        _ => f64_at(body, "/trajectory/duration"),
    }
}

/// Plans `attempts` seeds from `seed` in one request and each seed alone, and checks the
/// winner against the single answers.
async fn best_is_the_least_of_the_seeds_alone(best_by: &str) {
    let server = TestServer::with_config(config(4)).await;
    let (seed, attempts) = (40, 5);
    let best = server
        .plan_ok(&with(
            sampled_request(seed),
            json!({"attempts": attempts, "best_by": best_by}),
        ))
        .await;
    let report = &best["diagnostics"]["attempts"];
    assert_eq!(report["requested"], attempts, "{report}");
    assert_eq!(report["ran"], attempts, "{report}");
    assert_eq!(report["best_by"], best_by);
    let mut alone = Vec::new();
    for (i, attempt) in (seed..seed + attempts).zip(report["attempts"].as_array().unwrap()) {
        let single = server.plan_ok(&sampled_request(i)).await;
        assert!(
            single["diagnostics"]["attempts"].is_null(),
            "one attempt, no report"
        );
        assert_eq!(attempt["seed"], i);
        assert_eq!(attempt["status"], single["status"], "seed {i}");
        assert_eq!(
            attempt["path_length"], single["diagnostics"]["path_length"],
            "seed {i}"
        );
        assert_eq!(
            attempt["duration"], single["trajectory"]["duration"],
            "seed {i}"
        );
        alone.push((i, single));
    }
    let reached: Vec<&(u64, Value)> = alone
        .iter()
        .filter(|(_, b)| b["status"] == "reached")
        .collect();
    assert_eq!(report["reached"], reached.len());
    assert!(reached.len() >= 2, "too few seeds reached to compare");
    let (least_seed, least) = reached
        .iter()
        .min_by(|a, b| measure(&a.1, best_by).total_cmp(&measure(&b.1, best_by)))
        .map(|(seed, body)| (*seed, body))
        .unwrap();
    let most = reached
        .iter()
        .map(|(_, b)| measure(b, best_by))
        .fold(0.0, f64::max);
    assert!(
        most > measure(least, best_by),
        "the seeds' plans should differ"
    );
    assert_eq!(report["winner_seed"], least_seed, "{report}");
    assert_eq!(best["diagnostics"]["seed"], least_seed);
    assert_eq!(measure(&best, best_by), measure(least, best_by));
    // The winning seed, sent alone, plans the same answer.
    assert_eq!(best["path"], least["path"]);
    assert_eq!(
        best["trajectory"]["waypoints"],
        least["trajectory"]["waypoints"]
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn best_by_path_length_is_the_shortest_of_the_seeds_planned_alone() {
    best_is_the_least_of_the_seeds_alone("path_length").await;
}

#[tokio::test(flavor = "multi_thread")]
async fn best_by_duration_is_the_fastest_trajectory_of_the_seeds_planned_alone() {
    best_is_the_least_of_the_seeds_alone("duration").await;
}

#[tokio::test(flavor = "multi_thread")]
async fn the_same_request_gets_the_same_answer() {
    let server = TestServer::with_config(config(4)).await;
    let body = with(sampled_request(7), json!({"attempts": 4}));
    let first = server.plan_ok(&body).await;
    let second = server.plan_ok(&body).await;
    assert_eq!(first["path"], second["path"]);
    let attempts = |b: &Value| b["diagnostics"]["attempts"]["attempts"].clone();
    assert_eq!(attempts(&first), attempts(&second));
    assert_eq!(
        first["diagnostics"]["attempts"]["winner_seed"],
        second["diagnostics"]["attempts"]["winner_seed"]
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn attempts_out_of_range_and_unknown_criteria_are_refused_naming_the_field() {
    let mut limited = config(2);
    limited.max_attempts = 3;
    let server = TestServer::with_config(limited).await;
    let cases = [
        (
            json!({"attempts": 0}),
            422,
            "attempts = 0: must be between 1 and 3",
        ),
        (
            json!({"attempts": 4}),
            422,
            "attempts = 4: must be between 1 and 3",
        ),
        (
            json!({"attempts": 2, "best_by": "time"}),
            422,
            "best_by: unknown criterion \"time\" (expected one of path_length, duration)",
        ),
        (
            json!({"attempts": -1}),
            400,
            "attempts: invalid value: integer `-1`",
        ),
        (
            json!({"attempts": "two"}),
            400,
            "attempts: invalid type: string \"two\"",
        ),
        (
            json!({"best_by": 3}),
            400,
            "best_by: invalid type: integer `3`",
        ),
    ];
    for (extra, status, detail) in cases {
        let response = server
            .post_plan(&with(sampled_request(0), extra.clone()))
            .await;
        let (got, body) = problem(response).await;
        assert_eq!(got, status, "{extra}: {body}");
        let text = body["detail"].as_str().unwrap();
        assert!(text.starts_with(detail), "{extra}: {text}");
    }
    // The bound is the server's: the default allows 16.
    let server_default = TestServer::with_config(config(2)).await;
    let response = server_default
        .post_plan(&with(sampled_request(0), json!({"attempts": 17})))
        .await;
    let (status, body) = problem(response).await;
    assert_eq!(
        (status, body["detail"].as_str().unwrap()),
        (422, "attempts = 17: must be between 1 and 16")
    );
    server.stop().await;
    server_default.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn the_deadline_bounds_every_attempt_and_no_attempt_starts_after_it() {
    let server = TestServer::with_config(config(4)).await;
    let started = Instant::now();
    let body = server
        .plan_ok(&with(endless_request(400), json!({"attempts": 6})))
        .await;
    let elapsed = started.elapsed();
    assert!(
        elapsed < Duration::from_millis(1500),
        "answered after {elapsed:?}"
    );
    let report = &body["diagnostics"]["attempts"];
    // Half of the 4 workers: two attempts ran until the deadline; the rest never started.
    assert_eq!(
        (report["requested"].clone(), report["ran"].clone()),
        (json!(6), json!(2)),
        "{report}"
    );
    assert_eq!(report["reached"], 0);
    for attempt in report["attempts"].as_array().unwrap() {
        assert_eq!(attempt["status"], "timeout", "{report}");
    }
    assert_eq!(body["status"], "timeout");
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_client_that_hangs_up_cancels_every_attempt() {
    let server = TestServer::with_config(config(4)).await;
    let endless = with(endless_request(20_000), json!({"attempts": 4}));
    plan_and_hang_up(&server, &endless, Duration::from_millis(300)).await;
    assert!(
        pool_drains(&server, Duration::from_secs(2)).await,
        "abandoned attempts kept their workers"
    );
    let metrics = server.get("/metrics").await.text().await.unwrap();
    assert!(
        metrics.contains(r#"panda_planner_plans_total{status="cancelled"} 2"#),
        "both running attempts cancelled, none started after: {metrics}"
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_best_of_n_request_holds_at_most_half_the_workers_and_others_are_served() {
    let server = TestServer::with_config(config(2)).await;
    let client = server.client.clone();
    let url = server.url("/v1/plan");
    let greedy = tokio::spawn(async move {
        let body = with(endless_request(1500), json!({"attempts": 8}));
        client.post(url).json(&body).send().await.unwrap()
    });
    let addr = server.addr.to_string();
    readyz_until(&addr, Duration::from_secs(2), |_, ready| ready["busy"] == 1)
        .await
        .expect("the best-of-N request runs");
    // A plan that arrives meanwhile finds the other worker free: it is answered while the
    // best-of-N request still runs.
    let request = sampled_request(1);
    let response = server.post_plan(&request).await;
    assert_eq!(response.status(), 200);
    let single: Value = response.json().await.unwrap();
    assert_eq!(single["status"], "reached");
    assert!(
        !greedy.is_finished(),
        "the plan waited for the best-of-N request"
    );
    // Re-checked once the timing is taken: the check is the test's time, not the service's.
    assert!(server.recheck(&request, &single), "a reached plan");
    let greedy: Value = greedy.await.unwrap().json().await.unwrap();
    let report = &greedy["diagnostics"]["attempts"];
    assert_eq!(
        report["ran"], 1,
        "one worker for the whole deadline: {report}"
    );
    server.stop().await;
}
