//! Bearer tokens with scopes and per-client rate limits, over real HTTP.

use super::util::{TestServer, map3_request, problem};
use panda_planner::config::ServeConfig;
use std::io::{BufRead, BufReader, Lines};
use std::net::{IpAddr, Ipv4Addr};
use std::process::{Child, ChildStderr, Command, Stdio};

const PLANNER: &str = "planner-token-0123456789";
const VIEWER: &str = "viewer-token-0123456789";
const SCRAPER: &str = "scraper-token-0123456789";

fn config_with_tokens() -> ServeConfig {
    let mut config = ServeConfig::for_tests();
    config.access = config
        .access
        .with_tokens_text(&format!(
            "{PLANNER} plan,read; {VIEWER} read; {SCRAPER} probes"
        ))
        .unwrap();
    config
}

async fn get_with(
    server: &TestServer,
    path: &str,
    authorization: Option<&str>,
) -> reqwest::Response {
    let mut request = server.client.get(server.url(path));
    if let Some(value) = authorization {
        request = request.header("authorization", value);
    }
    request.send().await.unwrap()
}

async fn plan_with(server: &TestServer, authorization: &str) -> reqwest::Response {
    server
        .client
        .post(server.url("/v1/plan"))
        .header("authorization", authorization)
        .json(&map3_request())
        .send()
        .await
        .unwrap()
}

fn challenge(response: &reqwest::Response) -> String {
    response.headers()["www-authenticate"]
        .to_str()
        .unwrap()
        .to_string()
}

#[tokio::test]
async fn without_an_accepted_token_the_api_answers_401_alike_for_unknown_and_malformed_tokens() {
    let server = TestServer::with_config(config_with_tokens()).await;

    let missing = get_with(&server, "/v1/maps", None).await;
    assert_eq!(challenge(&missing), "Bearer realm=\"panda-planner\"");
    let (status, body) = problem(missing).await;
    assert_eq!(status, 401);
    assert_eq!(body["type"], "/problems/unauthorized");
    assert!(
        body["detail"]
            .as_str()
            .unwrap()
            .starts_with("authorization: "),
        "{body}"
    );

    let mut refusals = Vec::new();
    for sent in [
        "Bearer unknown-token-0123456789",
        "Bearer planner-token-012345678",
        "Basic cGxhbm5lcjpzZWNyZXQ=",
        "Bearer",
        "Bearer planner-token-0123456789 extra",
    ] {
        let response = get_with(&server, "/v1/maps", Some(sent)).await;
        assert_eq!(
            challenge(&response),
            "Bearer realm=\"panda-planner\", error=\"invalid_token\"",
            "{sent}"
        );
        let (status, body) = problem(response).await;
        assert_eq!(status, 401, "{sent}");
        assert!(!body.to_string().contains("0123456789"), "{body}");
        refusals.push(body);
    }
    assert!(
        refusals.windows(2).all(|pair| pair[0] == pair[1]),
        "unknown and malformed tokens must be answered alike: {refusals:?}"
    );
    // An unknown path tells a caller without a token nothing either.
    assert_eq!(
        get_with(&server, "/v1/nothing-here", None).await.status(),
        401
    );
    server.stop().await;
}

#[tokio::test]
async fn a_token_is_served_within_its_scopes_and_refused_403_beyond_them() {
    let server = TestServer::with_config(config_with_tokens()).await;
    let bearer = |token: &str| format!("Bearer {token}");

    let planned = plan_with(&server, &bearer(PLANNER)).await;
    assert_eq!(planned.status(), 200);
    let plan: serde_json::Value = planned.json().await.unwrap();
    assert!(server.recheck(&map3_request(), &plan), "a reached plan");
    let maps = get_with(&server, "/v1/maps", Some(&bearer(VIEWER))).await;
    assert_eq!(maps.status(), 200);
    // The scheme is case-insensitive.
    let maps = get_with(&server, "/v1/robot", Some(&format!("bearer {VIEWER}"))).await;
    assert_eq!(maps.status(), 200);

    let refused = plan_with(&server, &bearer(VIEWER)).await;
    assert_eq!(
        challenge(&refused),
        "Bearer realm=\"panda-planner\", error=\"insufficient_scope\", scope=\"plan\""
    );
    let (status, body) = problem(refused).await;
    assert_eq!(status, 403);
    assert_eq!(body["type"], "/problems/forbidden");
    assert!(
        body["detail"].as_str().unwrap().contains("`plan` scope"),
        "{body}"
    );

    let (status, body) =
        problem(get_with(&server, "/openapi.json", Some(&bearer(SCRAPER))).await).await;
    assert_eq!(status, 403);
    assert!(
        body["detail"].as_str().unwrap().contains("`read` scope"),
        "{body}"
    );
    server.stop().await;
}

