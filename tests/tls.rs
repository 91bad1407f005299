//! HTTPS end to end: the real service serving a certificate the test makes (rcgen), and
//! real TLS clients (tokio-rustls) that trust its CA or another one; the real `panda-stream`
//! streaming a plan it fetched over HTTPS only from a server its trust verifies (its CA, the
//! URL's host), sending its token over TLS; and its refusal of plain HTTP beyond loopback.

use crate::common::process;

use crate::common::dense_check::plan::recheck_plan;
use crate::common::panda_stream::{joints, panda_stream};
use crate::common::process::ServeProcess;
use panda_planner::config::ServeConfig;
use rcgen::{BasicConstraints, CertificateParams, DnType, IsCa, Issuer, KeyPair};
use serde_json::{Value, json};
use std::path::PathBuf;
use std::process::Command;
use std::sync::Arc;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio_rustls::TlsConnector;
use tokio_rustls::rustls::pki_types::pem::PemObject;
use tokio_rustls::rustls::pki_types::{CertificateDer, ServerName};
use tokio_rustls::rustls::{ClientConfig, RootCertStore};

const START: [f64; 7] = [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707];
const GOAL: [f64; 7] = [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707];

/// A lab's certificates in this test's own folder: a CA, the server's certificate for
/// `localhost` and 127.0.0.1 signed by it, one for `planner.lab` only signed by it too, and
/// another CA that signed nothing here.
struct Lab {
    dir: PathBuf,
}

impl Lab {
    fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("panda-tls-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let ca = |common_name: &str| {
            let key = KeyPair::generate().unwrap();
            let mut params = CertificateParams::new(Vec::<String>::new()).unwrap();
            params.is_ca = IsCa::Ca(BasicConstraints::Unconstrained);
            params
                .distinguished_name
                .push(DnType::CommonName, common_name);
            let cert = params.self_signed(&key).unwrap();
            (cert, Issuer::new(params, key))
        };
        let (lab_ca, issuer) = ca("panda lab CA");
        let (other_ca, _) = ca("another CA");
        let server_cert = |file: &str, names: &[&str]| {
            let key = KeyPair::generate().unwrap();
            let names = names
                .iter()
                .map(|name| name.to_string())
                .collect::<Vec<_>>();
            let cert = CertificateParams::new(names)
                .unwrap()
                .signed_by(&key, &issuer)
                .unwrap();
            std::fs::write(dir.join(format!("{file}.pem")), cert.pem()).unwrap();
            std::fs::write(dir.join(format!("{file}.key")), key.serialize_pem()).unwrap();
        };
        server_cert("server", &["localhost", "127.0.0.1"]);
        server_cert("planner-lab", &["planner.lab"]);
        std::fs::write(dir.join("ca.pem"), lab_ca.pem()).unwrap();
        std::fs::write(dir.join("other-ca.pem"), other_ca.pem()).unwrap();
        Lab { dir }
    }

    fn path(&self, name: &str) -> String {
        self.dir.join(name).to_str().unwrap().to_string()
    }

    fn serve(&self) -> ServeProcess {
        self.serve_as("server", &[])
    }

    /// The service serving the certificate `cert` (`cert.pem`, `cert.key`), with `extra`
    /// arguments.
    fn serve_as(&self, cert: &str, extra: &[&str]) -> ServeProcess {
        let (cert, key) = (
            self.path(&format!("{cert}.pem")),
            self.path(&format!("{cert}.key")),
        );
        let mut args = vec!["--tls-cert", &cert, "--tls-key", &key];
        args.extend_from_slice(extra);
        ServeProcess::start(&args)
    }

    /// Sends `request` over TLS to `server`, trusting only the CA in `ca`: the answer, or
    /// why the connection failed.
    async fn exchange(
        &self,
        server: &ServeProcess,
        ca: &str,
        request: &[u8],
    ) -> Result<String, String> {
        let mut roots = RootCertStore::empty();
        for cert in CertificateDer::pem_file_iter(self.dir.join(ca)).unwrap() {
            roots.add(cert.unwrap()).unwrap();
        }
        #[allow(deprecated)] // ring, as the service uses
        let provider = Arc::new(tokio_rustls::rustls::crypto::ring::default_provider());
        let config = ClientConfig::builder_with_provider(provider)
            .with_safe_default_protocol_versions()
            .unwrap()
            .with_root_certificates(roots)
            .with_no_client_auth();
        let tcp = tokio::net::TcpStream::connect(&server.addr).await.unwrap();
        let name = ServerName::try_from("localhost").unwrap();
        let mut tls = TlsConnector::from(Arc::new(config))
            .connect(name, tcp)
            .await
            .map_err(|e| e.to_string())?;
        tls.write_all(request).await.map_err(|e| e.to_string())?;
        let mut answer = Vec::new();
        tls.read_to_end(&mut answer)
            .await
            .map_err(|e| e.to_string())?;
        Ok(String::from_utf8(answer).unwrap())
    }
}

