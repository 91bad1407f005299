//! Bounds on connections and on clients that send slowly or not at all.
//!
//! Without them a client on the lab network could hold a connection open for ever by
//! sending half a request head, trickling a body, or idling after a response, and enough
//! such clients would exhaust the file descriptors of the service.
//!
//! # Behaviour
//!
//! - A request head must arrive within `--head-timeout-ms` of its first byte (a TLS
//!   handshake within the same time of the connection's accept); otherwise the connection
//!   is closed without an answer.
//! - A body must arrive in full within `--body-timeout-ms` of its head: past it the plan is
//!   answered 408 and the connection closed.
//! - A connection with no request in flight that moves no byte for `--idle-timeout-ms` is
//!   closed (an idle keep-alive connection, or a client that stopped reading its answer).
//! - At most `--max-connections` are open at once; past it a new connection gets a canned
//!   503 with `Retry-After` (plain HTTP) or is closed at once (HTTPS), and the ones being
//!   served carry on.

use clap::Args;
use std::time::Duration;

/// The connection bounds, every one a flag and a `PANDA_PLANNER_*` variable.
#[derive(Debug, Clone, Args)]
pub struct ConnectionLimits {
    /// Time a request head may take from its first byte (and a TLS handshake from the
    /// accept), milliseconds.
    #[arg(long, env = "PANDA_PLANNER_HEAD_TIMEOUT_MS", default_value_t = 10_000,
          value_parser = clap::value_parser!(u64).range(1..=3_600_000))]
    pub head_timeout_ms: u64,
    /// Time a request body may take to arrive in full after its head, milliseconds (1 MiB
    /// in the default 10 s is 100 kB/s).
    #[arg(long, env = "PANDA_PLANNER_BODY_TIMEOUT_MS", default_value_t = 10_000,
          value_parser = clap::value_parser!(u64).range(1..=3_600_000))]
    pub body_timeout_ms: u64,
    /// Time a connection with no request in flight may go without moving a byte before it
    /// is closed, milliseconds.
    #[arg(long, env = "PANDA_PLANNER_IDLE_TIMEOUT_MS", default_value_t = 30_000,
          value_parser = clap::value_parser!(u64).range(1..=3_600_000))]
    pub idle_timeout_ms: u64,
    /// Connections open at once; past it new ones are refused at once. Keep it below the
    /// process's open-file limit (`ulimit -n`).
    #[arg(long, env = "PANDA_PLANNER_MAX_CONNECTIONS", default_value_t = 1024,
          value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub max_connections: u32,
}

impl ConnectionLimits {
    pub fn head_timeout(&self) -> Duration {
        Duration::from_millis(self.head_timeout_ms)
    }

    pub fn body_timeout(&self) -> Duration {
        Duration::from_millis(self.body_timeout_ms)
    }

    pub fn idle_timeout(&self) -> Duration {
        Duration::from_millis(self.idle_timeout_ms)
    }
}