#[tokio::test]
async fn probes_and_the_dashboard_stay_open_and_refusals_are_counted() {
    let server = TestServer::with_config(config_with_tokens()).await;
    for path in ["/healthz", "/readyz", "/metrics", "/"] {
        assert_eq!(get_with(&server, path, None).await.status(), 200, "{path}");
    }
    get_with(&server, "/v1/maps", None).await;
    get_with(&server, "/v1/maps", Some("Bearer nobody-0123456789abc")).await;
    plan_with(&server, &format!("Bearer {VIEWER}")).await;
    let metrics = get_with(&server, "/metrics", None)
        .await
        .text()
        .await
        .unwrap();
    for reason in ["missing_token", "invalid_token", "insufficient_scope"] {
        let line = format!("panda_planner_access_refusals_total{{reason=\"{reason}\"}} 1");
        assert!(metrics.contains(&line), "{line} missing from\n{metrics}");
    }
    assert!(
        metrics.contains(
            "panda_planner_http_requests_total{route=\"/v1/plan\",method=\"POST\",status=\"403\"} 1"
        ),
        "{metrics}"
    );
    server.stop().await;
}

#[tokio::test]
async fn protected_probes_need_the_probes_scope() {
    let mut config = config_with_tokens();
    config.access.protect_probes = true;
    let server = TestServer::with_config(config).await;
    for path in ["/healthz", "/readyz", "/metrics"] {
        assert_eq!(get_with(&server, path, None).await.status(), 401, "{path}");
        let viewer = get_with(&server, path, Some(&format!("Bearer {VIEWER}"))).await;
        assert_eq!(viewer.status(), 403, "{path}");
        let scraper = get_with(&server, path, Some(&format!("Bearer {SCRAPER}"))).await;
        assert_eq!(scraper.status(), 200, "{path}");
    }
    assert_eq!(get_with(&server, "/", None).await.status(), 200);
    server.stop().await;
}

#[tokio::test]
async fn without_tokens_the_authorization_header_is_ignored() {
    let server = TestServer::start().await;
    let response = get_with(&server, "/v1/maps", Some("Bearer anything-at-all-here")).await;
    assert_eq!(response.status(), 200);
    let response = get_with(&server, "/v1/maps", Some("Basic !!")).await;
    assert_eq!(response.status(), 200);
    server.stop().await;
}

/// One request every 5 s per client, bursts of one: a second request within the test's
/// run is always beyond the bucket.
fn rate_limited(config: ServeConfig) -> ServeConfig {
    let mut config = config;
    config.access.rate_limit = Some("0.2".parse().unwrap());
    config
}

fn client_from(address: Ipv4Addr) -> reqwest::Client {
    panda_planner_client::trust::install_ring_provider();
    reqwest::Client::builder()
        .local_address(IpAddr::V4(address))
        .build()
        .unwrap()
}

#[tokio::test]
async fn past_its_rate_a_client_address_gets_429_with_retry_after_and_others_do_not() {
    let server = TestServer::with_config(rate_limited(ServeConfig::for_tests())).await;
    let first = client_from(Ipv4Addr::new(127, 0, 0, 1));
    let second = client_from(Ipv4Addr::new(127, 0, 0, 2));
    let maps = server.url("/v1/maps");

    assert_eq!(first.get(&maps).send().await.unwrap().status(), 200);
    let limited = first.get(&maps).send().await.unwrap();
    let retry_after: u64 = limited.headers()["retry-after"]
        .to_str()
        .unwrap()
        .parse()
        .unwrap();
    assert!((1..=5).contains(&retry_after), "Retry-After {retry_after}");
    let (status, body) = problem(limited).await;
    assert_eq!(status, 429);
    assert_eq!(body["type"], "/problems/rate-limited");
    assert!(
        body["detail"].as_str().unwrap().starts_with("rate limit: "),
        "{body}"
    );

    assert_eq!(
        second.get(&maps).send().await.unwrap().status(),
        200,
        "another address has its own bucket"
    );
    for path in ["/healthz", "/readyz", "/"] {
        let response = first.get(server.url(path)).send().await.unwrap();
        assert_eq!(response.status(), 200, "{path} is never rate limited");
    }
    let metrics = first
        .get(server.url("/metrics"))
        .send()
        .await
        .unwrap()
        .text()
        .await
        .unwrap();
    assert!(
        metrics.contains("panda_planner_access_refusals_total{reason=\"rate_limited_address\"} 1"),
        "{metrics}"
    );
    server.stop().await;
}

#[tokio::test]
async fn with_tokens_each_token_has_its_own_bucket_and_bad_tokens_share_their_address() {
    let server = TestServer::with_config(rate_limited(config_with_tokens())).await;
    let viewer = format!("Bearer {VIEWER}");
    let planner = format!("Bearer {PLANNER}");

    assert_eq!(
        get_with(&server, "/v1/maps", Some(&viewer)).await.status(),
        200
    );
    assert_eq!(
        get_with(&server, "/v1/maps", Some(&viewer)).await.status(),
        429
    );
    assert_eq!(
        get_with(&server, "/v1/maps", Some(&planner)).await.status(),
        200
    );

    // Guessing tokens from one address: the first guess is refused for the token, the
    // next ones for the rate.
    let guess = Some("Bearer guess-0123456789abcdef");
    assert_eq!(get_with(&server, "/v1/maps", guess).await.status(), 401);
    assert_eq!(get_with(&server, "/v1/maps", guess).await.status(), 429);
    assert_eq!(get_with(&server, "/v1/maps", None).await.status(), 429);
    server.stop().await;
}

