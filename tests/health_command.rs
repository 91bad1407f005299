//! `panda-planner health`, the image's HEALTHCHECK, against real processes on loopback: it
//! passes on a serving service and fails, saying why, on a refusal or on silence.

#[path = "common/process.rs"]
mod process;

use process::ServeProcess;
use std::io::{Read, Write};
use std::net::TcpListener;
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_panda-planner");

fn health(args: &[&str]) -> Output {
    Command::new(BIN)
        .arg("health")
        .args(args)
        .env_remove("PANDA_PLANNER_ADDR")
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
