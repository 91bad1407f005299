//! The HTTP shell: extract, convert through `api`, plan on the bounded pool, answer.
//!
//! [`router`] builds the whole application from an [`AppState`]; [`serve`] runs it on a
//! listener until a shutdown future resolves, then finishes the plans in flight.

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
use tokio::net::TcpListener;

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
    axum::serve(listener, app)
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

/// Resolves on SIGTERM or Ctrl-C.
pub async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let terminate = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut signal) => {
                signal.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let terminate = std::future::pending::<()>();
    tokio::select! {
        () = ctrl_c => {},
        () = terminate => {},
    }
}

/// Runs the service from a configuration until SIGTERM or Ctrl-C.
pub fn serve_blocking(config: ServeConfig) -> Result<(), String> {
    crate::telemetry::init(config.log_format, &config.log)?;
    let async_threads = config.async_thread_count();
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(async_threads)
        .enable_all()
        .build()
        .map_err(|e| format!("cannot start the async runtime: {e}"))?;
    runtime.block_on(async {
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
        serve(listener, state, shutdown_signal())
            .await
            .map_err(|e| e.to_string())
    })
}