/// The real binary with `args` and `envs`: the child, the address it logged, and every log
/// line up to that one.
fn serve_process(
    args: &[&str],
    envs: &[(&str, &str)],
) -> (Child, String, Vec<String>, Lines<BufReader<ChildStderr>>) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_panda-planner"))
        .arg("serve")
        .args(args)
        .env_remove("PANDA_PLANNER_TOKENS")
        .env_remove("PANDA_PLANNER_TOKENS_FILE")
        .envs(envs.iter().copied())
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .expect("start panda-planner");
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    let mut seen = Vec::new();
    let addr = loop {
        let line = lines
            .next()
            .expect("the server logs before exiting")
            .unwrap();
        seen.push(line.clone());
        if let Some(rest) = line.split("listening on ").nth(1) {
            break rest.split_whitespace().next().unwrap().to_string();
        }
    };
    (child, addr, seen, lines)
}

#[tokio::test]
async fn tokens_never_reach_the_logs_even_at_trace_level() {
    let file = std::env::temp_dir().join(format!("panda-planner-tokens-{}", std::process::id()));
    std::fs::write(&file, format!("# lab tokens\n{VIEWER} read\n")).unwrap();
    let (mut child, addr, mut logs, lines) = serve_process(
        &[
            "--addr",
            "127.0.0.1:0",
            "--log",
            "trace",
            "--tokens-file",
            file.to_str().unwrap(),
        ],
        &[("PANDA_PLANNER_TOKENS", &format!("{PLANNER} plan,read"))],
    );
    panda_planner_client::trust::install_ring_provider();
    let client = reqwest::Client::new();
    let wrong = "Bearer wrong-token-0123456789";
    for token in [PLANNER, VIEWER] {
        let maps = client
            .get(format!("http://{addr}/v1/maps"))
            .header("authorization", format!("Bearer {token}"))
            .send()
            .await
            .unwrap();
        assert_eq!(maps.status(), 200, "{token} is accepted from its source");
    }
    let plan = client
        .post(format!("http://{addr}/v1/plan"))
        .header("authorization", format!("Bearer {VIEWER}"))
        .json(&map3_request())
        .send()
        .await
        .unwrap();
    assert_eq!(plan.status(), 403);
    let refused = client
        .get(format!("http://{addr}/v1/robot"))
        .header("authorization", wrong)
        .send()
        .await
        .unwrap();
    assert_eq!(refused.status(), 401);
    Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(child.wait().unwrap().success());
    logs.extend(lines.map_while(Result::ok));
    std::fs::remove_file(&file).unwrap();
    let logs = logs.join("\n");
    assert!(logs.contains("API requests need a bearer token"), "{logs}");
    assert!(
        logs.contains("/v1/robot"),
        "trace logs show the requests: {logs}"
    );
    for secret in [PLANNER, VIEWER, wrong] {
        assert!(!logs.contains(secret), "{secret} is in the logs:\n{logs}");
    }
}

/// Everything the binary at `addr` logs from its start until SIGTERM ends it.
fn logs_until_stopped(addr: &str) -> String {
    let (mut child, _, mut logs, lines) = serve_process(&["--addr", addr, "--log", "info"], &[]);
    Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    logs.extend(lines.map_while(Result::ok));
    assert!(child.wait().unwrap().success());
    logs.join("\n")
}

#[test]
fn listening_beyond_loopback_without_tokens_warns_at_start() {
    let beyond = logs_until_stopped("0.0.0.0:0");
    assert!(
        beyond.contains("listening beyond loopback without bearer tokens"),
        "{beyond}"
    );
    let loopback = logs_until_stopped("127.0.0.1:0");
    assert!(!loopback.contains("beyond loopback"), "{loopback}");
}

#[test]
fn a_bad_tokens_file_stops_the_start_naming_the_line_and_the_rule() {
    let file =
        std::env::temp_dir().join(format!("panda-planner-bad-tokens-{}", std::process::id()));
    std::fs::write(&file, format!("{VIEWER} read\n{PLANNER} plan,write\n")).unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_panda-planner"))
        .args([
            "serve",
            "--addr",
            "127.0.0.1:0",
            "--tokens-file",
            file.to_str().unwrap(),
        ])
        .env_remove("PANDA_PLANNER_TOKENS")
        .output()
        .unwrap();
    std::fs::remove_file(&file).unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("line 2: unknown scope \"write\""),
        "{stderr}"
    );
    assert!(!stderr.contains(PLANNER), "{stderr}");
}
