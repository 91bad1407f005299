//! `POST /v1/experiments` over a real listener: the event stream, resuming, cell ranges,
//! refusals, hang-up and the experiments' share of the workers.

use crate::util::{TestServer, problem, readyz_until, until_busy};
use panda_planner::config::ServeConfig;
use serde_json::{Value, json};
use std::time::Duration;

/// One parsed SSE event.
#[derive(Debug, Clone)]
pub struct SseEvent {
    pub name: String,
    pub id: Option<String>,
    pub data: Value,
}

fn parse_events(text: &str) -> Vec<SseEvent> {
    text.split("\n\n")
        .filter_map(|block| {
            let (mut name, mut id, mut data) = (None, None, None);
            for line in block.lines() {
                if let Some(v) = line
                    .strip_prefix("event: ")
                    .or_else(|| line.strip_prefix("event:"))
                {
                    name = Some(v.to_string());
                } else if let Some(v) = line
                    .strip_prefix("id: ")
                    .or_else(|| line.strip_prefix("id:"))
                {
                    id = Some(v.to_string());
                } else if let Some(v) = line
                    .strip_prefix("data: ")
                    .or_else(|| line.strip_prefix("data:"))
                {
                    data = Some(serde_json::from_str(v).expect("event data is JSON"));
                }
            }
            Some(SseEvent {
                name: name?,
                id,
                data: data?,
            })
        })
        .collect()
}

async fn post(
    server: &TestServer,
    path: &str,
    body: &Value,
    last_event_id: Option<&str>,
) -> reqwest::Response {
    let mut request = server.client.post(server.url(path)).json(body);
    if let Some(id) = last_event_id {
        request = request.header("last-event-id", id);
    }
    request.send().await.expect("request sent")
}

/// The whole stream of an experiment that must be accepted.
pub async fn run(
    server: &TestServer,
    path: &str,
    body: &Value,
    last_event_id: Option<&str>,
) -> Vec<SseEvent> {
    let response = post(server, path, body, last_event_id).await;
    assert_eq!(response.status(), 200, "{body}");
    assert_eq!(response.headers()["content-type"], "text/event-stream");
    parse_events(&response.text().await.unwrap())
}

/// Four cells on map1's and map3's course pairs: 2 problems × 2 settings × ... seeds 1.
fn small() -> Value {
    json!({
        "problems": [{"course_pair": "map1-demo"}, {"course_pair": "map3-demo"}],
        "grid": {"step_size": [0.02, 0.03]},
        "seeds": [3],
        "timeout_ms": 20000
    })
}

/// A cell without its wall-clock time, for comparing runs.
fn deterministic(cell: &Value) -> Value {
    let mut cell = cell.clone();
    cell.as_object_mut().unwrap().remove("planning_time_ms");
    cell
}

pub fn cells(events: &[SseEvent]) -> Vec<&SseEvent> {
    events.iter().filter(|e| e.name == "cell").collect()
}

/// The cells of a stream without their wall-clock times.
fn deterministic_cells(events: &[SseEvent]) -> Vec<Value> {
    cells(events)
        .iter()
        .map(|c| deterministic(&c.data))
        .collect()
}

#[tokio::test]
async fn an_experiment_streams_its_cells_in_order_then_a_summary_per_setting() {
    let server = TestServer::start().await;
    let events = run(&server, "/v1/experiments", &small(), None).await;
    assert_eq!(events[0].name, "experiment");
    assert_eq!(events[0].data["total"], 4);
    assert_eq!(events[0].data["problems"][1]["name"], "map3-demo");
    assert_eq!(events[0].data["settings"][1], json!({"step_size": 0.03}));
    assert_eq!(events[1].name, "progress");
    let cells = cells(&events);
    let ids: Vec<&str> = cells.iter().map(|c| c.id.as_deref().unwrap()).collect();
    assert_eq!(ids, ["0", "1", "2", "3"]);
    for (i, cell) in cells.iter().enumerate() {
        assert_eq!(cell.data["index"], i);
        assert_eq!(cell.data["seed"], 3);
        assert!(cell.data["status"].is_string());
        assert!(cell.data["convergence"].as_array().unwrap().len() >= 2);
    }
    // The cell's request plans the same plan again through POST /v1/plan.
    let problem = &events[0].data["problems"][1];
    let mut request = cells[3].data["request"].clone();
    for key in ["map", "start", "goal"] {
        request[key] = problem[key].clone();
    }
    let plan = server.plan_ok(&request).await;
    assert_eq!(plan["status"], cells[3].data["status"]);
    assert_eq!(
        plan["diagnostics"]["iterations"],
        cells[3].data["iterations"]
    );
    let summaries: Vec<&SseEvent> = events.iter().filter(|e| e.name == "summary").collect();
    assert_eq!(summaries.len(), 2);
    assert_eq!(summaries[0].data["cells"], 2);
    assert_eq!(summaries[0].data["values"], json!({"step_size": 0.02}));
    let end = events.last().unwrap();
    assert_eq!(
        (end.name.as_str(), &end.data["done"], &end.data["total"]),
        ("end", &json!(4), &json!(4))
    );
    server.stop().await;
}

