//! The real binary: SIGTERM finishes the plan in flight, refuses new work, exits 0.

use crate::process::ServeProcess;
use crate::util::endless_request;
use std::process::Command;
use std::time::Duration;

#[tokio::test(flavor = "multi_thread")]
async fn sigterm_finishes_plans_in_flight_and_exits_cleanly() {
    let server = ServeProcess::start(&[]);
    let addr = server.addr.clone();
    let client = reqwest::Client::new();
    let url = format!("http://{addr}/v1/plan");
    let in_flight = tokio::spawn({
        let client = client.clone();
        let url = url.clone();
        async move { client.post(url).json(&endless_request(1500)).send().await }
    });
    tokio::time::sleep(Duration::from_millis(300)).await;
    let killed = Command::new("kill")
        .args(["-TERM", &server.child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    tokio::time::sleep(Duration::from_millis(200)).await;
    let late = reqwest::Client::new()
        .post(&url)
        .json(&endless_request(100))
        .send()
        .await;
    match late {
        Err(err) => assert!(err.is_connect(), "{err}"),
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
}
