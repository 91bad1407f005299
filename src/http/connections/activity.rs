//! What one connection is doing, as its watchdog needs to know: requests in flight, when
//! the last byte moved, and when the head being read began.
//!
//! [`ActivityIo`] records every read and write of the connection's stream; the service
//! that hands requests to the router marks them in flight ([`Activity::request_begins`]).
//! Both run on the connection's own task, so relaxed atomics suffice.
//!
//! # Behaviour
//!
//! With a request in flight nothing expires: the plan's own deadline and the body's bound
//! it. Otherwise a head that began arriving expires `head_timeout` after its first byte,
//! however slowly the rest trickles in, and a connection that moved no byte expires
//! `idle_timeout` after its last one.

use crate::config::ConnectionLimits;
use std::io;
use std::pin::Pin;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::task::{Context, Poll};
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};
use tokio::sync::Notify;
use tokio::time::Instant;

/// Why a connection was closed by its watchdog.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Expiry {
    /// A request head did not arrive in full within the head timeout.
    HeadTimeout,
    /// No request in flight and no byte moved within the idle timeout.
    IdleTimeout,
}

impl Expiry {
    pub fn as_str(self) -> &'static str {
        match self {
            Expiry::HeadTimeout => "head_timeout",
            Expiry::IdleTimeout => "idle_timeout",
        }
    }
}

/// The watchdog's verdict at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    Expired(Expiry),
    /// Nothing expires before this instant (unless a head begins: see [`Activity::head_begun`]).
    CheckAt(Instant),
}

#[derive(Debug)]
pub struct Activity {
    opened: Instant,
    /// Milliseconds from `opened` to the last byte read or written.
    last_io_ms: AtomicU64,
    /// One more than the milliseconds from `opened` to the first byte of the head being
    /// read; 0 while no head is being read.
    head_began_ms: AtomicU64,
    in_flight: AtomicUsize,
    head_begun: Notify,
}

impl Activity {
    pub fn new() -> Arc<Self> {
        Arc::new(Activity {
            opened: Instant::now(),
            last_io_ms: AtomicU64::new(0),
            head_began_ms: AtomicU64::new(0),
            in_flight: AtomicUsize::new(0),
            head_begun: Notify::new(),
        })
    }

    fn elapsed_ms(&self) -> u64 {
        u64::try_from(self.opened.elapsed().as_millis()).unwrap_or(u64::MAX)
    }

    fn at(&self, ms: u64) -> Instant {
        self.opened + std::time::Duration::from_millis(ms)
    }

    fn record_io(&self, read: bool) {
        let now = self.elapsed_ms();
        self.last_io_ms.store(now, Ordering::Relaxed);
        if read
            && self.in_flight.load(Ordering::Relaxed) == 0
            && self.head_began_ms.load(Ordering::Relaxed) == 0
        {
            self.head_began_ms.store(now + 1, Ordering::Relaxed);
            self.head_begun.notify_one();
        }
    }

    /// A head was read and goes to the router; the guard ends the request when dropped.
    pub fn request_begins(self: &Arc<Self>) -> InFlight {
        self.in_flight.fetch_add(1, Ordering::Relaxed);
        self.head_began_ms.store(0, Ordering::Relaxed);
        InFlight(Arc::clone(self))
    }

    /// Resolves when a new head begins, which may bring the next expiry forward.
    pub async fn head_begun(&self) {
        self.head_begun.notified().await;
    }

    pub fn verdict(&self, limits: &ConnectionLimits, now: Instant) -> Verdict {
        let (deadline, expiry) = if self.in_flight.load(Ordering::Relaxed) > 0 {
            return Verdict::CheckAt(now + limits.idle_timeout());
        } else {
            match self.head_began_ms.load(Ordering::Relaxed) {
                0 => (
                    self.at(self.last_io_ms.load(Ordering::Relaxed)) + limits.idle_timeout(),
                    Expiry::IdleTimeout,
                ),
                began => (
                    self.at(began - 1) + limits.head_timeout(),
                    Expiry::HeadTimeout,
                ),
            }
        };
        if now >= deadline {
            Verdict::Expired(expiry)
        } else {
            Verdict::CheckAt(deadline)
        }
    }
}

