//! `GET /healthz` (the process answers) and `GET /readyz` (it takes plans).

use crate::http::state::AppState;
use axum::Json;
use axum::extract::State;
use axum::http::StatusCode;
use serde::Serialize;
use utoipa::ToSchema;

/// `GET /healthz`: always `ok` while the process answers.
#[derive(Debug, Clone, Copy, Serialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum Liveness {
    Ok,
}

/// The body of `GET /healthz`.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Health {
    #[schema(inline)]
    pub status: Liveness,
}

/// Whether the service takes plans.
#[derive(Debug, Clone, Copy, Serialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum ReadinessStatus {
    Ready,
    ShuttingDown,
}

/// The body of `GET /readyz`: the status and the planning pool's load.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct Readiness {
    #[schema(inline)]
    pub status: ReadinessStatus,
    pub workers: usize,
    pub busy: usize,
    pub queued: usize,
}

/// Liveness: the process answers
#[utoipa::path(
    get,
    path = "/healthz",
    operation_id = "healthz",
    responses((status = 200, description = "Alive.", body = inline(Health)))
)]
pub async fn healthz() -> Json<Health> {
    Json(Health {
        status: Liveness::Ok,
    })
}

/// Readiness: the service takes plans
#[utoipa::path(
    get,
    path = "/readyz",
    operation_id = "readyz",
    responses(
        (status = 200, description = "Ready.", body = Readiness),
        (status = 503, description = "Shutting down.", body = Readiness),
    )
)]
pub async fn readyz(State(state): State<AppState>) -> (StatusCode, Json<Readiness>) {
    let pool = &state.pool;
    let (code, status) = if state.is_shutting_down() {
        (
            StatusCode::SERVICE_UNAVAILABLE,
            ReadinessStatus::ShuttingDown,
        )
    } else {
        (StatusCode::OK, ReadinessStatus::Ready)
    };
    let body = Readiness {
        status,
        workers: pool.workers(),
        busy: pool.busy(),
        queued: pool.queued(),
    };
    (code, Json(body))
}
