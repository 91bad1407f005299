//! Slow and idle clients over raw sockets: half-sent heads, trickled heads, stalled bodies,
//! idle keep-alive connections and connections past the cap, each closed or refused within
//! its bound while ordinary plans are answered.

use super::util::{TestServer, map3_request};
use panda_planner::config::ServeConfig;
use serde_json::Value;
use std::time::{Duration, Instant};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;

const HEAD_MS: u64 = 1_000;
const BODY_MS: u64 = 1_000;
const IDLE_MS: u64 = 2_500;

fn bounded(max_connections: u32) -> ServeConfig {
    let mut config = ServeConfig::for_tests();
    config.connections.head_timeout_ms = HEAD_MS;
    config.connections.body_timeout_ms = BODY_MS;
    config.connections.idle_timeout_ms = IDLE_MS;
    config.connections.max_connections = max_connections;
    config
}

/// Reads until the server closes the connection (end of stream or reset), giving up after
/// `limit`: everything read and when the close came, or `None` if it never did.
async fn until_closed(stream: &mut TcpStream, limit: Duration) -> Option<(Vec<u8>, Instant)> {
    let mut read = Vec::new();
    let mut buffer = [0u8; 4096];
    let deadline = tokio::time::Instant::now() + limit;
    loop {
        match tokio::time::timeout_at(deadline, stream.read(&mut buffer)).await {
            Err(_) => return None,
            Ok(Ok(0)) | Ok(Err(_)) => return Some((read, Instant::now())),
            Ok(Ok(n)) => read.extend_from_slice(&buffer[..n]),
        }
    }
}

fn still_open(stream: &TcpStream) -> bool {
    let mut byte = [0u8; 1];
    matches!(stream.try_read(&mut byte), Err(e) if e.kind() == std::io::ErrorKind::WouldBlock)
}

async fn open_connections(server: &TestServer) -> i64 {
    let text = server.get("/metrics").await.text().await.unwrap();
    metric(&text, "panda_planner_connections_open")
}

fn metric(text: &str, name: &str) -> i64 {
    text.lines()
        .find_map(|line| line.strip_prefix(name)?.strip_prefix(' '))
        .unwrap_or_else(|| panic!("{name} missing from /metrics:\n{text}"))
        .trim()
        .parse()
        .unwrap()
}

/// Closing times of `streams`, which must all close between `earliest` and `latest` after
/// `since`.
async fn all_close_within(
    streams: Vec<TcpStream>,
    since: Instant,
    earliest: Duration,
    latest: Duration,
    what: &str,
) {
    let waits = streams.into_iter().map(|mut stream| {
        tokio::spawn(
            async move { until_closed(&mut stream, latest + Duration::from_secs(5)).await },
        )
    });
    let mut slowest = Duration::ZERO;
    for wait in waits {
        let (_, closed) = wait
            .await
            .unwrap()
            .unwrap_or_else(|| panic!("a {what} connection was never closed"));
        let after = closed.duration_since(since);
        assert!(
            after >= earliest,
            "a {what} connection closed after {after:?}, before its bound"
        );
        slowest = slowest.max(after);
    }
    assert!(
        slowest <= latest,
        "the last {what} connection closed after {slowest:?}"
    );
}

