//! The accept loop: every connection bounded in count, in time to send a head or a body,
//! and in idle time, then served by hyper's HTTP/1.1 and the router.
//!
//! `axum::serve` bounds none of these, so a client that sends half a head holds its
//! connection and file descriptor for as long as it likes. Here each connection runs on its
//! own task beside a watchdog ([`activity`]) that closes it when a bound passes, and the
//! handlers see the client's address as axum's `ConnectInfo<SocketAddr>`, as with
//! `into_make_service_with_connect_info`.
//!
//! # Behaviour
//!
//! See [`ConnectionLimits`] for the bounds. On shutdown the listener closes first, each
//! connection finishes its request in flight (hyper's graceful shutdown closes idle ones at
//! once) and [`serve_connections`] returns when the last has closed. HTTP/1.1 only: the
//! head bound is an HTTP/1 notion, and no client of the service speaks HTTP/2.
//!
//! # Cost
//!
//! One task, one timer and one `Notify` per open connection; the watchdog wakes only at a
//! deadline or when a head begins, not on a tick, so thousands of idle connections cost
//! memory, not CPU.

pub mod activity;
pub mod deadline_body;
mod refusal;
pub mod tls;

use crate::api::{ApiError, ErrorKind};
use crate::config::ConnectionLimits;
use crate::http::state::AppState;
use activity::{Activity, ActivityIo, Verdict};
use axum::Router;
use axum::body::Body;
use axum::extract::ConnectInfo;
use deadline_body::DeadlineBody;
use hyper::body::Incoming;
use hyper::server::conn::http1;
use hyper_util::rt::TokioIo;
use refusal::Refusal;
use std::future::Future;
use std::net::SocketAddr;
use std::sync::Arc;
use tokio::io::{AsyncRead, AsyncWrite};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{Semaphore, watch};
use tokio_rustls::TlsAcceptor;
use tower::ServiceExt;

/// Accepts on `listener` (HTTPS when `tls` is given) until `shutdown` resolves, then waits
/// for every connection to end.
pub async fn serve_connections(
    listener: TcpListener,
    tls: Option<TlsAcceptor>,
    app: Router,
    state: AppState,
    shutdown: impl Future<Output = ()>,
) {
    let limits = state.connections.clone();
    let open = Arc::new(Semaphore::new(limits.max_connections as usize));
    let refusal = Refusal::new(&ApiError::new(
        ErrorKind::Overloaded,
        format!(
            "connections: the service holds its maximum of {} open connections (PANDA_PLANNER_MAX_CONNECTIONS)",
            limits.max_connections
        ),
    ));
    let (stop, stopping) = watch::channel(());
    let limits = Arc::new(limits);
    let mut shutdown = std::pin::pin!(shutdown);
    loop {
        let (tcp, addr) = tokio::select! {
            () = &mut shutdown => break,
            accepted = listener.accept() => match accepted {
                Ok(accepted) => accepted,
                Err(error) => {
                    accept_failed(&error).await;
                    continue;
                }
            },
        };
        let Ok(permit) = Arc::clone(&open).try_acquire_owned() else {
            state.metrics.connections_refused.inc();
            if tls.is_none() {
                refusal.send(&tcp);
            }
            continue;
        };
        if let Err(error) = tcp.set_nodelay(true) {
            tracing::warn!(%error, "could not turn Nagle's algorithm off on a connection");
        }
        let connection = Connection {
            app: app.clone(),
            addr,
            limits: Arc::clone(&limits),
            state: state.clone(),
            stopping: stopping.clone(),
        };
        let tls = tls.clone();
        tokio::spawn(async move {
            connection.run(tcp, tls).await;
            drop(permit);
        });
    }
    drop(listener);
    drop(stop);
    // Every connection holds a permit until it ends.
    let _all = open.acquire_many(limits.max_connections).await;
}

/// Errors of `accept` come from the kernel: a connection reset before it was accepted is
/// skipped; anything else (out of file descriptors, mostly) is logged and retried after a
/// pause, so the loop does not spin while the condition lasts.
async fn accept_failed(error: &std::io::Error) {
    use std::io::ErrorKind::{ConnectionAborted, ConnectionRefused, ConnectionReset};
    if matches!(
        error.kind(),
        ConnectionAborted | ConnectionRefused | ConnectionReset
    ) {
        return;
    }
    tracing::warn!(%error, "accept failed; retrying in 100 ms");
    tokio::time::sleep(std::time::Duration::from_millis(100)).await;
}

/// One accepted connection and what it needs to be served.
struct Connection {
    app: Router,
    addr: SocketAddr,
    limits: Arc<ConnectionLimits>,
    state: AppState,
    stopping: watch::Receiver<()>,
}

impl Connection {
    async fn run(self, tcp: TcpStream, tls: Option<TlsAcceptor>) {
        let state = self.state.clone();
        let metrics = &state.metrics;
        metrics.connections_open.inc();
        match tls {
            None => self.serve(tcp).await,
            Some(acceptor) => {
                let handshake = acceptor.accept(tcp);
                match tokio::time::timeout(self.limits.head_timeout(), handshake).await {
                    Ok(Ok(stream)) => self.serve(stream).await,
                    Ok(Err(error)) => {
                        tracing::debug!(client = %self.addr, %error, "TLS handshake failed");
                    }
                    Err(_) => metrics.record_stalled("handshake_timeout"),
                }
            }
        }
        metrics.connections_open.dec();
    }

    /// Serves HTTP/1.1 on `stream` until the client closes, a bound passes, or shutdown
    /// has let the request in flight finish.
    async fn serve<S>(mut self, stream: S)
    where
        S: AsyncRead + AsyncWrite + Unpin + Send + 'static,
    {
        let activity = Activity::new();
        let io = TokioIo::new(ActivityIo::new(stream, Arc::clone(&activity)));
        let service = {
            let activity = Arc::clone(&activity);
            let app = self.app.clone();
            let addr = self.addr;
            let body_timeout = self.limits.body_timeout();
            hyper::service::service_fn(move |request: hyper::Request<Incoming>| {
                let in_flight = activity.request_begins();
                let mut request =
                    request.map(|body| Body::new(DeadlineBody::new(body, body_timeout)));
                request.extensions_mut().insert(ConnectInfo(addr));
                let answer = app.clone().oneshot(request);
                async move {
                    let response = answer.await;
                    drop(in_flight);
                    response
                }
            })
        };
        // The watchdog replaces hyper's own head timer, which would also cut idle
        // connections at the head timeout.
        let connection = http1::Builder::new()
            .header_read_timeout(None)
            .serve_connection(io, service);
        let mut connection = std::pin::pin!(connection);
        let mut stopping = false;
        loop {
            let check_at = match activity.verdict(&self.limits, tokio::time::Instant::now()) {
                Verdict::Expired(expiry) => {
                    tracing::debug!(client = %self.addr, reason = expiry.as_str(), "closing a stalled connection");
                    self.state.metrics.record_stalled(expiry.as_str());
                    return;
                }
                Verdict::CheckAt(at) => at,
            };
            tokio::select! {
                served = connection.as_mut() => {
                    if let Err(error) = served {
                        tracing::debug!(client = %self.addr, %error, "connection ended with an error");
                    }
                    return;
                }
                _ = self.stopping.changed(), if !stopping => {
                    stopping = true;
                    connection.as_mut().graceful_shutdown();
                }
                () = activity.head_begun() => {}
                () = tokio::time::sleep_until(check_at) => {}
            }
        }
    }
}