/// A request in flight on its connection.
pub struct InFlight(Arc<Activity>);

impl Drop for InFlight {
    fn drop(&mut self) {
        let activity = &self.0;
        activity.in_flight.fetch_sub(1, Ordering::Relaxed);
        activity
            .last_io_ms
            .store(activity.elapsed_ms(), Ordering::Relaxed);
    }
}

/// A stream whose every read and write is recorded in its connection's [`Activity`].
pub struct ActivityIo<S> {
    stream: S,
    activity: Arc<Activity>,
}

impl<S> ActivityIo<S> {
    pub fn new(stream: S, activity: Arc<Activity>) -> Self {
        ActivityIo { stream, activity }
    }
}

impl<S: AsyncRead + Unpin> AsyncRead for ActivityIo<S> {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        let before = buf.filled().len();
        let polled = Pin::new(&mut self.stream).poll_read(cx, buf);
        if matches!(polled, Poll::Ready(Ok(()))) && buf.filled().len() > before {
            self.activity.record_io(true);
        }
        polled
    }
}

impl<S: AsyncWrite + Unpin> AsyncWrite for ActivityIo<S> {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        data: &[u8],
    ) -> Poll<io::Result<usize>> {
        let polled = Pin::new(&mut self.stream).poll_write(cx, data);
        if matches!(polled, Poll::Ready(Ok(n)) if n > 0) {
            self.activity.record_io(false);
        }
        polled
    }

    fn poll_write_vectored(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        bufs: &[io::IoSlice<'_>],
    ) -> Poll<io::Result<usize>> {
        let polled = Pin::new(&mut self.stream).poll_write_vectored(cx, bufs);
        if matches!(polled, Poll::Ready(Ok(n)) if n > 0) {
            self.activity.record_io(false);
        }
        polled
    }

    fn is_write_vectored(&self) -> bool {
        self.stream.is_write_vectored()
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.stream).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.stream).poll_shutdown(cx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    fn limits() -> ConnectionLimits {
        ConnectionLimits {
            head_timeout_ms: 100,
            body_timeout_ms: 100,
            idle_timeout_ms: 1_000,
            max_connections: 1,
        }
    }

    fn after(ms: u64) -> Instant {
        Instant::now() + Duration::from_millis(ms)
    }

    #[test]
    fn an_idle_connection_expires_the_idle_time_after_its_last_byte_not_the_head_time() {
        let activity = Activity::new();
        let limits = limits();
        activity.record_io(false);
        assert!(matches!(
            activity.verdict(&limits, after(500)),
            Verdict::CheckAt(_)
        ));
        assert_eq!(
            activity.verdict(&limits, after(1_050)),
            Verdict::Expired(Expiry::IdleTimeout)
        );
    }

    #[test]
    fn a_head_expires_from_its_first_byte_and_a_request_in_flight_never() {
        let activity = Activity::new();
        let limits = limits();
        activity.record_io(true);
        // More bytes of the same head do not restart its clock.
        activity.record_io(true);
        assert_eq!(
            activity.verdict(&limits, after(150)),
            Verdict::Expired(Expiry::HeadTimeout)
        );
        let request = activity.request_begins();
        assert!(matches!(
            activity.verdict(&limits, after(60_000)),
            Verdict::CheckAt(_)
        ));
        drop(request);
        // Between requests only the idle bound runs, until the next head's first byte.
        assert!(matches!(
            activity.verdict(&limits, after(150)),
            Verdict::CheckAt(_)
        ));
        activity.record_io(true);
        assert_eq!(
            activity.verdict(&limits, after(150)),
            Verdict::Expired(Expiry::HeadTimeout)
        );
    }
}
