//! `POST /v1/plan`: validate on the async side (cheap), plan on the pool under the
//! request's deadline, and cancel the plan if the client hangs up.

use crate::api::{ApiError, ErrorKind, PlanResponse, parse_plan_request, plan_job};
use crate::core::pipeline;
use crate::core::planner::Termination;
use crate::http::error::Problem;
use crate::http::state::AppState;
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// Raises the cancel flag when dropped: axum drops the handler when the client disconnects.
struct CancelOnDrop(Arc<AtomicBool>);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

fn is_json(headers: &HeaderMap) -> bool {
    let Some(value) = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
    else {
        return false;
    };
    let mime = value
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase();
    mime == "application/json" || (mime.starts_with("application/") && mime.ends_with("+json"))
}

fn body_error(rejection: BytesRejection) -> ApiError {
    if rejection.status() == StatusCode::PAYLOAD_TOO_LARGE {
        ApiError::new(
            ErrorKind::PayloadTooLarge,
            "body: larger than the configured limit (PANDA_PLANNER_MAX_BODY_BYTES)",
        )
    } else {
        ApiError::new(
            ErrorKind::MalformedBody,
            format!("body: {}", rejection.body_text()),
        )
    }
}

pub async fn plan(
    State(state): State<AppState>,
    headers: HeaderMap,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, Problem> {
    let refuse = |reason: &str, err: ApiError| {
        state.metrics.record_rejection(reason);
        err
    };
    if state.is_shutting_down() {
        return Err(refuse(
            "shutting_down",
            ApiError::new(ErrorKind::ShuttingDown, "the service is shutting down"),
        )
        .into());
    }
    if !is_json(&headers) {
        let detail = "content-type: expected application/json";
        return Err(refuse(
            "unsupported_media_type",
            ApiError::new(ErrorKind::UnsupportedMediaType, detail),
        )
        .into());
    }
    let body = body.map_err(|r| refuse("body", body_error(r)))?;
    let request = parse_plan_request(&body).map_err(|e| refuse("malformed", e))?;
    let job = plan_job(request, &state.limits).map_err(|e| refuse("invalid", e))?;

    let cancel = Arc::new(AtomicBool::new(false));
    let _guard = CancelOnDrop(Arc::clone(&cancel));
    let termination = Termination::with_timeout(job.timeout).with_cancel_flag(cancel);
    let max_rows = state.max_path_rows;
    let worker_state = state.clone();
    let submitted = state.pool.try_submit(move || {
        let response = PlanResponse::new(&job, &pipeline::run(&job, &termination, max_rows));
        worker_state
            .metrics
            .record_plan(response.status, response.diagnostics.planning_time_ms / 1e3);
        serde_json::to_vec(&response).expect("plan responses serialize")
    });
    let result = submitted.map_err(|_| {
        let detail = "every planning worker is busy and the queue is full; retry later";
        refuse("overloaded", ApiError::new(ErrorKind::Overloaded, detail))
    })?;
    let body = result.await.map_err(|_| {
        tracing::error!("a plan panicked inside the planner");
        ApiError::new(
            ErrorKind::Internal,
            "the plan failed inside the planner; this is a bug, please report it",
        )
    })?;
    Ok(([(header::CONTENT_TYPE, "application/json")], body).into_response())
}