#[tokio::test(flavor = "multi_thread")]
async fn thousands_of_idle_and_half_sent_connections_are_closed_in_their_bounds_while_plans_are_answered()
 {
    let server = TestServer::with_config(bounded(4_000)).await;
    let mut idle = Vec::new();
    let mut half_sent = Vec::new();
    for i in 0..2_000 {
        let mut stream = TcpStream::connect(server.addr).await.expect("connect");
        if i % 2 == 0 {
            stream
                .write_all(b"POST /v1/plan HTTP/1.1\r\nHost: lab\r\nContent-Length: 100000\r\n")
                .await
                .unwrap();
            half_sent.push(stream);
        } else {
            idle.push(stream);
        }
    }
    let held = Instant::now();
    let opened = open_connections(&server).await;
    assert!(opened >= 2_000, "{opened} connections open, 2000 held");
    for _ in 0..5 {
        let asked = Instant::now();
        let body = server.plan_ok(&map3_request()).await;
        assert_eq!(body["status"], "reached", "{}", body["message"]);
        assert!(
            asked.elapsed() < Duration::from_secs(5),
            "a plan took {:?} beside 2000 stalled connections",
            asked.elapsed()
        );
    }
    // The half-sent heads were sent before `held`: their bound runs from their first byte.
    all_close_within(
        half_sent,
        held,
        Duration::ZERO,
        Duration::from_millis(HEAD_MS + 1_500),
        "half-sent",
    )
    .await;
    assert!(
        idle.iter().all(still_open) || held.elapsed() >= Duration::from_millis(IDLE_MS),
        "idle connections were closed at the head bound, before the idle bound"
    );
    all_close_within(
        idle,
        held,
        Duration::from_millis(IDLE_MS - 600),
        Duration::from_millis(IDLE_MS + 1_500),
        "idle",
    )
    .await;
    let text = server.get("/metrics").await.text().await.unwrap();
    assert!(
        metric(&text, "panda_planner_connections_open") < 10,
        "{text}"
    );
    assert!(
        text.contains(
            r#"panda_planner_connections_closed_stalled_total{reason="head_timeout"} 1000"#
        ),
        "{text}"
    );
    assert!(
        text.contains(
            r#"panda_planner_connections_closed_stalled_total{reason="idle_timeout"} 1000"#
        ),
        "{text}"
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_head_trickled_a_byte_at_a_time_is_closed_at_its_bound_from_the_first_byte() {
    let server = TestServer::with_config(bounded(16)).await;
    let mut stream = TcpStream::connect(server.addr).await.unwrap();
    let head = b"GET /healthz HTTP/1.1\r\nHost: lab\r\nX-Slow: aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa";
    let began = Instant::now();
    let mut closed = false;
    for byte in head {
        if stream.write_all(&[*byte]).await.is_err() {
            closed = true;
            break;
        }
        tokio::time::sleep(Duration::from_millis(100)).await;
        if !still_open(&stream) {
            closed = true;
            break;
        }
    }
    let after = began.elapsed();
    assert!(closed, "a head trickled for {after:?} was never closed");
    assert!(
        (Duration::from_millis(HEAD_MS - 100)..Duration::from_millis(HEAD_MS + 1_000))
            .contains(&after),
        "closed after {after:?} for a {HEAD_MS} ms head bound"
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_body_that_stops_arriving_is_answered_408_naming_the_bound_and_closed() {
    let server = TestServer::with_config(bounded(16)).await;
    let mut stream = TcpStream::connect(server.addr).await.unwrap();
    stream
        .write_all(b"POST /v1/plan HTTP/1.1\r\nHost: lab\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n{\"map\": ")
        .await
        .unwrap();
    let sent = Instant::now();
    let (answer, closed) = until_closed(&mut stream, Duration::from_secs(10))
        .await
        .expect("the connection is closed after the answer");
    let after = closed.duration_since(sent);
    assert!(
        (Duration::from_millis(BODY_MS - 100)..Duration::from_millis(BODY_MS + 1_500))
            .contains(&after),
        "answered and closed after {after:?} for a {BODY_MS} ms body bound"
    );
    let answer = String::from_utf8(answer).unwrap();
    assert!(answer.starts_with("HTTP/1.1 408 "), "{answer}");
    assert!(
        answer.contains("content-type: application/problem+json"),
        "{answer}"
    );
    let body: Value = serde_json::from_str(answer.split("\r\n\r\n").nth(1).unwrap()).unwrap();
    assert_eq!(body["type"], "/problems/request-timeout", "{body}");
    let detail = body["detail"].as_str().unwrap();
    assert!(detail.starts_with("body: "), "{detail}");
    assert!(detail.contains("PANDA_PLANNER_BODY_TIMEOUT_MS"), "{detail}");
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn past_the_connection_cap_new_connections_are_refused_at_once_and_held_ones_are_served() {
    let cap = 8;
    let server = TestServer::with_config(bounded(cap)).await;
    let mut held = Vec::new();
    for _ in 0..cap {
        held.push(TcpStream::connect(server.addr).await.unwrap());
    }
    // Each held connection is accepted before the next test connection.
    tokio::time::sleep(Duration::from_millis(100)).await;
    for _ in 0..3 {
        let mut late = TcpStream::connect(server.addr).await.unwrap();
        let asked = Instant::now();
        let (answer, _) = until_closed(&mut late, Duration::from_secs(1))
            .await
            .expect("a connection past the cap is closed at once, not left hanging");
        assert!(
            asked.elapsed() < Duration::from_millis(500),
            "{:?}",
            asked.elapsed()
        );
        let answer = String::from_utf8(answer).unwrap();
        assert!(answer.starts_with("HTTP/1.1 503 "), "{answer}");
        assert!(answer.contains("retry-after: 1\r\n"), "{answer}");
        assert!(answer.contains("PANDA_PLANNER_MAX_CONNECTIONS"), "{answer}");
    }
    // A held connection is served as usual, keep-alive and all.
    let stream = &mut held[0];
    for _ in 0..2 {
        stream
            .write_all(b"GET /metrics HTTP/1.1\r\nHost: lab\r\n\r\n")
            .await
            .unwrap();
        let mut answer = Vec::new();
        let mut buffer = [0u8; 65536];
        while !String::from_utf8_lossy(&answer).contains("# EOF") {
            let n = tokio::time::timeout(Duration::from_secs(2), stream.read(&mut buffer))
                .await
                .expect("a held connection is answered")
                .unwrap();
            assert!(n > 0, "closed instead of answered");
            answer.extend_from_slice(&buffer[..n]);
        }
        let answer = String::from_utf8(answer).unwrap();
        assert!(answer.starts_with("HTTP/1.1 200 "), "{answer}");
        assert!(
            answer.contains("panda_planner_connections_refused_total 3"),
            "{answer}"
        );
        assert!(
            answer.contains(&format!("panda_planner_connections_open {cap}")),
            "{answer}"
        );
    }
    drop(held);
    server.stop().await;
}
