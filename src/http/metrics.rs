//! Prometheus metrics of the service, kept in the application state (no global recorder).
//!
//! Names (prefix `panda_planner_`): `http_requests_total{route,method,status}`,
//! `plan_duration_seconds` (histogram of planner time, by status), `plans_total{status}`,
//! `plan_queue_depth`, `plan_workers_busy`, `plan_workers`, `rejected_requests_total{reason}`,
//! `connections_open`, `connections_refused_total` (past the connection cap) and
//! `connections_closed_stalled_total{reason}` (`head_timeout`, `idle_timeout`),
//! and `access_refusals_total{reason}` (401, 403 and 429 answers: `missing_token`,
//! `invalid_token`, `insufficient_scope`, `rate_limited_token`, `rate_limited_address`).

use crate::api::PlanStatus;
use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::encoding::text::encode;
use prometheus_client::metrics::counter::Counter;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use prometheus_client::metrics::histogram::{Histogram, exponential_buckets};
use prometheus_client::registry::Registry;

#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct RequestLabels {
    pub route: String,
    pub method: String,
    pub status: u16,
}

#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct StatusLabel {
    pub status: String,
}

#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct ReasonLabel {
    pub reason: String,
}

fn plan_histogram() -> Histogram {
    Histogram::new(exponential_buckets(0.0001, 2.0, 20))
}

/// Every metric the service exports.
#[derive(Debug)]
pub struct Metrics {
    registry: Registry,
    pub requests: Family<RequestLabels, Counter>,
    pub plan_duration: Family<StatusLabel, Histogram, fn() -> Histogram>,
    pub plans: Family<StatusLabel, Counter>,
    pub rejected: Family<ReasonLabel, Counter>,
    pub access_refusals: Family<ReasonLabel, Counter>,
    pub queue_depth: Gauge,
    pub workers_busy: Gauge,
    pub workers: Gauge,
    pub connections_open: Gauge,
    pub connections_refused: Counter,
    pub connections_stalled: Family<ReasonLabel, Counter>,
}

impl Metrics {
    pub fn new() -> Self {
        let mut registry = Registry::with_prefix("panda_planner");
        let requests = Family::<RequestLabels, Counter>::default();
        let plan_duration =
            Family::<StatusLabel, Histogram, fn() -> Histogram>::new_with_constructor(
                plan_histogram,
            );
        let plans = Family::<StatusLabel, Counter>::default();
        let rejected = Family::<ReasonLabel, Counter>::default();
        let access_refusals = Family::<ReasonLabel, Counter>::default();
        let queue_depth = Gauge::default();
        let workers_busy = Gauge::default();
        let workers = Gauge::default();
        let connections_open = Gauge::default();
        let connections_refused = Counter::default();
        let connections_stalled = Family::<ReasonLabel, Counter>::default();
        registry.register(
            "http_requests",
            "HTTP requests by route, method and status code",
            requests.clone(),
        );
        registry.register(
            "plan_duration_seconds",
            "Planner time per plan, by outcome status",
            plan_duration.clone(),
        );
        registry.register("plans", "Plans run, by outcome status", plans.clone());
        registry.register(
            "rejected_requests",
            "Plan requests refused before planning, by reason",
            rejected.clone(),
        );
        registry.register(
            "access_refusals",
            "Requests refused for their token or their client's rate limit, by reason",
            access_refusals.clone(),
        );
        registry.register(
            "plan_queue_depth",
            "Plans admitted and waiting for a worker",
            queue_depth.clone(),
        );
        registry.register(
            "plan_workers_busy",
            "Planning threads running a plan",
            workers_busy.clone(),
        );
        registry.register(
            "plan_workers",
            "Planning threads in the pool",
            workers.clone(),
        );
        registry.register(
            "connections_open",
            "Client connections open now",
            connections_open.clone(),
        );
        registry.register(
            "connections_refused",
            "Connections refused at once because the connection cap was reached",
            connections_refused.clone(),
        );
        registry.register(
            "connections_closed_stalled",
            "Connections closed for sending a head too slowly or idling too long, by reason",
            connections_stalled.clone(),
        );
        Metrics {
            registry,
            requests,
            plan_duration,
            plans,
            rejected,
            access_refusals,
            queue_depth,
            workers_busy,
            workers,
            connections_open,
            connections_refused,
            connections_stalled,
        }
    }

    /// Records one finished plan.
    pub fn record_plan(&self, status: PlanStatus, seconds: f64) {
        let label = StatusLabel {
            status: status.as_str().to_string(),
        };
        self.plans.get_or_create(&label).inc();
        self.plan_duration.get_or_create(&label).observe(seconds);
    }

    pub fn record_rejection(&self, reason: &str) {
        self.rejected
            .get_or_create(&ReasonLabel {
                reason: reason.to_string(),
            })
            .inc();
    }

    /// Records a connection closed by its watchdog.
    pub fn record_stalled(&self, reason: &str) {
        self.connections_stalled
            .get_or_create(&ReasonLabel {
                reason: reason.to_string(),
            })
            .inc();
    }

    pub fn record_access_refusal(&self, reason: &str) {
        self.access_refusals
            .get_or_create(&ReasonLabel {
                reason: reason.to_string(),
            })
            .inc();
    }

    /// The Prometheus text exposition of every metric.
    pub fn render(&self) -> String {
        let mut text = String::new();
        encode(&mut text, &self.registry).expect("writing to a String cannot fail");
        text
    }
}

impl Default for Metrics {
    fn default() -> Self {
        Self::new()
    }
}
