//! `panda-planner health`: asks a running service for `/healthz` and exits 0 only on a 200,
//! so that a container's `HEALTHCHECK` needs no HTTP client in the image. It reads the
//! same `PANDA_PLANNER_ADDR` as `serve`; an address on every interface (`0.0.0.0`, `[::]`)
//! is asked on loopback.
//!
//! # Behaviour
//!
//! - A service started with `--protect-probes` wants a token with the `probes` scope: it is
//!   sent as `Authorization: Bearer` from `--token-file` or `PANDA_PLANNER_HEALTH_TOKEN`,
//!   checked as `panda-stream` checks its own, and never printed.
//! - A service serving HTTPS is asked over TLS with `--tls`: its certificate must chain to
//!   the system's roots or to `--ca-file`, and be for `--tls-name` (default: the address
//!   asked), with the same client configuration as `panda-stream`
//!   ([`panda_planner_client::trust`]).

use clap::Args;
use panda_planner_client::token::BearerToken;
use panda_planner_client::trust::Trust;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::{IpAddr, Ipv4Addr, Ipv6Addr, SocketAddr, TcpStream};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::Duration;
use tokio_rustls::rustls;
use tokio_rustls::rustls::pki_types::ServerName;

/// The variable that may hold the token itself.
pub const TOKEN_VAR: &str = "PANDA_PLANNER_HEALTH_TOKEN";

#[derive(Debug, Args)]
pub struct HealthArgs {
    /// Address of the service to ask.
    #[arg(long, env = "PANDA_PLANNER_ADDR", default_value = "127.0.0.1:8080")]
    addr: SocketAddr,
    /// Path to ask for; the answer must be 200.
    #[arg(long, default_value = "/healthz")]
    path: String,
    /// Give up connecting, or waiting for the answer, after this long.
    #[arg(long, default_value_t = 2000, value_parser = clap::value_parser!(u64).range(1..))]
    timeout_ms: u64,
    /// A file holding the bearer token to send (one with the `probes` scope, for a service
    /// started with --protect-probes); else PANDA_PLANNER_HEALTH_TOKEN, if set, holds it.
    #[arg(long, env = "PANDA_PLANNER_HEALTH_TOKEN_FILE", value_name = "FILE")]
    token_file: Option<String>,
    /// Ask over HTTPS (a service started with --tls-cert), verifying its certificate.
    #[arg(long, env = "PANDA_PLANNER_HEALTH_TLS")]
    tls: bool,
    /// With --tls: the host name the certificate must be for (default: the address asked).
    #[arg(long, env = "PANDA_PLANNER_HEALTH_TLS_NAME", requires = "tls")]
    tls_name: Option<String>,
    /// With --tls: trust only the CA certificates of this PEM file, not the system's roots.
    #[arg(
        long,
        env = "PANDA_PLANNER_HEALTH_CA_FILE",
        value_name = "PEM",
        requires = "tls"
    )]
    ca_file: Option<PathBuf>,
}

pub fn run(args: HealthArgs) -> ExitCode {
    match check(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("panda-planner health: {err}");
            ExitCode::FAILURE
        }
    }
}

fn check(args: &HealthArgs) -> Result<(), String> {
    let token = match &args.token_file {
        Some(file) => Some(BearerToken::read_file(file)?),
        None => BearerToken::from_var(TOKEN_VAR)?,
    };
    let target = reachable(args.addr);
    let scheme = if args.tls { "https" } else { "http" };
    let url = format!("{scheme}://{target}{}", args.path);
    let timeout = Duration::from_millis(args.timeout_ms);
    let stream = TcpStream::connect_timeout(&target, timeout)
        .map_err(|e| format!("cannot connect to {target}: {e}"))?;
    stream
        .set_read_timeout(Some(timeout))
        .and_then(|()| stream.set_write_timeout(Some(timeout)))
        .map_err(|e| format!("cannot set timeouts on {target}: {e}"))?;
    let authorization = token
        .map(|token| format!("Authorization: {}\r\n", token.authorization()))
        .unwrap_or_default();
    let request = format!(
        "GET {} HTTP/1.1\r\nHost: {target}\r\n{authorization}Connection: close\r\n\r\n",
        args.path
    );
    let status_line = if args.tls {
        let name = args
            .tls_name
            .clone()
            .unwrap_or_else(|| target.ip().to_string());
        let server_name = ServerName::try_from(name.clone())
            .map_err(|e| format!("--tls-name {name:?}: not a host name ({e})"))?;
        let trust = args
            .ca_file
            .clone()
            .map_or(Trust::SystemRoots, Trust::CaFile);
        let connection =
            rustls::ClientConnection::new(Arc::new(trust.client_config()?), server_name)
                .map_err(|e| format!("cannot set up TLS: {e}"))?;
        exchange(rustls::StreamOwned::new(connection, stream), &request)
            .map_err(|e| format!("GET {url} (certificate for {name:?}, trusting {trust}): {e}"))?
    } else {
        exchange(stream, &request).map_err(|e| format!("GET {url}: {e}"))?
    };
    match status_line.split_whitespace().nth(1) {
        Some("200") => Ok(()),
        // A TLS record (an alert, 0x15, or a handshake, 0x16) where an HTTP status line was due.
        _ if !args.tls && status_line.starts_with(['\u{15}', '\u{16}']) => Err(format!(
            "GET {url} was answered in TLS: the service serves HTTPS there; ask with --tls"
        )),
        _ => Err(format!("GET {url} answered {:?}", status_line.trim_end())),
    }
}

/// Sends `request` on `stream` and reads the answer's status line.
fn exchange(mut stream: impl Read + Write, request: &str) -> Result<String, String> {
    stream
        .write_all(request.as_bytes())
        .and_then(|()| stream.flush())
        .map_err(|e| format!("cannot send the request: {e}"))?;
    let mut status_line = String::new();
    BufReader::new(stream)
        .read_line(&mut status_line)
        .map_err(|e| format!("no answer: {e}"))?;
    Ok(status_line)
}

/// The address to connect to for a service listening on `addr`.
fn reachable(addr: SocketAddr) -> SocketAddr {
    let ip = match addr.ip() {
        IpAddr::V4(ip) if ip.is_unspecified() => IpAddr::V4(Ipv4Addr::LOCALHOST),
        IpAddr::V6(ip) if ip.is_unspecified() => IpAddr::V6(Ipv6Addr::LOCALHOST),
        ip => ip,
    };
    SocketAddr::new(ip, addr.port())
}

#[cfg(test)]
mod tests {
    use super::reachable;

    #[test]
    fn every_interface_is_asked_on_loopback_and_other_addresses_as_they_are() {
        let cases = [
            ("0.0.0.0:8080", "127.0.0.1:8080"),
            ("[::]:9000", "[::1]:9000"),
            ("10.1.2.3:8080", "10.1.2.3:8080"),
        ];
        for (listening, asked) in cases {
            assert_eq!(
                reachable(listening.parse().unwrap()),
                asked.parse().unwrap()
            );
        }
    }
}
