//! Helpers: start a server on 127.0.0.1:0 with a given configuration, and request bodies.

use crate::common::dense_check::plan::recheck_plan;
use panda_planner::config::ServeConfig;
use panda_planner::http::{AppState, serve};
use serde_json::{Value, json};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::{Duration, Instant};
use tokio::net::TcpListener;
use tokio::sync::oneshot;
use tokio::task::JoinHandle;

pub const MAP3_START: [f64; 7] = [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707];
pub const MAP3_GOAL: [f64; 7] = [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707];

/// A configuration inside the Panda's limits in which the hand is inside Franka's
/// self-collision capsule of link 1 (by 6 cm even without the margin) (the same one as `tests/common`).
pub const SELF_COLLIDING: [f64; 7] = [-0.083, -1.557, 2.457, -2.755, 1.098, 1.039, 1.764];

/// A service running in this process on an ephemeral port.
pub struct TestServer {
    pub addr: SocketAddr,
    pub client: reqwest::Client,
    /// Where the server finds the robot's meshes, for the dense re-check.
    assets_dir: PathBuf,
    stop: Option<oneshot::Sender<()>>,
    task: Option<JoinHandle<std::io::Result<()>>>,
}

impl TestServer {
    pub async fn start() -> Self {
        Self::with_config(ServeConfig::for_tests()).await
    }

    pub async fn with_config(config: ServeConfig) -> Self {
        let listener = TcpListener::bind(config.addr).await.expect("bind loopback");
        let addr = listener.local_addr().unwrap();
        let state = AppState::new(&config);
        let assets_dir = config.assets_dir.clone();
        let (stop, stopped) = oneshot::channel::<()>();
        let task = tokio::spawn(serve(listener, state.clone(), async move {
            let _ = stopped.await;
        }));
        panda_planner_client::trust::install_ring_provider();
        TestServer {
            addr,
            client: reqwest::Client::new(),
            assets_dir,
            stop: Some(stop),
            task: Some(task),
        }
    }

    pub fn url(&self, path: &str) -> String {
        format!("http://{}{path}", self.addr)
    }

    pub async fn post_plan(&self, body: &Value) -> reqwest::Response {
        self.client
            .post(self.url("/v1/plan"))
            .json(body)
            .send()
            .await
            .expect("request sent")
    }

    /// Posts a plan request that must be answered `200`, and returns the response body, whose
    /// path and trajectory, when it reached, have passed the dense re-check.
    pub async fn plan_ok(&self, body: &Value) -> Value {
        let response = self.post_plan(body).await;
        assert_eq!(response.status(), 200, "plan request {body}");
        let plan = response.json().await.expect("a JSON plan response");
        self.recheck(body, &plan);
        plan
    }

    /// The dense re-check of the plan this server answered to `request`
    /// ([`recheck_plan`]: nothing unless it reached); whether it re-checked.
    pub fn recheck(&self, request: &Value, plan: &Value) -> bool {
        recheck_plan(request, plan, &self.assets_dir)
    }

    pub async fn get(&self, path: &str) -> reqwest::Response {
        self.client
            .get(self.url(path))
            .send()
            .await
            .expect("request sent")
    }

    /// Signals shutdown and waits for the server to finish its plans and stop.
    pub async fn stop(mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(task) = self.task.take() {
            task.await
                .expect("server task")
                .expect("server stopped cleanly");
        }
    }
}

