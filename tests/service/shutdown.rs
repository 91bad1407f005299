//! The real binary: SIGTERM (a service stop) and SIGINT (Ctrl-C) each finish the plan in
//! flight, refuse new work and exit 0.

use super::util::{endless_request, readyz_until, until_busy};
use crate::common::process::ServeProcess;
use std::process::Command;
use std::time::Duration;

#[tokio::test(flavor = "multi_thread")]
async fn sigterm_finishes_plans_in_flight_and_exits_cleanly() {
    stop_mid_plan("TERM").await;
}

#[tokio::test(flavor = "multi_thread")]
async fn ctrl_c_finishes_plans_in_flight_and_exits_cleanly() {
    stop_mid_plan("INT").await;
}

/// Sends `signal` while a plan runs, then checks that new work is refused, the plan is
/// answered, and the process exits 0 saying so.
async fn stop_mid_plan(signal: &str) {
    let server = ServeProcess::start(&[]);
    let addr = server.addr.clone();
    panda_planner_client::trust::install_ring_provider();
    let client = reqwest::Client::new();
    let url = format!("http://{addr}/v1/plan");
    let in_flight = tokio::spawn({
        let client = client.clone();
        let url = url.clone();
        async move { client.post(url).json(&endless_request(1500)).send().await }
    });
    until_busy(&addr, 1).await;
    let killed = Command::new("kill")
        .args([&format!("-{signal}"), &server.child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    // Shutdown has begun once readiness is withdrawn or the listener is closed.
    let refusing = readyz_until(&addr, Duration::from_secs(2), |status, _| {
        status != Some(200)
    });
    if let Err((status, body)) = refusing.await {
        panic!("{signal}: still ready 2 s after the signal: {status:?} {body}");
    }
    let late = reqwest::Client::new()
        .post(&url)
        .json(&endless_request(100))
        .send()
        .await;
    // Refused either way: a 503, a closed listener, or a connection the kernel had queued
    // and the closing listener dropped before the request was read.
    match late {
        Err(err) => assert!(err.is_connect() || err.is_request(), "{err}"),
        Ok(response) => assert_eq!(response.status(), 503),
    }
    let response = in_flight
        .await
        .unwrap()
        .expect("the plan in flight is answered");
    assert_eq!(response.status(), 200);
    let body: serde_json::Value = response.json().await.unwrap();
    assert_eq!(body["status"], "timeout");
    let (status, logs) = server.wait();
    assert!(status.success(), "exit status {status}");
    assert!(logs.contains("shutting down"), "{logs}");
    assert!(logs.contains(&format!("SIG{signal} received")), "{logs}");
}
