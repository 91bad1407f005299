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
//! - `https://` is not supported by this build yet (its HTTP client has no TLS): refused,
//!   saying so.

use reqwest::Url;
use std::time::Duration;

/// The service's URL and the trust placed in it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ServerLink {
    /// e.g. `http://127.0.0.1:8080`
    pub server: String,
    /// Allow plain `http://` to a host beyond loopback.
    pub allow_plain_http: bool,
}

impl ServerLink {
    /// A link with the default trust: plain HTTP on loopback only.
    pub fn new(server: impl Into<String>) -> Self {
        ServerLink {
            server: server.into(),
            allow_plain_http: false,
        }
    }

    /// The HTTP client for this link, after checking the URL against the rules above.
    pub fn client(&self, timeout: Duration) -> Result<reqwest::Client, String> {
        let url = Url::parse(&self.server)
            .map_err(|e| format!("--server {:?}: not a URL ({e})", self.server))?;
        match url.scheme() {
            "http" if is_loopback(&url) || self.allow_plain_http => {}
            "http" => {
                return Err(format!(
                    "--server {}: plain http:// to a host beyond loopback lets anyone on that network send the arm a trajectory; pass --allow-plain-http on a network you trust",
                    self.server
                ));
            }
            "https" => {
                return Err(format!(
                    "--server {}: this build of panda-stream cannot check a certificate yet, so it does not speak https://",
                    self.server
                ));
            }
            other => {
                return Err(format!(
                    "--server {}: the scheme must be http, not {other}",
                    self.server
                ));
            }
        }
        reqwest::Client::builder()
            .timeout(timeout)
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
            scheme.contains("the scheme must be http, not ftp"),
            "{scheme}"
        );
        let https = refusal(ServerLink::new("https://planner.lab"));
        assert!(https.contains("does not speak https://"), "{https}");
    }
}
