//! A request body that must arrive in full by a deadline set when its head arrived.
//!
//! tower-http's body timeout bounds the gap between frames, which a client sending a byte
//! just inside each gap defeats; this bounds the whole body, which is what holds a
//! connection.
//!
//! # Behaviour
//!
//! Frames pass through until the deadline; a body still incomplete then yields
//! [`BodyTimeout`], which the handlers answer 408. A body that has ended never times out.

use axum::body::Bytes;
use http_body::{Body, Frame, SizeHint};
use hyper::body::Incoming;
use std::pin::Pin;
use std::task::{Context, Poll};
use std::time::Duration;
use tokio::time::{Sleep, sleep};

/// The body did not arrive in full within its bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BodyTimeout(pub Duration);

impl std::fmt::Display for BodyTimeout {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "not received in full within {} ms of the request head (PANDA_PLANNER_BODY_TIMEOUT_MS)",
            self.0.as_millis()
        )
    }
}

impl std::error::Error for BodyTimeout {}

pub struct DeadlineBody {
    body: Incoming,
    limit: Duration,
    deadline: Pin<Box<Sleep>>,
}

impl DeadlineBody {
    pub fn new(body: Incoming, limit: Duration) -> Self {
        DeadlineBody {
            body,
            limit,
            deadline: Box::pin(sleep(limit)),
        }
    }
}

impl Body for DeadlineBody {
    type Data = Bytes;
    type Error = Box<dyn std::error::Error + Send + Sync>;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<Frame<Bytes>, Self::Error>>> {
        let this = &mut *self;
        match Pin::new(&mut this.body).poll_frame(cx) {
            Poll::Ready(frame) => Poll::Ready(frame.map(|f| f.map_err(Into::into))),
            Poll::Pending => match this.deadline.as_mut().poll(cx) {
                Poll::Ready(()) => Poll::Ready(Some(Err(Box::new(BodyTimeout(this.limit))))),
                Poll::Pending => Poll::Pending,
            },
        }
    }

    fn is_end_stream(&self) -> bool {
        self.body.is_end_stream()
    }

    fn size_hint(&self) -> SizeHint {
        self.body.size_hint()
    }
}
