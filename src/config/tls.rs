//! HTTPS: a certificate chain and its private key, PEM files, both or neither.
//!
//! # Behaviour
//!
//! With both set the service speaks only HTTPS (TLS 1.2 and 1.3, rustls with ring) on its
//! address; with neither, plain HTTP. One without the other is refused at start, as is a
//! file that cannot be read or holds no certificate or key.

use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Clone, Default, Args)]
pub struct TlsFiles {
    /// Certificate chain to serve HTTPS with, PEM (the server's certificate first).
    #[arg(long, env = "PANDA_PLANNER_TLS_CERT", requires = "tls_key")]
    pub tls_cert: Option<PathBuf>,
    /// Private key of `--tls-cert`, PEM (PKCS #8, PKCS #1 or SEC1).
    #[arg(long, env = "PANDA_PLANNER_TLS_KEY", requires = "tls_cert")]
    pub tls_key: Option<PathBuf>,
}