#[tokio::test]
async fn resumed_cells_equal_the_uninterrupted_runs() {
    let server = TestServer::start().await;
    let whole = deterministic_cells(&run(&server, "/v1/experiments", &small(), None).await);
    let after_one = run(&server, "/v1/experiments", &small(), Some("1")).await;
    assert_eq!(after_one[0].data["from_cell"], 2);
    assert_eq!(deterministic_cells(&after_one), whole[2..]);
    let from_one = run(&server, "/v1/experiments?from_cell=1", &small(), None).await;
    assert_eq!(deterministic_cells(&from_one), whole[1..]);
    server.stop().await;
}

#[tokio::test]
async fn cell_ranges_run_as_separate_streams_give_the_whole_runs_cells() {
    let server = TestServer::start().await;
    let whole = deterministic_cells(&run(&server, "/v1/experiments", &small(), None).await);
    let mut joined = Vec::new();
    for (from, to) in [(0, 1), (1, 3), (3, 3), (3, 4)] {
        let path = format!("/v1/experiments?from_cell={from}&to_cell={to}");
        let events = run(&server, &path, &small(), None).await;
        assert_eq!(
            (&events[0].data["from_cell"], &events[0].data["to_cell"]),
            (&json!(from), &json!(to))
        );
        let end = events.last().unwrap();
        assert_eq!(
            (end.name.as_str(), &end.data["done"], &end.data["total"]),
            ("end", &json!(to), &json!(4))
        );
        let summaries: Vec<&SseEvent> = events.iter().filter(|e| e.name == "summary").collect();
        let counted: u64 = summaries
            .iter()
            .map(|s| s.data["cells"].as_u64().unwrap())
            .sum();
        assert_eq!(
            counted,
            (to - from) as u64,
            "summaries over this range's cells"
        );
        joined.extend(deterministic_cells(&events));
    }
    assert_eq!(joined, whole);
    // After Last-Event-ID, up to to_cell.
    let events = run(&server, "/v1/experiments?to_cell=3", &small(), Some("0")).await;
    let ids: Vec<&str> = cells(&events)
        .iter()
        .map(|c| c.id.as_deref().unwrap())
        .collect();
    assert_eq!(ids, ["1", "2"]);
    server.stop().await;
}

#[tokio::test]
async fn bad_cell_ranges_are_refused_naming_the_parameter() {
    let server = TestServer::start().await;
    for (path, status, detail) in [
        (
            "/v1/experiments?to_cell=5",
            422,
            "to_cell = 5: must be at most 4 (the experiment's cell count)",
        ),
        (
            "/v1/experiments?from_cell=3&to_cell=2",
            422,
            "to_cell = 2: must be at least the first cell run (3)",
        ),
        (
            "/v1/experiments?to_cell=-1",
            422,
            "to_cell = \"-1\": expected a cell index",
        ),
    ] {
        let (got, body) = problem(post(&server, path, &small(), None).await).await;
        assert_eq!(
            (got, body["detail"].as_str().unwrap()),
            (status, detail),
            "{path}"
        );
    }
    let ready: Value = server.get("/readyz").await.json().await.unwrap();
    assert_eq!(ready["busy"], 0, "nothing ran");
    server.stop().await;
}

