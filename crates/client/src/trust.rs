//! Which certificates an `https://` planning service must prove itself with before its
//! trajectory is accepted: the system's root certificates, or the CA of a `--ca-file`.
//!
//! # Behaviour
//!
//! - Without a CA file the roots are the system's trust store, as `rustls-native-certs`
//!   finds it (on Linux `/etc/ssl/certs` and the like, or `SSL_CERT_FILE` /
//!   `SSL_CERT_DIR`): a lab that installs its CA there with `update-ca-certificates` needs no
//!   flag, and a service with a public certificate is trusted as a browser would.
//! - With a CA file the roots are the certificates in that file alone (PEM), as
//!   `curl --cacert` does: a lab CA then vouches for the service, and no public CA can.
//! - The server's certificate must chain to a root and name the host of the URL (DNS name
//!   or IP address); TLS 1.2 and 1.3, rustls with the ring provider (the service's own).
//!
//! Everything is read and checked before any connection: a CA file that cannot be read or
//! holds no certificate is refused, naming the file.

use rustls::pki_types::CertificateDer;
use rustls::pki_types::pem::PemObject;
use rustls::{ClientConfig, RootCertStore};
use std::fmt;
use std::path::PathBuf;
use std::sync::Arc;

/// What an `https://` service's certificate must chain to.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Trust {
    /// The system's root certificates.
    #[default]
    SystemRoots,
    /// The certificates of this PEM file only (`--ca-file`).
    CaFile(PathBuf),
}

impl fmt::Display for Trust {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Trust::SystemRoots => f.write_str("the system's root certificates"),
            Trust::CaFile(path) => write!(f, "the CA of --ca-file {}", path.display()),
        }
    }
}

impl Trust {
    /// A TLS client configuration that verifies servers against these roots.
    pub fn client_config(&self) -> Result<ClientConfig, String> {
        config_with_roots(self.roots()?)
    }

    fn roots(&self) -> Result<RootCertStore, String> {
        let mut roots = RootCertStore::empty();
        match self {
            Trust::SystemRoots => {
                let found = rustls_native_certs::load_native_certs();
                let (added, _ignored) = roots.add_parsable_certificates(found.certs);
                if added == 0 {
                    let reasons: Vec<String> = found.errors.iter().map(|e| e.to_string()).collect();
                    return Err(format!(
                        "no system root certificates could be loaded ({}); give the service's CA with --ca-file",
                        if reasons.is_empty() {
                            "none found".to_string()
                        } else {
                            reasons.join("; ")
                        }
                    ));
                }
            }
            Trust::CaFile(path) => {
                let named = |reason: String| format!("--ca-file {}: {reason}", path.display());
                let certs = CertificateDer::pem_file_iter(path)
                    .map_err(|e| named(format!("cannot read it ({e})")))?
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|e| named(format!("not PEM certificates ({e})")))?;
                if certs.is_empty() {
                    return Err(named("holds no PEM certificate".to_string()));
                }
                for cert in certs {
                    roots
                        .add(cert)
                        .map_err(|e| named(format!("not a usable CA certificate ({e})")))?;
                }
            }
        }
        Ok(roots)
    }
}

/// A TLS client configuration that trusts no server: for a client of a plain `http://`
/// link, which reqwest cannot build without one, and which follows no redirect to
/// `https://`.
pub fn trusting_nothing() -> Result<ClientConfig, String> {
    config_with_roots(RootCertStore::empty())
}

fn config_with_roots(roots: RootCertStore) -> Result<ClientConfig, String> {
    #[allow(deprecated)] // ring's `default_provider`, as the service uses
    let provider = Arc::new(rustls::crypto::ring::default_provider());
    let mut config = ClientConfig::builder_with_provider(provider)
        .with_safe_default_protocol_versions()
        .map_err(|e| format!("cannot set up TLS: {e}"))?
        .with_root_certificates(roots)
        .with_no_client_auth();
    config.alpn_protocols = vec![b"http/1.1".to_vec()];
    Ok(config)
}

/// Makes ring rustls's process-wide crypto provider; once one is installed, does nothing.
///
/// reqwest is built in this workspace without a provider of its own (`rustls-no-provider`,
/// keeping aws-lc-rs out), so a client built without [`Trust::client_config`], such as
/// `reqwest::Client::new()`, takes the process's provider and panics when there is none:
/// a process that builds one calls this first.
pub fn install_ring_provider() {
    #[allow(deprecated)] // ring's `default_provider`, as the service uses
    let provider = rustls::crypto::ring::default_provider();
    // An error means a provider is installed already, which is all that is needed.
    let _ = provider.install_default();
}

/// The reason a TLS connection failed, when `error` or one of its causes is rustls's: the
/// certificate not trusted, not for this host, expired.
pub fn tls_failure(error: &(dyn std::error::Error + 'static)) -> Option<String> {
    if let Some(tls) = error.downcast_ref::<rustls::Error>() {
        return Some(tls.to_string());
    }
    // An I/O error's `source` skips the error it wraps: look inside it.
    if let Some(inner) = error
        .downcast_ref::<std::io::Error>()
        .and_then(|io| io.get_ref())
    {
        return tls_failure(inner);
    }
    error.source().and_then(tls_failure)
}
