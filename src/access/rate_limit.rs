//! Per-client rate limiting: one token bucket (GCRA, `governor`) per bearer token, or per
//! client address for callers without a valid token.
//!
//! # Behaviour
//!
//! `--rate-limit RPS` lets each client make RPS requests a second on average, with bursts of
//! up to RPS requests (at least one). A request beyond its bucket is refused with how long
//! until the bucket admits one again, which the service sends as `Retry-After` (whole
//! seconds, at least 1). The address is the peer's IP (not its port: a client opening a new
//! connection per request is still one client); behind a proxy every client shares the
//! proxy's address, so give each client its own token there.
//!
//! # Cost
//!
//! One hash-map lookup and an atomic compare-and-swap per request. The map holds one small
//! state per client seen; every [`PRUNE_EVERY`] checks, buckets that have refilled are
//! dropped, so addresses that came once do not accumulate.

use super::tokens::TokenId;
use governor::clock::Clock;
use governor::{DefaultKeyedRateLimiter, Quota};
use std::net::IpAddr;
use std::num::NonZeroU32;
use std::str::FromStr;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Duration;

/// Checks between two prunings of refilled buckets.
pub const PRUNE_EVERY: u64 = 4096;
/// Largest `--rate-limit`.
pub const MAX_RPS: f64 = 1_000_000.0;

/// A `--rate-limit` value: requests per second per client.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RequestsPerSecond(f64);

impl FromStr for RequestsPerSecond {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        let rps: f64 = text
            .trim()
            .parse()
            .map_err(|e| format!("{text:?} is not a number of requests per second ({e})"))?;
        if !(rps > 0.0 && rps <= MAX_RPS) {
            return Err(format!(
                "{text:?}: requests per second must be above 0 and at most {MAX_RPS}"
            ));
        }
        Ok(RequestsPerSecond(rps))
    }
}

impl RequestsPerSecond {
    /// The bucket: one request every 1/RPS seconds, bursts of RPS (at least one).
    fn quota(self) -> Quota {
        let period = Duration::from_secs_f64(1.0 / self.0).max(Duration::from_nanos(1));
        let burst = NonZeroU32::new(self.0.ceil() as u32).unwrap_or(NonZeroU32::MIN);
        Quota::with_period(period)
            .expect("the period is at least a nanosecond")
            .allow_burst(burst)
    }
}

/// Who a bucket belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ClientKey {
    Token(TokenId),
    Address(IpAddr),
    /// A request whose peer address is unknown (the router served without connection
    /// info): all such requests share one bucket.
    Unknown,
}

impl ClientKey {
    /// Its label in the metrics.
    pub fn kind(self) -> &'static str {
        match self {
            ClientKey::Token(_) => "token",
            ClientKey::Address(_) | ClientKey::Unknown => "address",
        }
    }
}

/// The buckets of every client.
#[derive(Debug)]
pub struct ClientBuckets {
    buckets: DefaultKeyedRateLimiter<ClientKey>,
    checks: AtomicU64,
}

impl ClientBuckets {
    pub fn new(rate: RequestsPerSecond) -> Self {
        ClientBuckets {
            buckets: governor::RateLimiter::keyed(rate.quota()),
            checks: AtomicU64::new(0),
        }
    }

    /// Takes one request from `key`'s bucket: `Err` holds how long until it admits one.
    pub fn check(&self, key: ClientKey) -> Result<(), Duration> {
        if self.checks.fetch_add(1, Ordering::Relaxed) % PRUNE_EVERY == PRUNE_EVERY - 1 {
            self.buckets.retain_recent();
        }
        self.buckets
            .check_key(&key)
            .map_err(|refused| refused.wait_time_from(self.buckets.clock().now()))
    }
}

/// `Retry-After` for a wait: whole seconds, rounded up, at least 1.
pub fn retry_after_seconds(wait: Duration) -> u64 {
    wait.as_secs_f64().ceil().max(1.0) as u64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_outside_the_range_are_refused_naming_the_rule() {
        for text in ["0", "-1", "nan", "inf", "2e6"] {
            let error = text.parse::<RequestsPerSecond>().unwrap_err();
            assert!(error.contains("above 0 and at most"), "{text}: {error}");
        }
        let error = "ten".parse::<RequestsPerSecond>().unwrap_err();
        assert!(
            error.contains("not a number of requests per second"),
            "{error}"
        );
    }

    #[test]
    fn a_client_gets_its_burst_then_a_wait_and_others_keep_theirs() {
        let limiter = ClientBuckets::new("2".parse().unwrap());
        let a = ClientKey::Address([10, 0, 0, 1].into());
        let b = ClientKey::Token(TokenId(0));
        assert!(limiter.check(a).is_ok());
        assert!(limiter.check(a).is_ok());
        let wait = limiter.check(a).unwrap_err();
        assert!(
            wait > Duration::ZERO && wait <= Duration::from_millis(500),
            "{wait:?}"
        );
        assert_eq!(retry_after_seconds(wait), 1);
        assert!(
            limiter.check(b).is_ok(),
            "another client has its own bucket"
        );
    }

    #[test]
    fn a_slow_rate_asks_for_a_long_wait() {
        let limiter = ClientBuckets::new("0.1".parse().unwrap());
        assert!(limiter.check(ClientKey::Unknown).is_ok());
        let wait = limiter.check(ClientKey::Unknown).unwrap_err();
        assert!(wait > Duration::from_secs(9), "{wait:?}");
        assert_eq!(retry_after_seconds(wait), 10);
    }
}
