//! The TLS acceptor of `--tls-cert` and `--tls-key`, loaded once at start.
//!
//! # Behaviour
//!
//! Errors name the flag, the file and what is wrong with it, so a misconfigured HTTPS
//! service fails at start instead of at its first client. The acceptor offers
//! `http/1.1` by ALPN, the only protocol the service speaks.

use crate::config::TlsFiles;
use std::path::Path;
use std::sync::Arc;
use tokio_rustls::TlsAcceptor;
use tokio_rustls::rustls::ServerConfig;
use tokio_rustls::rustls::crypto::ring;
use tokio_rustls::rustls::pki_types::pem::PemObject;
use tokio_rustls::rustls::pki_types::{CertificateDer, PrivateKeyDer};

/// The acceptor the files configure, or `None` for plain HTTP.
pub fn acceptor(files: &TlsFiles) -> Result<Option<TlsAcceptor>, String> {
    let (Some(cert), Some(key)) = (&files.tls_cert, &files.tls_key) else {
        return Ok(None);
    };
    let chain = certificates(cert)?;
    let key = PrivateKeyDer::from_pem_file(key).map_err(|e| {
        format!(
            "--tls-key (PANDA_PLANNER_TLS_KEY) {}: no usable PEM private key ({e})",
            key.display()
        )
    })?;
    // ring: rustls 0.23.48 deprecated it for lacking post-quantum key exchange; aws-lc-rs
    // has it but needs CMake and a long C build.
    #[allow(deprecated)]
    let provider = Arc::new(ring::default_provider());
    let mut config = ServerConfig::builder_with_provider(provider)
        .with_safe_default_protocol_versions()
        .map_err(|e| format!("TLS: {e}"))?
        .with_no_client_auth()
        .with_single_cert(chain, key)
        .map_err(|e| {
            format!("--tls-cert and --tls-key: the key does not fit the certificate ({e})")
        })?;
    config.alpn_protocols = vec![b"http/1.1".to_vec()];
    Ok(Some(TlsAcceptor::from(Arc::new(config))))
}

fn certificates(path: &Path) -> Result<Vec<CertificateDer<'static>>, String> {
    let refuse = |why: String| {
        format!(
            "--tls-cert (PANDA_PLANNER_TLS_CERT) {}: {why}",
            path.display()
        )
    };
    let chain = CertificateDer::pem_file_iter(path)
        .map_err(|e| refuse(format!("cannot read it ({e})")))?
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| refuse(format!("not PEM certificates ({e})")))?;
    if chain.is_empty() {
        return Err(refuse("no PEM certificate in it".into()));
    }
    Ok(chain)
}