#[tokio::test]
async fn bad_experiments_are_refused_before_anything_runs() {
    let mut config = ServeConfig::for_tests();
    config.max_experiment_cells = 3;
    let server = TestServer::with_config(config).await;
    let with = |patch: Value| {
        let mut document = small();
        for (k, v) in patch.as_object().unwrap() {
            document[k] = v.clone();
        }
        document
    };
    let cases = [
        (
            with(json!({"grid": {"alpha": [1]}})),
            None,
            400,
            "grid.alpha: unknown field `alpha`",
        ),
        (with(json!({"grid": {}})), None, 422, "grid: no parameters"),
        (
            with(json!({"grid": {"step_size": [5]}})),
            None,
            422,
            "grid.step_size[0]: params.step_size = 5: must be > 0 and <= 1",
        ),
        (
            small(),
            None,
            422,
            "cells: 2 problems × 2 settings × 1 seeds = 4 cells is more than the limit of 3 (PANDA_PLANNER_MAX_EXPERIMENT_CELLS)",
        ),
        (
            with(json!({"grid": {"step_size": [0.02]}})),
            Some("abc"),
            400,
            "Last-Event-ID: expected a cell index, got \"abc\"",
        ),
        (
            with(json!({"grid": {"step_size": [0.02]}})),
            Some("7"),
            422,
            "from_cell = 8: must be at most 2 (the experiment's cell count)",
        ),
    ];
    for (body, last_event_id, status, detail) in cases {
        let (got, body) =
            problem(post(&server, "/v1/experiments", &body, last_event_id).await).await;
        assert_eq!(got, status, "{body}");
        let text = body["detail"].as_str().unwrap();
        assert!(text.starts_with(detail), "{text}");
    }
    let ready: Value = server.get("/readyz").await.json().await.unwrap();
    assert_eq!(ready["busy"], 0, "nothing ran");
    server.stop().await;
}

/// Cells that plan until their 10 s deadline: the local-minimum test off, no iteration cap
/// that matters, a tolerance the field never meets on map2.
fn slow() -> Value {
    json!({
        "problems": [{"course_pair": "map2-demo"}],
        "grid": {"tolerance": [1e-6]},
        "seeds": 20,
        "timeout_ms": 10000,
        "planner": "apf",
        "params": {"minimum_progress": 0, "max_iterations": 1000000000u64}
    })
}

#[tokio::test]
async fn a_client_that_hangs_up_stops_its_experiment() {
    let server = TestServer::start().await;
    let mut response = post(&server, "/v1/experiments", &slow(), None).await;
    assert_eq!(response.status(), 200);
    let first = response.chunk().await.unwrap().unwrap();
    assert!(String::from_utf8_lossy(&first).contains("event: experiment"));
    until_busy(&server.addr.to_string(), 1).await;
    drop(response);
    let idle = readyz_until(&server.addr.to_string(), Duration::from_secs(3), |_, r| {
        r["busy"] == 0
    })
    .await;
    assert!(idle.is_ok(), "the running cell was not cancelled: {idle:?}");
    tokio::time::sleep(Duration::from_millis(500)).await;
    let ready: Value = server.get("/readyz").await.json().await.unwrap();
    assert_eq!(
        (ready["busy"].clone(), ready["queued"].clone()),
        (json!(0), json!(0)),
        "no further cell started"
    );
    server.stop().await;
}

#[tokio::test]
async fn experiments_hold_at_most_half_the_workers_so_plans_find_one_free() {
    let mut config = ServeConfig::for_tests();
    config.workers = Some(2);
    let server = TestServer::with_config(config).await;
    let mut response = post(&server, "/v1/experiments", &slow(), None).await;
    assert_eq!(response.status(), 200);
    response.chunk().await.unwrap();
    until_busy(&server.addr.to_string(), 1).await;
    tokio::time::sleep(Duration::from_millis(300)).await;
    // A cell's slot is freed when its job returns, a moment before the pool counts its
    // worker idle, so a snapshot can count the next cell's worker too; an experiment that
    // held both workers would show 2 busy for its 10 s cells, which this poll would see.
    let one = readyz_until(&server.addr.to_string(), Duration::from_secs(2), |_, r| {
        r["busy"] == 1
    })
    .await;
    assert!(
        one.is_ok(),
        "one of two workers for the experiment: {one:?}"
    );
    let started = std::time::Instant::now();
    let plan = server
        .plan_ok(&json!({"map": "map3", "start": crate::util::MAP3_START, "goal": crate::util::MAP3_GOAL}))
        .await;
    assert!(plan["status"].is_string());
    assert!(
        started.elapsed() < Duration::from_secs(9),
        "the plan did not wait for the experiment's 10 s cell"
    );
    drop(response);
    server.stop().await;
}
