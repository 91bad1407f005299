//! `GET /metrics`: Prometheus (OpenMetrics) text, with the pool gauges read at scrape time.

use crate::http::state::AppState;
use axum::extract::State;
use axum::http::header;
use axum::response::IntoResponse;

pub const CONTENT_TYPE: &str = "application/openmetrics-text; version=1.0.0; charset=utf-8";

/// Prometheus metrics (OpenMetrics text)
#[utoipa::path(
    get,
    path = "/metrics",
    operation_id = "metrics",
    responses((status = 200,
        description = "Metrics: `panda_planner_http_requests_total{route,method,status}`, `panda_planner_plan_duration_seconds{status}`, `panda_planner_plans_total{status}`, `panda_planner_rejected_requests_total{reason}`, `panda_planner_plan_queue_depth`, `panda_planner_plan_workers_busy`, `panda_planner_plan_workers`.",
        body = String, content_type = "application/openmetrics-text"))
)]
pub async fn get(State(state): State<AppState>) -> impl IntoResponse {
    state.metrics.queue_depth.set(state.pool.queued() as i64);
    state.metrics.workers_busy.set(state.pool.busy() as i64);
    (
        [(header::CONTENT_TYPE, CONTENT_TYPE)],
        state.metrics.render(),
    )
}