/// Polls `GET /readyz` of the service at `addr` every 5 ms until `done` holds of its status
/// and body (`None` and a null body once the service no longer answers), for at most
/// `limit`: the body that satisfied `done`, or the last status and body seen.
pub async fn readyz_until(
    addr: &str,
    limit: Duration,
    done: impl Fn(Option<u16>, &Value) -> bool,
) -> Result<Value, (Option<u16>, Value)> {
    panda_planner_client::trust::install_ring_provider();
    let client = reqwest::Client::new();
    let started = Instant::now();
    loop {
        let (status, body) = match client.get(format!("http://{addr}/readyz")).send().await {
            Ok(response) => (
                Some(response.status().as_u16()),
                response.json().await.unwrap_or(Value::Null),
            ),
            Err(_) => (None, Value::Null),
        };
        if done(status, &body) {
            return Ok(body);
        }
        if started.elapsed() > limit {
            return Err((status, body));
        }
        tokio::time::sleep(Duration::from_millis(5)).await;
    }
}

/// Waits until the pool of the service at `addr` runs `busy` plans, failing the test after
/// 2 s.
pub async fn until_busy(addr: &str, busy: u64) {
    if let Err((status, body)) = readyz_until(addr, Duration::from_secs(2), |_, ready| {
        ready["busy"] == busy
    })
    .await
    {
        panic!("the pool never ran {busy} plans: /readyz {status:?} {body}");
    }
}

/// The test configuration with `workers` planning threads and `queue_per_worker` waiting
/// places per worker.
pub fn pool_config(workers: u16, queue_per_worker: u16) -> ServeConfig {
    let mut config = ServeConfig::for_tests();
    config.workers = Some(workers);
    config.queue_per_worker = queue_per_worker;
    config
}

/// Waits until the pool has nothing running or queued, or gives up after `limit`.
pub async fn pool_drains(server: &TestServer, limit: Duration) -> bool {
    readyz_until(&server.addr.to_string(), limit, |_, ready| {
        ready["busy"] == 0 && ready["queued"] == 0
    })
    .await
    .is_ok()
}

/// Posts `body` as a plan with a client that gives up after `patience`, and checks that it
/// did give up before the answer.
pub async fn plan_and_hang_up(server: &TestServer, body: &Value, patience: Duration) {
    let impatient = reqwest::Client::builder()
        .timeout(patience)
        .build()
        .unwrap();
    let result = impatient
        .post(server.url("/v1/plan"))
        .json(body)
        .send()
        .await;
    assert!(result.is_err(), "the client should have given up");
}

/// A problem answer: status code, content type and body.
pub async fn problem(response: reqwest::Response) -> (u16, Value) {
    let status = response.status().as_u16();
    let content_type = response.headers()["content-type"]
        .to_str()
        .unwrap()
        .to_string();
    assert_eq!(content_type, "application/problem+json", "status {status}");
    let body: Value = response.json().await.unwrap();
    assert_eq!(body["status"], status, "{body}");
    assert!(
        body["type"].as_str().unwrap().starts_with("/problems/"),
        "{body}"
    );
    assert!(body["title"].is_string(), "{body}");
    (status, body)
}

/// The response without what depends on the clock.
pub fn timeless(mut body: Value) -> Value {
    let diagnostics = body["diagnostics"].as_object_mut().unwrap();
    diagnostics.remove("planning_time_ms");
    diagnostics.remove("stage_times");
    for stage in diagnostics["stages"].as_array_mut().unwrap() {
        stage.as_object_mut().unwrap().remove("time_ms");
    }
    diagnostics["final_check"]
        .as_object_mut()
        .unwrap()
        .remove("time_ms");
    body
}

/// The map3 course pair.
pub fn map3_request() -> Value {
    json!({ "map": "map3", "start": MAP3_START, "goal": MAP3_GOAL, "planner": "apf" })
}

/// A plan that cannot converge (no local-minimum test, a tolerance the fixed step size
/// cannot meet), so only its deadline ends it.
pub fn endless_request(timeout_ms: u64) -> Value {
    json!({
        "map": "emptyMap",
        "start": MAP3_START,
        "goal": MAP3_GOAL,
        "timeout_ms": timeout_ms,
        "planner": "apf",
        "params": { "tolerance": 1e-9, "minimum_progress": 0.0, "max_iterations": 1_000_000_000u64 }
    })
}
