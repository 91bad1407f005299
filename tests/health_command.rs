//! `panda-planner health`, the image's HEALTHCHECK, against real processes on loopback: it
//! passes on a serving service, sends its token to one whose probes need it, and fails,
//! saying why, on a refusal or on silence. (Over HTTPS: `tests/tls.rs`.)

use crate::common::process;

use crate::common::process::ServeProcess;
use std::io::{Read, Write};
use std::net::TcpListener;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_panda-planner");

fn health(args: &[&str]) -> Output {
    Command::new(BIN)
        .arg("health")
        .args(args)
        .env_remove("PANDA_PLANNER_ADDR")
        .env_remove("PANDA_PLANNER_HEALTH_TOKEN")
        .env_remove("PANDA_PLANNER_HEALTH_TOKEN_FILE")
        .output()
        .expect("the binary runs")
}

#[test]
fn passes_on_a_serving_service_given_by_flag_or_by_variable() {
    let service = ServeProcess::start(&[]);
    let by_flag = health(&["--addr", &service.addr]);
    assert!(by_flag.status.success(), "{by_flag:?}");

    let port = service.addr.rsplit(':').next().unwrap();
    let every_interface = Command::new(BIN)
        .arg("health")
        .env("PANDA_PLANNER_ADDR", format!("0.0.0.0:{port}"))
        .output()
        .unwrap();
    assert!(every_interface.status.success(), "{every_interface:?}");
}

#[test]
fn fails_naming_the_status_when_the_answer_is_not_200() {
    let listener = TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = listener.local_addr().unwrap().to_string();
    let server = std::thread::spawn(move || {
        let (mut stream, _) = listener.accept().unwrap();
        let mut request = Vec::new();
        let mut chunk = [0u8; 1024];
        while !request.ends_with(b"\r\n\r\n") {
            let n = stream.read(&mut chunk).unwrap();
            assert!(n > 0, "the request ended early: {request:?}");
            request.extend_from_slice(&chunk[..n]);
        }
        stream
            .write_all(b"HTTP/1.1 503 Service Unavailable\r\nContent-Length: 0\r\n\r\n")
            .unwrap();
    });
    let output = health(&["--addr", &addr]);
    server.join().unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("503 Service Unavailable"), "{stderr}");
}

#[test]
fn fails_naming_the_address_when_nothing_listens() {
    let addr = {
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        listener.local_addr().unwrap().to_string()
    };
    let output = health(&["--addr", &addr, "--timeout-ms", "500"]);
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains(&format!("cannot connect to {addr}")),
        "{stderr}"
    );
}

/// `panda-planner health --addr addr` with `token` in PANDA_PLANNER_HEALTH_TOKEN: its stderr
/// when it failed.
fn health_with_token(addr: &str, token: &str) -> Result<(), String> {
    let output = Command::new(BIN)
        .args(["health", "--addr", addr])
        .env("PANDA_PLANNER_HEALTH_TOKEN", token)
        .output()
        .unwrap();
    process::stderr_unless_success(output)
}

#[test]
fn sends_its_token_to_a_service_whose_probes_need_one() {
    const TOKEN: &str = "probe-token-0123456789";
    let dir = std::env::temp_dir().join(format!("panda-health-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let tokens = dir.join("tokens");
    std::fs::write(
        &tokens,
        format!("{TOKEN} probes\nplan-only-token-0123456789 plan\n"),
    )
    .unwrap();
    let token_file = dir.join("probe-token");
    std::fs::write(&token_file, format!("{TOKEN}\n")).unwrap();
    let service = ServeProcess::start(&[
        "--tokens-file",
        tokens.to_str().unwrap(),
        "--protect-probes",
    ]);

    let without = health(&["--addr", &service.addr]);
    assert!(!without.status.success());
    let stderr = String::from_utf8_lossy(&without.stderr);
    assert!(
        stderr.contains("answered \"HTTP/1.1 401 Unauthorized\""),
        "{stderr}"
    );

    let by_file = health(&[
        "--addr",
        &service.addr,
        "--token-file",
        token_file.to_str().unwrap(),
    ]);
    assert!(by_file.status.success(), "{by_file:?}");
    health_with_token(&service.addr, TOKEN).expect("the token of the variable");
    let other_scope = health_with_token(&service.addr, "plan-only-token-0123456789").unwrap_err();
    assert!(
        other_scope.contains("answered \"HTTP/1.1 403 Forbidden\""),
        "{other_scope}"
    );
    assert!(!other_scope.contains("plan-only-token"), "{other_scope}");
    let malformed = health_with_token(&service.addr, "two words").unwrap_err();
    assert!(
        malformed.contains("PANDA_PLANNER_HEALTH_TOKEN: a bearer token is one word"),
        "{malformed}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
