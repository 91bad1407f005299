//! HTTPS end to end: the real service serving a certificate the test makes (rcgen), and
//! real TLS clients (tokio-rustls) that trust its CA or another one; plus `panda-stream`'s
//! refusal of plain HTTP beyond loopback.

#[path = "common/panda_stream.rs"]
mod panda_stream;
#[path = "common/process.rs"]
mod process;

use panda_stream::{joints, panda_stream};
use process::ServeProcess;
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
/// `localhost` and 127.0.0.1 signed by it, and another CA that signed nothing here.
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
        let server_key = KeyPair::generate().unwrap();
        let server = CertificateParams::new(vec!["localhost".to_string(), "127.0.0.1".to_string()])
            .unwrap()
            .signed_by(&server_key, &issuer)
            .unwrap();
        std::fs::write(dir.join("ca.pem"), lab_ca.pem()).unwrap();
        std::fs::write(dir.join("other-ca.pem"), other_ca.pem()).unwrap();
        std::fs::write(dir.join("server.pem"), server.pem()).unwrap();
        std::fs::write(dir.join("server.key"), server_key.serialize_pem()).unwrap();
        Lab { dir }
    }

    fn path(&self, name: &str) -> String {
        self.dir.join(name).to_str().unwrap().to_string()
    }

    fn serve(&self) -> ServeProcess {
        ServeProcess::start(&[
            "--tls-cert",
            &self.path("server.pem"),
            "--tls-key",
            &self.path("server.key"),
        ])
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

/// `panda-stream --json` against `server` with `extra` arguments: exit code and report.
fn stream(server: &str, extra: &[&str]) -> (Option<i32>, Value) {
    let output = Command::new(panda_stream())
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
    let (code, report) = stream("http://192.0.2.1:8080", &[]);
    assert_eq!(
        (code, report["outcome"].as_str()),
        (Some(1), Some("refused")),
        "{report}"
    );
    let message = report["message"].as_str().unwrap();
    assert!(
        message.contains("plain http:// to a host beyond loopback"),
        "{report}"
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
