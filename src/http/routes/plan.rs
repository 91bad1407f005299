//! `POST /v1/plan`: validate on the async side (cheap), plan on the pool under the
//! request's deadline, and cancel the plan if the client hangs up. A request with
//! `attempts` above 1 plans its seeds through [`crate::http::best_of`].

use crate::api::attempts::best_of_job;
use crate::api::error::Problem as ProblemDocument;
use crate::api::response::StageTimesReport;
use crate::api::{ApiError, ErrorKind, PlanRequest, PlanResponse, parse_plan_request};
use crate::core::pipeline;
use crate::core::planner::Termination;
use crate::http::best_of::{AttemptsFailed, plan_best_of};
use crate::http::connections::deadline_body::BodyTimeout;
use crate::http::error::Problem;
use crate::http::state::AppState;
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::http::{HeaderMap, HeaderName, StatusCode, header};
use axum::response::{IntoResponse, Response};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// Raises the cancel flag when dropped: axum drops the handler when the client disconnects.
pub(crate) struct CancelOnDrop(pub(crate) Arc<AtomicBool>);

impl Drop for CancelOnDrop {
    fn drop(&mut self) {
        self.0.store(true, Ordering::Relaxed);
    }
}

pub(crate) fn is_json(headers: &HeaderMap) -> bool {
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

/// Whether the body failed because it did not arrive within the connection's bound.
fn timed_out(rejection: &BytesRejection) -> Option<BodyTimeout> {
    let mut cause: Option<&(dyn std::error::Error + 'static)> = Some(rejection);
    while let Some(error) = cause {
        if let Some(timeout) = error.downcast_ref::<BodyTimeout>() {
            return Some(*timeout);
        }
        cause = error.source();
    }
    None
}

pub(crate) fn body_error(rejection: BytesRejection) -> ApiError {
    if let Some(timeout) = timed_out(&rejection) {
        ApiError::new(ErrorKind::RequestTimeout, format!("body: {timeout}"))
    } else if rejection.status() == StatusCode::PAYLOAD_TOO_LARGE {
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

/// Plan a path from start to goal
///
/// Runs the plan on the bounded planning pool under its deadline. Answers 200 whenever the
/// planner ran, whatever its status. A client that disconnects cancels its plan. With
/// `attempts` N above 1, plans N seeds at once on at most half the workers and answers the
/// best reached plan by `best_by`; `diagnostics.attempts` lists the attempts.
#[utoipa::path(
    post,
    path = "/v1/plan",
    operation_id = "plan",
    request_body(content = PlanRequest, content_type = "application/json", examples(
        ("builtin" = (summary = "The map3 course pair", value = json!({
            "map": "map3",
            "start": [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707],
            "goal": [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707]
        }))),
        ("boxes" = (summary = "Inline boxes, with parameters and a seed", value = json!({
            "map": {"boxes": [[0.2, -0.1, 0.05, 0.6, 0.1, 0.45]]},
            "start": [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707],
            "goal": [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707],
            "params": {"step_size": 0.02, "repulsive_gain": 0.001},
            "seed": 7,
            "timeout_ms": 2000
        }))),
        ("best_of" = (summary = "Best of 4 seeds by trajectory duration", value = json!({
            "map": "map1",
            "start": [0.0, -1.0, 0.0, -2.0, 0.0, 1.57, 0.0],
            "goal": [-1.2, 1.57, 1.57, -2.07, -1.57, 1.57, 0.7],
            "seed": 10,
            "attempts": 4,
            "best_by": "duration",
            "timeout_ms": 5000
        }))),
        ("text" = (summary = "A course map file posted as text", value = json!({
            "map": {"text": "# map3\nblock 0.2 -0.1 0.05 0.6 0.1 0.45\n"},
            "start": [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707],
            "goal": [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707]
        }))),
        ("objects" = (summary = "Posed objects: a turned block, a can and a ball", value = json!({
            "map": {"objects": [
                {"id": "block", "type": "box", "size": [0.3, 0.2, 0.3], "position": [0.42, 0.0, 0.2],
                 "orientation": [0.0, 0.0, 0.2588190451025208, 0.9659258262890683]},
                {"id": "can", "type": "cylinder", "height": 0.2, "radius": 0.04, "position": [0.76, 0.0, 0.45]},
                {"type": "sphere", "radius": 0.05, "position": [-0.4, 0.0, 0.6]}
            ]},
            "start": [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707],
            "goal": [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707]
        }))),
        ("collision_objects" = (summary = "The same scene as MoveIt collision objects (rosbridge JSON)", value = json!({
            "map": {"collision_objects": [{
                "header": {"frame_id": "panda_link0"},
                "id": "cell",
                "pose": {"position": {"x": 0.5, "y": 0.0, "z": 0.25}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
                "primitives": [
                    {"type": 1, "dimensions": [0.3, 0.2, 0.3]},
                    {"type": "CYLINDER", "dimensions": [0.2, 0.04]},
                    {"type": 2, "dimensions": [0.05]}
                ],
                "primitive_poses": [
                    {"position": {"x": -0.08, "y": 0.0, "z": -0.05}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.2588190451025208, "w": 0.9659258262890683}},
                    {"position": {"x": 0.26, "y": 0.0, "z": 0.2}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
                    {"position": {"x": -0.9, "y": 0.0, "z": 0.35}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}}
                ],
                "operation": 0
            }]},
            "start": [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707],
            "goal": [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707]
        }))),
        ("fr3_floor" = (summary = "The map3 course pair for the FR3, above the course's floor", value = json!({
            "map": "map3",
            "start": [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707],
            "goal": [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707],
            "robot": "fr3",
            "floor": true
        }))),
    )),
    responses(
        (status = 200, description = "The planner ran; `status` says how it ended.", body = PlanResponse,
            headers(("x-request-id" = String, description = "The request id: the caller's `x-request-id` if it sent one, a new UUID otherwise."),
                ("Server-Timing" = String, description = "Each stage's wall time in ms, as `diagnostics.stage_times` and the serialisation of this body: `validation;dur=0.041, planning;dur=1.2, shortcut;dur=0.3, timing;dur=0.01, final_check;dur=9.8, serialisation;dur=0.05`."))),
        (status = 400, description = "Malformed body: not JSON, wrong types, unknown or missing fields.",
            body = ProblemDocument, content_type = "application/problem+json", example = json!({
                "type": "/problems/malformed-body",
                "title": "Malformed request body",
                "status": 400,
                "detail": "start[6]: invalid type: string \"x\", expected f64 at line 1 column 52"
            })),
        (status = 408, description = "The body did not arrive in full within the server's bound (10 s by default); the connection is closed.",
            body = ProblemDocument, content_type = "application/problem+json"),
        (status = 413, description = "The body is larger than the server's limit (1 MiB by default).",
            body = ProblemDocument, content_type = "application/problem+json"),
        (status = 415, description = "The body is not `application/json`.",
            body = ProblemDocument, content_type = "application/problem+json", example = json!({
                "type": "/problems/unsupported-media-type",
                "title": "Unsupported media type",
                "status": 415,
                "detail": "content-type: expected application/json"
            })),
        (status = 422, description = "A value breaks a rule: joint count, joint limits of the robot profile, start or goal in collision with a box, in self-collision or below the floor, unknown map, malformed map text, box bounds, box count, parameter ranges, timeout, unknown robot profile, floor height, `attempts` beyond 1 to the server's maximum, unknown `best_by`. E.g. `goal is in self-collision: Franka's capsules of link1 and hand overlap by 0.1236 m (with the 0.03 m margin)`.",
            body = ProblemDocument, content_type = "application/problem+json", example = json!({
                "type": "/problems/invalid-value",
                "title": "Invalid request value",
                "status": 422,
                "detail": "goal[5] = -1.57 is below joint 6's lower limit -0.0175"
            })),
        (status = 503, description = "Every worker is busy and the admission queue is full, or the service is shutting down.",
            body = ProblemDocument, content_type = "application/problem+json",
            headers(("Retry-After" = u32, description = "Seconds to wait before retrying."))),
        (status = 500, description = "A plan failed inside the service: a bug, never an answer to bad input. The planning worker survives it.",
            body = ProblemDocument, content_type = "application/problem+json"),
    )
)]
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
    let validating = Instant::now();
    let request = parse_plan_request(&body).map_err(|e| refuse("malformed", e))?;
    let (job, attempts) = best_of_job(request, &state.limits).map_err(|e| refuse("invalid", e))?;
    let validation = validating.elapsed();

    let cancel = Arc::new(AtomicBool::new(false));
    let _guard = CancelOnDrop(Arc::clone(&cancel));
    let termination = Termination::with_timeout(job.timeout).with_cancel_flag(cancel);
    if attempts.count > 1 {
        let response = plan_best_of(&state, job, attempts, termination)
            .await
            .map_err(|failure| match failure {
                AttemptsFailed::Overloaded => refuse("overloaded", overloaded()),
                AttemptsFailed::Panicked => planner_panicked(),
            })?
            .with_validation_time(validation);
        let serialising = Instant::now();
        let body = serde_json::to_vec(&response).expect("plan responses serialize");
        let timing = server_timing(&response.diagnostics.stage_times, serialising.elapsed());
        return Ok(json_answer(body, timing));
    }
    let max_rows = state.max_path_rows;
    let worker_state = state.clone();
    let submitted = state.pool.try_submit(move || {
        let response = PlanResponse::new(&job, &pipeline::run(&job, &termination, max_rows))
            .with_validation_time(validation);
        worker_state
            .metrics
            .record_plan(response.status, response.diagnostics.planning_time_ms / 1e3);
        let serialising = Instant::now();
        let body = serde_json::to_vec(&response).expect("plan responses serialize");
        let timing = server_timing(&response.diagnostics.stage_times, serialising.elapsed());
        (body, timing)
    });
    let result = submitted.map_err(|_| refuse("overloaded", overloaded()))?;
    let (body, timing) = result.await.map_err(|_| planner_panicked())?;
    Ok(json_answer(body, timing))
}

/// The 503 of a full pool.
fn overloaded() -> ApiError {
    let detail = "every planning worker is busy and the queue is full; retry later";
    ApiError::new(ErrorKind::Overloaded, detail)
}

/// The 500 of a plan that panicked inside the planner (a bug, never bad input).
fn planner_panicked() -> ApiError {
    tracing::error!("a plan panicked inside the planner");
    ApiError::new(
        ErrorKind::Internal,
        "the plan failed inside the planner; this is a bug, please report it",
    )
}

/// A plan answer: its JSON body and its `Server-Timing` header.
fn json_answer(body: Vec<u8>, timing: String) -> Response {
    (
        [
            (header::CONTENT_TYPE, "application/json".to_string()),
            (HeaderName::from_static("server-timing"), timing),
        ],
        body,
    )
        .into_response()
}

/// The `Server-Timing` header of a plan: each stage of `diagnostics.stage_times` and the
/// serialisation of the answer, which only the header can carry, in ms.
fn server_timing(stages: &StageTimesReport, serialisation: Duration) -> String {
    let entries = [
        ("validation", stages.validation_ms.unwrap_or(0.0)),
        ("planning", stages.planning_ms),
        ("shortcut", stages.shortcut_ms),
        ("timing", stages.timing_ms),
        ("final_check", stages.final_check_ms),
        ("serialisation", serialisation.as_secs_f64() * 1e3),
    ];
    entries
        .iter()
        .map(|(name, ms)| format!("{name};dur={ms:.3}"))
        .collect::<Vec<_>>()
        .join(", ")
}
