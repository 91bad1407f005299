//! The termination condition a caller hands a planner: an optional deadline and an optional
//! cancel flag, polled once per iteration.
//!
//! This is the core's only clock: planners read time through [`Termination::elapsed`] and
//! stop themselves when [`Termination::poll`] says so, because a blocking task cannot be
//! aborted from outside.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Why a caller asked the planner to stop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StopReason {
    /// The deadline passed.
    Timeout,
    /// The cancel flag was raised (for example, the client hung up).
    Cancelled,
}

/// A deadline and a cancel flag, both optional.
#[derive(Debug, Clone)]
pub struct Termination {
    started: Instant,
    deadline: Option<Instant>,
    cancel: Option<Arc<AtomicBool>>,
}

impl Termination {
    /// Never stops on its own; only the planner's iteration cap ends the work.
    pub fn unbounded() -> Self {
        Termination {
            started: Instant::now(),
            deadline: None,
            cancel: None,
        }
    }

    /// Stops once `timeout` has passed from now.
    pub fn with_timeout(timeout: Duration) -> Self {
        let started = Instant::now();
        Termination {
            started,
            deadline: Some(started + timeout),
            cancel: None,
        }
    }

    /// Also stops when `flag` becomes true.
    pub fn with_cancel_flag(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// Whether to stop now, and why. Cancellation wins over the deadline.
    #[inline]
    pub fn poll(&self) -> Option<StopReason> {
        if self
            .cancel
            .as_ref()
            .is_some_and(|flag| flag.load(Ordering::Relaxed))
        {
            return Some(StopReason::Cancelled);
        }
        match self.deadline {
            Some(deadline) if Instant::now() >= deadline => Some(StopReason::Timeout),
            _ => None,
        }
    }

    /// Time since this termination value was made.
    pub fn elapsed(&self) -> Duration {
        self.started.elapsed()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unbounded_never_stops() {
        assert_eq!(Termination::unbounded().poll(), None);
    }

    #[test]
    fn a_passed_deadline_stops() {
        let t = Termination::with_timeout(Duration::ZERO);
        assert_eq!(t.poll(), Some(StopReason::Timeout));
        assert_eq!(
            Termination::with_timeout(Duration::from_secs(3600)).poll(),
            None
        );
    }

    #[test]
    fn the_cancel_flag_stops_and_wins_over_the_deadline() {
        let flag = Arc::new(AtomicBool::new(false));
        let t = Termination::with_timeout(Duration::ZERO).with_cancel_flag(flag.clone());
        assert_eq!(t.poll(), Some(StopReason::Timeout));
        flag.store(true, Ordering::Relaxed);
        assert_eq!(t.poll(), Some(StopReason::Cancelled));
    }
}
