//! The HTTP shell: extract, convert through `api`, plan on the bounded pool, answer.
//!
//! [`router()`] builds the whole application from an [`AppState`]; [`serve`] runs it on a
//! listener until a shutdown future resolves, then finishes the plans in flight.

pub mod access;
pub mod asset_dirs;
pub mod best_of;
pub mod connections;
pub mod error;
pub mod metrics;
pub mod pool;
pub mod router;
pub mod routes;
pub mod state;

pub use router::router;
pub use state::AppState;

use crate::config::ServeConfig;
use std::future::Future;
use tokio::net::TcpListener;
use tokio::signal::unix::{Signal, SignalKind, signal};
use tokio_rustls::TlsAcceptor;

/// Serves until `shutdown` resolves: then readiness turns 503 and plans are refused, the
/// listener closes, in-flight requests finish, and the pool's threads are joined.
///
/// Connections are bounded as [`connections`] describes. Accepted connections have Nagle's
/// algorithm off: a plan answer's last partial segment goes out at once instead of waiting
/// for the client to acknowledge the ones before it.
pub async fn serve(
    listener: TcpListener,
    state: AppState,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    serve_on(listener, None, state, shutdown).await
}

/// [`serve`], speaking HTTPS through `tls` when it is given.
pub async fn serve_on(
    listener: TcpListener,
    tls: Option<TlsAcceptor>,
    state: AppState,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    let app = router(state.clone());
    let flag = state.clone();
    connections::serve_connections(listener, tls, app, state.clone(), async move {
        shutdown.await;
        flag.begin_shutdown();
        tracing::info!("shutting down: finishing plans in flight");
    })
    .await;
    let pool_state = state.clone();
    tokio::task::spawn_blocking(move || pool_state.pool.shutdown())
        .await
        .map_err(std::io::Error::other)?;
    tracing::info!("stopped");
    Ok(())
}

/// The handlers of the signals that stop the service: SIGTERM (an orchestrator's or
/// systemd's stop) and SIGINT (Ctrl-C).
///
/// They are installed before the service listens, and a failure to install one fails the
/// start: a service that cannot see SIGTERM is killed outright at its grace period's end on
/// every stop or rollout, dropping the plans in flight without an answer, and an operator
/// would rather read that at start, when they are watching, than find it at the next
/// deploy. Installing them first also means a signal sent once the address is logged is
/// never met by the default action, which would kill the process instead.
pub struct ShutdownSignals {
    terminate: Signal,
    interrupt: Signal,
}

impl ShutdownSignals {
    /// Installs both handlers; must run inside the Tokio runtime.
    pub fn install() -> Result<Self, String> {
        let install = |kind: SignalKind, name: &str| {
            signal(kind).map_err(|e| format!("cannot install the {name} handler: {e}"))
        };
        Ok(ShutdownSignals {
            terminate: install(SignalKind::terminate(), "SIGTERM")?,
            interrupt: install(SignalKind::interrupt(), "SIGINT (Ctrl-C)")?,
        })
    }

    /// Resolves when either signal arrives, logging which.
    pub async fn received(mut self) {
        let name = tokio::select! {
            _ = self.terminate.recv() => "SIGTERM",
            _ = self.interrupt.recv() => "SIGINT",
        };
        tracing::info!(signal = name, "{name} received");
    }
}

/// Runs the service from a configuration until SIGTERM or Ctrl-C.
pub fn serve_blocking(mut config: ServeConfig) -> Result<(), String> {
    config.access = config.access.with_env_tokens()?;
    crate::telemetry::init(config.log_format, &config.log)?;
    let async_threads = config.async_thread_count();
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(async_threads)
        .enable_all()
        .build()
        .map_err(|e| format!("cannot start the async runtime: {e}"))?;
    runtime.block_on(async {
        let signals = ShutdownSignals::install()?;
        let tls = connections::tls::acceptor(&config.tls)?;
        let listener = TcpListener::bind(config.addr)
            .await
            .map_err(|e| format!("cannot listen on {}: {e}", config.addr))?;
        let addr = listener.local_addr().map_err(|e| e.to_string())?;
        let state = AppState::new(&config);
        let scheme = if tls.is_some() { "https" } else { "http" };
        tracing::info!(
            %addr,
            scheme,
            workers = state.pool.workers(),
            async_threads,
            "listening on {addr}"
        );
        access::warn_if_open(addr, &state.access);
        serve_on(listener, tls, state, signals.received())
            .await
            .map_err(|e| e.to_string())
    })
}
