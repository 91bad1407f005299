//! How `panda-stream` reaches the planning service: which URLs it accepts, decided before
//! any request, so before the arm can move.
//!
//! The trajectory the service returns is what the arm executes, so whoever can answer in
//! the service's name can move the arm.
//!
//! # Behaviour
//!
//! - `http://` to a loopback host (`localhost`, 127.0.0.0/8, `::1`): allowed, nothing
//!   crosses a network.
//! - `http://` to any other host: refused unless `--allow-plain-http`, since anyone on that
//!   network could answer with a trajectory of their own.
//! - `https://` to any host: the server must prove itself with a certificate that
//!   [`Trust`] accepts, for the URL's host, or no request is sent ([`crate::trust`]).
//! - No redirect is followed: a plan comes from the URL the operator gave, or not at all.

use crate::trust::{self, Trust};
use reqwest::Url;
use std::time::Duration;

/// The service's URL and the trust placed in it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ServerLink {
    /// e.g. `http://127.0.0.1:8080`
    pub server: String,
    /// Allow plain `http://` to a host beyond loopback.
    pub allow_plain_http: bool,
    /// What an `https://` server's certificate must chain to.
    pub trust: Trust,
}

impl ServerLink {
    /// A link with the default trust: plain HTTP on loopback only, HTTPS verified against
    /// the system's roots.
    pub fn new(server: impl Into<String>) -> Self {
        ServerLink {
            server: server.into(),
            allow_plain_http: false,
            trust: Trust::SystemRoots,
        }
    }

    /// The HTTP client for this link, after checking the URL against the rules above.
    pub fn client(&self, timeout: Duration) -> Result<reqwest::Client, String> {
        let url = Url::parse(&self.server)
            .map_err(|e| format!("--server {:?}: not a URL ({e})", self.server))?;
        let builder = reqwest::Client::builder()
            .timeout(timeout)
            .redirect(reqwest::redirect::Policy::none());
        let builder = match url.scheme() {
            "http" if is_loopback(&url) || self.allow_plain_http => {
                builder.tls_backend_preconfigured(trust::trusting_nothing()?)
            }
            "http" => {
                return Err(format!(
                    "--server {}: plain http:// to a host beyond loopback lets anyone on that network send the arm a trajectory; pass --allow-plain-http on a network you trust",
                    self.server
                ));
            }
            "https" => builder
                .https_only(true)
                .tls_backend_preconfigured(self.trust.client_config()?),
            other => {
                return Err(format!(
                    "--server {}: the scheme must be http or https, not {other}",
                    self.server
                ));
            }
        };
        builder
            .build()
            .map_err(|e| format!("cannot set up the HTTP client: {e}"))
    }
}

fn is_loopback(url: &Url) -> bool {
    match url.host() {
        Some(url::Host::Domain(name)) => name.eq_ignore_ascii_case("localhost"),
        Some(url::Host::Ipv4(ip)) => ip.is_loopback(),
        Some(url::Host::Ipv6(ip)) => ip.is_loopback(),
        None => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn refusal(link: ServerLink) -> String {
        link.client(Duration::from_secs(1)).unwrap_err()
    }

    #[test]
    fn plain_http_is_allowed_on_loopback_and_refused_beyond_it_unless_allowed() {
        for server in [
            "http://127.0.0.1:8080",
            "http://127.3.0.1",
            "http://[::1]:8080",
            "http://localhost:8080",
        ] {
            assert!(
                ServerLink::new(server)
                    .client(Duration::from_secs(1))
                    .is_ok(),
                "{server}"
            );
        }
        for server in [
            "http://10.0.0.5:8080",
            "http://planner.lab",
            "http://[fe80::1]",
        ] {
            let error = refusal(ServerLink::new(server));
            assert!(
                error.contains("plain http:// to a host beyond loopback"),
                "{error}"
            );
            assert!(error.contains("--allow-plain-http"), "{error}");
            let allowed = ServerLink {
                allow_plain_http: true,
                ..ServerLink::new(server)
            };
            assert!(allowed.client(Duration::from_secs(1)).is_ok(), "{server}");
        }
        let scheme = refusal(ServerLink::new("ftp://planner.lab"));
        assert!(
            scheme.contains("the scheme must be http or https, not ftp"),
            "{scheme}"
        );
    }

    #[test]
    fn https_takes_its_roots_before_any_request_and_a_bad_ca_file_is_refused_naming_it() {
        let dir = std::env::temp_dir().join(format!("panda-link-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let not_pem = dir.join("not-a-ca.pem");
        std::fs::write(&not_pem, "no certificate here\n").unwrap();
        let with_ca = |path: &std::path::Path| ServerLink {
            trust: Trust::CaFile(path.to_path_buf()),
            ..ServerLink::new("https://planner.lab:8443")
        };
        let missing = refusal(with_ca(&dir.join("missing.pem")));
        assert!(
            missing.starts_with(&format!(
                "--ca-file {}: cannot read it",
                dir.join("missing.pem").display()
            )),
            "{missing}"
        );
        let empty = refusal(with_ca(&not_pem));
        assert!(empty.ends_with("holds no PEM certificate"), "{empty}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
