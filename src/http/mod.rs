//! The HTTP shell: extract, convert through `api`, plan on the bounded pool, answer.
//!
//! [`router`] builds the whole application from an [`AppState`]; [`serve`] runs it on a
//! listener until a shutdown future resolves, then finishes the plans in flight.

pub mod access;
pub mod error;
pub mod metrics;
pub mod pool;
pub mod router;
pub mod routes;
pub mod state;

pub use router::router;
pub use state::AppState;

use crate::config::ServeConfig;
use axum::serve::ListenerExt;
use std::future::Future;
use std::net::SocketAddr;
use tokio::net::TcpListener;
use tokio::signal::unix::{Signal, SignalKind, signal};

/// Serves until `shutdown` resolves: then readiness turns 503 and plans are refused, the
/// listener closes, in-flight requests finish, and the pool's threads are joined.
///
/// Accepted connections have Nagle's algorithm off: a plan answer's last partial segment
/// goes out at once instead of waiting for the client to acknowledge the ones before it.
pub async fn serve(
    listener: TcpListener,
    state: AppState,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    let app = router(state.clone());
    let flag = state.clone();
    let listener = listener.tap_io(|tcp| {
        if let Err(error) = tcp.set_nodelay(true) {
            tracing::warn!(%error, "could not turn Nagle's algorithm off on a connection");
        }
    });
    axum::serve(
        listener,
        app.into_make_service_with_connect_info::<SocketAddr>(),
    )
    .with_graceful_shutdown(async move {
        shutdown.await;
        flag.begin_shutdown();
        tracing::info!("shutting down: finishing plans in flight");
    })
    .await?;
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
        let listener = TcpListener::bind(config.addr)
            .await
            .map_err(|e| format!("cannot listen on {}: {e}", config.addr))?;
        let addr = listener.local_addr().map_err(|e| e.to_string())?;
        let state = AppState::new(&config);
        tracing::info!(
            %addr,
            workers = state.pool.workers(),
            async_threads,
            "listening on {addr}"
        );
        access::warn_if_open(addr, &state.access);
        serve(listener, state, signals.received())
            .await
            .map_err(|e| e.to_string())
    })
}
