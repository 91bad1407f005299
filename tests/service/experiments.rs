//! `POST /v1/experiments` over a real listener: the event stream, resuming, cell ranges,
//! refusals, hang-up and the experiments' share of the workers.

use super::util::{TestServer, problem, readyz_until, until_busy};
use panda_planner::config::ServeConfig;
use serde_json::{Value, json};
use std::time::{Duration, Instant};
use tokio::sync::mpsc;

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

/// An experiment of `seeds` cells that each run the field for their whole `timeout_ms` (status
/// `timeout`): an open scene with nothing to hit, no local-minimum test and a tolerance the
/// field's fixed steps never meet.
fn deadline_bound(timeout_ms: u64, seeds: u32) -> Value {
    json!({
        "problems": [{"map": {"boxes": []}, "name": "open",
                      "start": [0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.7],
                      "goal": [0.5, 0.3, 0.0, -1.2, 0.0, 1.8, 0.7]}],
        "grid": {"tolerance": [1e-6]},
        "seeds": seeds,
        "timeout_ms": timeout_ms,
        "planner": "apf",
        "params": {"minimum_progress": 0, "max_iterations": 1000000000u64, "step_size": 0.03}
    })
}

#[tokio::test]
async fn a_client_that_hangs_up_stops_its_experiment() {
    let server = TestServer::start().await;
    let mut response = post(
        &server,
        "/v1/experiments",
        &deadline_bound(10_000, 20),
        None,
    )
    .await;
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

/// The `cell` events of an experiment's stream as they arrive, read by a task of their own.
fn cell_events(mut response: reqwest::Response) -> mpsc::UnboundedReceiver<SseEvent> {
    let (cells, arrivals) = mpsc::unbounded_channel();
    tokio::spawn(async move {
        let mut text = String::new();
        while let Ok(Some(chunk)) = response.chunk().await {
            text.push_str(&String::from_utf8_lossy(&chunk));
            let Some(complete) = text.rfind("\n\n") else {
                continue;
            };
            for event in parse_events(&text[..complete]) {
                if event.name == "cell" && cells.send(event).is_err() {
                    return;
                }
            }
            text.drain(..complete + 2);
        }
    });
    arrivals
}

#[tokio::test]
async fn experiments_hold_at_most_half_the_workers_so_plans_find_one_free() {
    let mut config = ServeConfig::for_tests();
    config.workers = Some(2);
    let server = TestServer::with_config(config).await;
    let addr = server.addr.to_string();
    let response = post(&server, "/v1/experiments", &deadline_bound(1000, 8), None).await;
    assert_eq!(response.status(), 200);
    let mut cells = cell_events(response);

    // Cell 0 ran its whole second; cell 1 takes the experiment's one slot.
    let first = cells.recv().await.expect("cell 0");
    assert_eq!(first.data["status"], "timeout", "{}", first.data);
    assert!(first.data["planning_time_ms"].as_f64().unwrap() >= 1000.0);
    until_busy(&addr, 1).await;

    // A plan finds the other worker free: it is answered while cell 1 still runs.
    let plan = server
        .plan_ok(&json!({"map": "map3", "start": super::util::MAP3_START, "goal": super::util::MAP3_GOAL}))
        .await;
    assert!(plan["status"].is_string());
    assert!(
        cells.try_recv().is_err(),
        "the plan waited for the experiment's cell to end"
    );

    // Through at least two cell turnovers, the experiment runs on one worker, never two.
    let client = reqwest::Client::new();
    let mut busy = Vec::new();
    let watched = Instant::now();
    while watched.elapsed() < Duration::from_millis(2500) {
        let ready: Value = client
            .get(format!("http://{addr}/readyz"))
            .send()
            .await
            .unwrap()
            .json()
            .await
            .unwrap();
        busy.push(ready["busy"].as_u64().unwrap());
        tokio::time::sleep(Duration::from_millis(2)).await;
    }
    let mut turned_over = 0;
    while cells.try_recv().is_ok() {
        turned_over += 1;
    }
    assert!(turned_over >= 2, "{turned_over} cells ended while looking");
    let running = busy.iter().filter(|&&b| b == 1).count();
    assert!(
        busy.iter().all(|&b| b <= 1),
        "the experiment held both workers: /readyz busy {busy:?}"
    );
    assert!(
        running * 10 >= busy.len() * 9,
        "a cell ran in only {running} of {} looks",
        busy.len()
    );
    server.stop().await;
}