impl Drop for Lab {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.dir);
        }
    }
}

fn plan_body() -> Value {
    json!({ "map": "map3", "start": START, "goal": GOAL, "planner": "apf" })
}

#[tokio::test(flavor = "multi_thread")]
async fn https_answers_a_plan_to_a_client_trusting_the_ca_and_refuses_one_that_does_not() {
    let lab = Lab::new("plan");
    let server = lab.serve();
    let body = plan_body().to_string();
    let request = format!(
        "POST /v1/plan HTTP/1.1\r\nHost: localhost\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    );
    let answer = lab
        .exchange(&server, "ca.pem", request.as_bytes())
        .await
        .expect("a client trusting the lab CA is answered");
    assert!(answer.starts_with("HTTP/1.1 200 "), "{answer}");
    let plan: Value = serde_json::from_str(answer.split("\r\n\r\n").nth(1).unwrap()).unwrap();
    assert_eq!(plan["status"], "reached", "{}", plan["message"]);
    // The real binary finds its meshes where the tests' configuration does.
    assert!(
        recheck_plan(&plan_body(), &plan, &ServeConfig::for_tests().assets_dir),
        "a reached plan"
    );

    let refused = lab
        .exchange(
            &server,
            "other-ca.pem",
            b"GET /healthz HTTP/1.1\r\nHost: localhost\r\n\r\n",
        )
        .await
        .expect_err("a client trusting another CA is refused");
    assert!(refused.contains("certificate"), "{refused}");

    // Plain HTTP on the HTTPS port is not served.
    panda_planner_client::trust::install_ring_provider();
    let plain = reqwest::Client::new()
        .get(format!("http://{}/healthz", server.addr))
        .send()
        .await;
    assert!(
        plain.is_err() || !plain.unwrap().status().is_success(),
        "plain HTTP was answered on the HTTPS port"
    );
    drop(server);
}

/// `panda-stream --json` against `server` with `extra` arguments, and no CA file or token
/// from the environment: exit code and report.
fn stream(server: &str, extra: &[&str]) -> (Option<i32>, Value) {
    stream_with_env(server, extra, &[])
}

/// [`stream`] with the variables `env` set.
fn stream_with_env(server: &str, extra: &[&str], env: &[(&str, &str)]) -> (Option<i32>, Value) {
    let output = Command::new(panda_stream())
        .env_remove("PANDA_STREAM_CA_FILE")
        .env_remove("PANDA_STREAM_TOKEN")
        .env_remove("PANDA_STREAM_TOKEN_FILE")
        .envs(env.iter().copied())
        .args([
            "--server",
            server,
            "--backend",
            "sim",
            "--map",
            "map3",
            "--json",
        ])
        .arg(format!("--start={}", joints(&START)))
        .arg(format!("--goal={}", joints(&GOAL)))
        .args(extra)
        .output()
        .unwrap();
    let report = serde_json::from_slice(&output.stdout).unwrap_or_else(|e| {
        panic!(
            "not a JSON report ({e}): {} {}",
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        )
    });
    (output.status.code(), report)
}

#[test]
fn panda_stream_refuses_plain_http_beyond_loopback_before_asking() {
    let message = refusal(stream("http://192.0.2.1:8080", &[]));
    assert!(
        message.contains("plain http:// to a host beyond loopback"),
        "{message}"
    );
}

#[test]
fn a_tls_key_that_does_not_fit_or_a_missing_file_fails_the_start_naming_the_flag() {
    let lab = Lab::new("bad");
    let start = |cert: &str, key: &str| {
        let output = Command::new(env!("CARGO_BIN_EXE_panda-planner"))
            .args([
                "serve",
                "--addr",
                "127.0.0.1:0",
                "--tls-cert",
                cert,
                "--tls-key",
                key,
            ])
            .output()
            .unwrap();
        assert!(!output.status.success(), "started with {cert} and {key}");
        String::from_utf8_lossy(&output.stderr).into_owned()
    };
    let missing = start("/nonexistent/server.pem", &lab.path("server.key"));
    assert!(
        missing.contains(
            "--tls-cert (PANDA_PLANNER_TLS_CERT) /nonexistent/server.pem: cannot read it"
        ),
        "{missing}"
    );
    let not_a_key = start(&lab.path("server.pem"), &lab.path("ca.pem"));
    assert!(
        not_a_key.contains("--tls-key (PANDA_PLANNER_TLS_KEY)"),
        "{not_a_key}"
    );
    let other = KeyPair::generate().unwrap();
    std::fs::write(lab.dir.join("other.key"), other.serialize_pem()).unwrap();
    let unfit = start(&lab.path("server.pem"), &lab.path("other.key"));
    assert!(
        unfit.contains("the key does not fit the certificate"),
        "{unfit}"
    );
    let alone = Command::new(env!("CARGO_BIN_EXE_panda-planner"))
        .args(["serve", "--tls-cert", &lab.path("server.pem")])
        .output()
        .unwrap();
    assert!(!alone.status.success());
    assert!(String::from_utf8_lossy(&alone.stderr).contains("--tls-key"));
}

/// The message of a `panda-stream` run that must have been refused (exit 1).
fn refusal(run: (Option<i32>, Value)) -> String {
    let (code, report) = run;
    assert_eq!(
        (code, report["outcome"].as_str()),
        (Some(1), Some("refused")),
        "{report}"
    );
    report["message"].as_str().unwrap().to_string()
}

/// The message of a `panda-stream` run that must have been refused before it sent a
/// command: no dry-run file written.
fn assert_refused_before_streaming(run: (Option<i32>, Value), dry_run: &std::path::Path) -> String {
    let message = refusal(run);
    assert!(!dry_run.exists(), "commands were logged: {message}");
    message
}

#[test]
fn panda_stream_streams_from_a_server_its_ca_file_verifies_and_refuses_any_other() {
    let lab = Lab::new("stream");
    let server = lab.serve();
    let port = server.addr.rsplit(':').next().unwrap().to_string();
    let url = format!("https://localhost:{port}");
    let dry_run = lab.dir.join("commands.ndjson");
    let dry_run_args = ["--dry-run", dry_run.to_str().unwrap(), "--format", "ndjson"];
    let ca = lab.path("ca.pem");
    let mut trusting = vec!["--ca-file", &ca];
    trusting.extend_from_slice(&dry_run_args);

    for server_url in [url.clone(), format!("https://127.0.0.1:{port}")] {
        let (code, report) = stream(&server_url, &trusting);
        assert_eq!(code, Some(0), "{server_url}: {report}");
        assert_eq!(report["outcome"], "reached", "{report}");
        let commands = std::fs::read_to_string(&dry_run).unwrap().lines().count();
        assert_eq!(
            commands as u64,
            report["commands_sent"].as_u64().unwrap(),
            "{report}"
        );
        std::fs::remove_file(&dry_run).unwrap();
    }

    // No CA file: the lab CA is not among the system's roots.
    let message = assert_refused_before_streaming(stream(&url, &dry_run_args), &dry_run);
    assert!(
        message.starts_with(&format!(
            "the planning service at {url}/v1/plan is not verified by the system's root certificates: invalid peer certificate: UnknownIssuer"
        )),
        "{message}"
    );

    // A CA that did not sign the server's certificate.
    let other = lab.path("other-ca.pem");
    let mut other_args = vec!["--ca-file", &other];
    other_args.extend_from_slice(&dry_run_args);
    let message = assert_refused_before_streaming(stream(&url, &other_args), &dry_run);
    assert!(
        message.starts_with(&format!(
            "the planning service at {url}/v1/plan is not verified by the CA of --ca-file {other}: invalid peer certificate: UnknownIssuer"
        )),
        "{message}"
    );

    // The same CA in the environment, as PANDA_STREAM_CA_FILE.
    let (code, report) = stream_with_env(&url, &[], &[("PANDA_STREAM_CA_FILE", &ca)]);
    assert_eq!(code, Some(0), "{report}");
    assert_eq!(report["outcome"], "reached", "{report}");
    drop(server);
}

#[test]
fn panda_stream_refuses_a_certificate_of_its_ca_made_for_another_host() {
    let lab = Lab::new("hostname");
    let server = lab.serve_as("planner-lab", &[]);
    let url = format!("https://{}", server.addr);
    let dry_run = lab.dir.join("commands.ndjson");
    let ca = lab.path("ca.pem");
    let args = [
        "--ca-file",
        &ca,
        "--dry-run",
        dry_run.to_str().unwrap(),
        "--format",
        "ndjson",
    ];
    let message = assert_refused_before_streaming(stream(&url, &args), &dry_run);
    assert!(
        message.starts_with(&format!(
            "the planning service at {url}/v1/plan is not verified by the CA of --ca-file {ca}: invalid peer certificate: certificate not valid for name"
        )),
        "{message}"
    );
    assert!(message.contains("planner.lab"), "{message}");
    drop(server);
}

#[test]
fn panda_stream_sends_its_token_over_tls_to_a_service_that_asks_for_one() {
    const TOKEN: &str = "robot-pc-token-over-tls-0123456789";
    let lab = Lab::new("token");
    let tokens = lab.path("tokens");
    std::fs::write(&tokens, format!("{TOKEN} plan\n")).unwrap();
    let token_file = lab.path("robot-token");
    std::fs::write(&token_file, format!("{TOKEN}\n")).unwrap();
    let server = lab.serve_as("server", &["--tokens-file", &tokens]);
    let port = server.addr.rsplit(':').next().unwrap().to_string();
    let url = format!("https://localhost:{port}");
    let ca = lab.path("ca.pem");

    let message = refusal(stream(&url, &["--ca-file", &ca]));
    assert!(
        message.starts_with("the planning service refused the request (401)"),
        "{message}"
    );

    let (code, report) = stream(&url, &["--ca-file", &ca, "--token-file", &token_file]);
    assert_eq!(code, Some(0), "{report}");
    assert_eq!(report["outcome"], "reached", "{report}");
    drop(server);
}

/// `panda-planner health --tls` against `server`, with `extra` arguments: its stderr when it
/// failed.
fn health_over_tls(server: &ServeProcess, extra: &[&str]) -> Result<(), String> {
    let output = Command::new(env!("CARGO_BIN_EXE_panda-planner"))
        .args(["health", "--addr", &server.addr, "--tls"])
        .args(extra)
        .env_remove("PANDA_PLANNER_HEALTH_CA_FILE")
        .env_remove("PANDA_PLANNER_HEALTH_TLS_NAME")
        .output()
        .unwrap();
    process::stderr_unless_success(output)
}

#[test]
fn health_over_tls_passes_for_a_verified_server_and_fails_naming_the_reason_otherwise() {
    let lab = Lab::new("health");
    let server = lab.serve();
    let (ca, other) = (lab.path("ca.pem"), lab.path("other-ca.pem"));
    health_over_tls(&server, &["--ca-file", &ca]).expect("127.0.0.1 is in the certificate");
    health_over_tls(&server, &["--ca-file", &ca, "--tls-name", "localhost"])
        .expect("so is localhost");
    let untrusted = health_over_tls(&server, &["--ca-file", &other]).unwrap_err();
    assert!(
        untrusted.contains(&format!("trusting the CA of --ca-file {other}"))
            && untrusted.contains("invalid peer certificate: UnknownIssuer"),
        "{untrusted}"
    );
    let system = health_over_tls(&server, &[]).unwrap_err();
    assert!(
        system.contains("trusting the system's root certificates")
            && system.contains("UnknownIssuer"),
        "{system}"
    );
    let plain = Command::new(env!("CARGO_BIN_EXE_panda-planner"))
        .args(["health", "--addr", &server.addr])
        .output()
        .unwrap();
    let plain = process::stderr_unless_success(plain).unwrap_err();
    assert!(
        plain.contains("was answered in TLS: the service serves HTTPS there; ask with --tls"),
        "{plain}"
    );
    let wrong_name =
        health_over_tls(&server, &["--ca-file", &ca, "--tls-name", "planner.lab"]).unwrap_err();
    assert!(
        wrong_name.contains("certificate not valid for name"),
        "{wrong_name}"
    );
    drop(server);
}
