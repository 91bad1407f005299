//! Deadlines, overload, disconnects and concurrency beyond the pool, over real sockets.

use super::util::{
    TestServer, endless_request, map3_request, plan_and_hang_up, pool_config as config,
    pool_drains, readyz_until,
};
use serde_json::Value;
use std::time::{Duration, Instant};

#[tokio::test(flavor = "multi_thread")]
async fn the_deadline_stops_a_billion_iteration_plan_with_its_partial_path() {
    let server = TestServer::start().await;
    let response = server.post_plan(&endless_request(300)).await;
    assert_eq!(response.status(), 200);
    let body: Value = response.json().await.unwrap();
    assert_eq!(body["status"], "timeout");
    assert_eq!(
        body["diagnostics"]["params"]["max_iterations"],
        1_000_000_000u64
    );
    let planned = body["diagnostics"]["planning_time_ms"].as_f64().unwrap();
    assert!(
        (300.0..550.0).contains(&planned),
        "planner ran {planned} ms for a 300 ms deadline"
    );
    let iterations = body["diagnostics"]["iterations"].as_u64().unwrap();
    assert!(iterations > 100, "only {iterations} iterations in 300 ms");
    assert_eq!(body["path_rows"]["total"].as_u64().unwrap(), iterations + 1);
    assert!(pool_drains(&server, Duration::from_secs(1)).await);
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn beyond_the_queue_the_answer_is_an_immediate_503_with_retry_after() {
    let server = TestServer::with_config(config(1, 1)).await;
    let mut running = Vec::new();
    for _ in 0..2 {
        let client = server.client.clone();
        let url = server.url("/v1/plan");
        running.push(tokio::spawn(async move {
            client
                .post(url)
                .json(&endless_request(1000))
                .send()
                .await
                .unwrap()
        }));
    }
    let admitted = readyz_until(
        &server.addr.to_string(),
        Duration::from_secs(2),
        |_, ready| ready["busy"] == 1 && ready["queued"] == 1,
    )
    .await;
    if let Err((_, ready)) = admitted {
        panic!("the two plans were not admitted: {ready}");
    }
    let asked = Instant::now();
    let refused = server.post_plan(&map3_request()).await;
    assert!(
        asked.elapsed() < Duration::from_millis(500),
        "503 must not wait for a worker"
    );
    assert_eq!(refused.status(), 503);
    assert_eq!(refused.headers()["retry-after"], "1");
    let (_, body) = super::util::problem(refused).await;
    assert!(body["detail"].as_str().unwrap().contains("busy"));
    for plan in running {
        let response = plan.await.unwrap();
        assert_eq!(response.status(), 200);
    }
    let metrics = server.get("/metrics").await.text().await.unwrap();
    assert!(
        metrics.contains(r#"panda_planner_rejected_requests_total{reason="overloaded"} 1"#),
        "{metrics}"
    );
    assert!(pool_drains(&server, Duration::from_secs(1)).await);
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn more_clients_than_workers_are_all_served() {
    let server = TestServer::with_config(config(2, 4)).await;
    let plans: Vec<_> = (0..8)
        .map(|_| {
            let client = server.client.clone();
            let url = server.url("/v1/plan");
            tokio::spawn(
                async move { client.post(url).json(&map3_request()).send().await.unwrap() },
            )
        })
        .collect();
    for plan in plans {
        let response = plan.await.unwrap();
        assert_eq!(response.status(), 200);
        let body: Value = response.json().await.unwrap();
        assert_eq!(body["status"], "reached");
        assert!(server.recheck(&map3_request(), &body), "a reached plan");
    }
    assert!(pool_drains(&server, Duration::from_secs(1)).await);
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_client_that_hangs_up_cancels_its_plan_and_frees_the_worker() {
    let server = TestServer::with_config(config(1, 0)).await;
    plan_and_hang_up(
        &server,
        &endless_request(20_000),
        Duration::from_millis(200),
    )
    .await;
    assert!(
        pool_drains(&server, Duration::from_secs(2)).await,
        "the abandoned plan kept its worker"
    );
    let metrics = server.get("/metrics").await.text().await.unwrap();
    assert!(
        metrics.contains(r#"panda_planner_plans_total{status="cancelled"} 1"#),
        "{metrics}"
    );
    let body = server.plan_ok(&map3_request()).await;
    assert_eq!(body["status"], "reached");
    server.stop().await;
}
