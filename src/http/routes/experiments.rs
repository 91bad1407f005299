//! `POST /v1/experiments`: validate the whole document, then run its cells on the planning
//! pool and stream them back as Server-Sent Events.
//!
//! # Behaviour
//! The document is validated on a blocking thread (it converts one plan request per problem
//! and setting) before the stream starts, so a bad document gets the usual problem answer.
//! A driver task then starts cells while it holds permits of the experiments' share of the
//! workers (`AppState::experiment_slots`), waits for a free place when the pool is full of
//! plans, and sends the cells in index order whatever order they finish in. A cell's slot
//! travels back with its answer and is released when the driver takes that answer (or, once
//! the client is gone, when the pool drops it), always after the pool counted the cell's
//! worker idle: the experiments never hold more workers than slots, not even for a moment,
//! so `/readyz`'s busy count and the slots agree. When the client
//! hangs up, the event channel closes: the driver raises the cells' cancel flag and starts
//! no more. `from_cell` and `Last-Event-ID` skip the cells a client already has; `to_cell`
//! stops before a cell, so that a client can spread one experiment's cells over several
//! streams (and replicas).
//!
//! # Cost
//! One blocking validation, then per cell one pool job and one JSON event; the driver keeps
//! this stream's cell reports for the closing summaries.

use super::plan::{CancelOnDrop, body_error, is_json};
use crate::api::error::Problem as ProblemDocument;
use crate::api::experiment::{
    CellReport, Experiment, ExperimentEnd, ExperimentRequest, ProgressReport,
    parse_experiment_request,
};
use crate::api::{ApiError, ErrorKind};
use crate::core::experiment::run_cell;
use crate::core::planner::Termination;
use crate::http::error::Problem;
use crate::http::state::AppState;
use axum::body::Bytes;
use axum::extract::State;
use axum::extract::rejection::BytesRejection;
use axum::http::{HeaderMap, Uri};
use axum::response::sse::{Event, KeepAlive, Sse};
use axum::response::{IntoResponse, Response};
use futures_util::FutureExt;
use futures_util::stream::{FuturesOrdered, StreamExt};
use std::convert::Infallible;
use std::ops::Range;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::{Duration, Instant};
use tokio::sync::{OwnedSemaphorePermit, mpsc, oneshot};

/// Least time between two progress events.
const PROGRESS_INTERVAL: Duration = Duration::from_millis(500);
/// How long a cell waits before asking a full pool again.
const SATURATED_RETRY: Duration = Duration::from_millis(20);

/// Run an experiment, streaming its cells
///
/// Validates the whole experiment document first (errors as for plans), then runs its cells
/// (problems × grid settings × seeds) on the planning pool, at most half the workers for
/// all experiments together, and streams `text/event-stream`: `experiment`, then one `cell`
/// event per cell in index order (`id:` the cell index) with `progress` events between,
/// then one `summary` per setting and `end`; `error` instead when the run cannot go on.
/// Hanging up stops the experiment. `from_cell` or `Last-Event-ID` (the last cell received)
/// resume it: cells are deterministic. `to_cell` stops before that cell, so that cell ranges
/// of one experiment can run as separate streams, on separate replicas. The book's
/// `experiments.md` gives every event's JSON.
#[utoipa::path(
    post,
    path = "/v1/experiments",
    operation_id = "experiment",
    params(
        ("from_cell" = Option<usize>, Query, description = "The first cell to run (default 0)."),
        ("to_cell" = Option<usize>, Query, description = "The cell to stop before (default: every cell to the last); at least the first cell run, at most the cell count."),
        ("Last-Event-ID" = Option<String>, Header, description = "The last cell index received; the run continues after it (wins over `from_cell`)."),
    ),
    request_body(content = ExperimentRequest, content_type = "application/json"),
    responses(
        (status = 200, description = "The event stream: `experiment` (ExperimentStart), `cell` (CellReport), `progress` (ProgressReport), `summary` (SettingSummary), `end` (ExperimentEnd), or `error` (a problem document).",
            body = String, content_type = "text/event-stream"),
        (status = 400, description = "Malformed body: not JSON, wrong types, unknown fields (an unknown grid parameter); or a `Last-Event-ID` that is no cell index.",
            body = ProblemDocument, content_type = "application/problem+json"),
        (status = 413, description = "The body is larger than the server's limit.",
            body = ProblemDocument, content_type = "application/problem+json"),
        (status = 415, description = "The body is not `application/json`.",
            body = ProblemDocument, content_type = "application/problem+json"),
        (status = 422, description = "A value breaks a rule: an empty grid or list, a grid value out of its range, a key both fixed and in the grid, a problem or setting that cannot be planned, too many cells, `from_cell` or `to_cell` beyond the cells, `to_cell` before the first cell.",
            body = ProblemDocument, content_type = "application/problem+json", example = json!({
                "type": "/problems/invalid-value",
                "title": "Invalid request value",
                "status": 422,
                "detail": "grid.step_size[1]: params.step_size = 2: must be > 0 and <= 1"
            })),
        (status = 503, description = "The service is shutting down.",
            body = ProblemDocument, content_type = "application/problem+json",
            headers(("Retry-After" = u32, description = "Seconds to wait before retrying."))),
    )
)]
pub async fn run(
    State(state): State<AppState>,
    uri: Uri,
    headers: HeaderMap,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, Problem> {
    if state.is_shutting_down() {
        return Err(ApiError::new(ErrorKind::ShuttingDown, "the service is shutting down").into());
    }
    if !is_json(&headers) {
        let detail = "content-type: expected application/json";
        return Err(ApiError::new(ErrorKind::UnsupportedMediaType, detail).into());
    }
    let body = body.map_err(body_error)?;
    let request = parse_experiment_request(&body)?;
    let requested_start = first_cell(&uri, &headers)?;
    let requested_end = query_index(&uri, "to_cell")?;
    let limits = state.experiment_limits.clone();
    let experiment = tokio::task::spawn_blocking(move || Experiment::new(request, &limits))
        .await
        .map_err(|_| {
            ApiError::new(
                ErrorKind::Internal,
                "experiment validation failed inside the service",
            )
        })??;
    let cells = cell_range(requested_start, requested_end, experiment.total())?;
    let (events, receiver) = mpsc::channel::<Event>(16);
    tokio::spawn(drive(state, Arc::new(experiment), cells, events));
    let stream = futures_util::stream::unfold(receiver, |mut receiver| async move {
        receiver
            .recv()
            .await
            .map(|event| (Ok::<_, Infallible>(event), receiver))
    });
    Ok(Sse::new(stream)
        .keep_alive(KeepAlive::default())
        .into_response())
}

/// The first cell to run: after `Last-Event-ID`, else `from_cell`, else 0.
fn first_cell(uri: &Uri, headers: &HeaderMap) -> Result<usize, ApiError> {
    if let Some(value) = headers.get("last-event-id") {
        let text = value.to_str().unwrap_or("");
        let last: usize = text.trim().parse().map_err(|_| {
            ApiError::new(
                ErrorKind::MalformedBody,
                format!("Last-Event-ID: expected a cell index, got {text:?}"),
            )
        })?;
        return Ok(last.saturating_add(1));
    }
    Ok(query_index(uri, "from_cell")?.unwrap_or(0))
}

/// The cell index given as query parameter `name`, if any.
fn query_index(uri: &Uri, name: &str) -> Result<Option<usize>, ApiError> {
    let query = uri.query().unwrap_or("");
    for pair in query.split('&') {
        if let Some(text) = pair
            .strip_prefix(name)
            .and_then(|rest| rest.strip_prefix('='))
        {
            return text.parse().map(Some).map_err(|_| {
                ApiError::invalid(format!("{name} = {text:?}: expected a cell index"))
            });
        }
    }
    Ok(None)
}

/// The cells a stream runs: `start..end` (`end` the last cell when not given), refusing a
/// range beyond the experiment's `total` cells or ending before it starts.
fn cell_range(start: usize, end: Option<usize>, total: usize) -> Result<Range<usize>, ApiError> {
    if start > total {
        return Err(ApiError::invalid(format!(
            "from_cell = {start}: must be at most {total} (the experiment's cell count)"
        )));
    }
    let end = end.unwrap_or(total);
    if end > total {
        return Err(ApiError::invalid(format!(
            "to_cell = {end}: must be at most {total} (the experiment's cell count)"
        )));
    }
    if end < start {
        return Err(ApiError::invalid(format!(
            "to_cell = {end}: must be at least the first cell run ({start})"
        )));
    }
    Ok(start..end)
}

fn event<T: serde::Serialize>(name: &str, data: &T) -> Event {
    Event::default()
        .event(name)
        .json_data(data)
        .expect("experiment events serialize")
}

/// A cell's answer from its pool job: the report, or why it could not run.
type CellAnswer = Result<CellReport, ApiError>;

/// What a cell's pool job hands back: its answer and the experiment slot it ran in, which
/// the pool drops or passes on only after it counted the worker idle.
type CellReturn = (CellAnswer, OwnedSemaphorePermit);

/// Runs `cells` of `experiment`, sending their events to `events` until done, the client
/// hangs up, or the service shuts down.
async fn drive(
    state: AppState,
    experiment: Arc<Experiment>,
    cells: Range<usize>,
    events: mpsc::Sender<Event>,
) {
    let started = Instant::now();
    let total = experiment.total();
    let Range { start: first, end } = cells;
    let cancel = Arc::new(AtomicBool::new(false));
    let _cancel_on_return = CancelOnDrop(Arc::clone(&cancel));
    if events
        .send(event("experiment", &experiment.start_event(first..end)))
        .await
        .is_err()
    {
        return;
    }
    let progress = |done: usize, streamed: usize| {
        let elapsed = started.elapsed().as_secs_f64() * 1e3;
        let remaining = (streamed > 0).then(|| elapsed / streamed as f64 * (end - done) as f64);
        ProgressReport {
            done,
            total,
            elapsed_ms: elapsed,
            remaining_ms: remaining,
        }
    };
    if events
        .send(event("progress", &progress(first, 0)))
        .await
        .is_err()
    {
        return;
    }
    let mut pending = FuturesOrdered::new();
    let mut reports: Vec<CellReport> = Vec::new();
    let mut next = first;
    let mut last_progress = Instant::now();
    while next < end || !pending.is_empty() {
        if state.is_shutting_down() {
            let error = ApiError::new(ErrorKind::ShuttingDown, "the service is shutting down");
            let _ = events.send(event("error", &error.problem())).await;
            return;
        }
        tokio::select! {
            biased;
            () = events.closed() => return,
            answer = pending.next(), if !pending.is_empty() => {
                let answer: Result<CellAnswer, oneshot::error::RecvError> =
                    answer.expect("a pending cell");
                let report = match answer {
                    Ok(Ok(report)) => report,
                    Ok(Err(error)) => {
                        let _ = events.send(event("error", &error.problem())).await;
                        return;
                    }
                    Err(_) => {
                        tracing::error!("an experiment cell panicked inside the planner");
                        let error = ApiError::new(ErrorKind::Internal, "a cell failed inside the planner; this is a bug, please report it");
                        let _ = events.send(event("error", &error.problem())).await;
                        return;
                    }
                };
                let cell = Event::default().event("cell").id(report.index.to_string()).json_data(&report).expect("cells serialize");
                if events.send(cell).await.is_err() {
                    return;
                }
                reports.push(report);
                let done = first + reports.len();
                if last_progress.elapsed() >= PROGRESS_INTERVAL || done == end {
                    last_progress = Instant::now();
                    if events.send(event("progress", &progress(done, reports.len()))).await.is_err() {
                        return;
                    }
                }
            }
            permit = Arc::clone(&state.experiment_slots).acquire_owned(), if next < end => {
                let permit = permit.expect("the experiment slots are never closed");
                let index = next;
                next += 1;
                let experiment = Arc::clone(&experiment);
                let cancel = Arc::clone(&cancel);
                let metrics_state = state.clone();
                let job = move || {
                    (run_cell_job(&metrics_state, &experiment, index, cancel), permit)
                };
                // The slot is released as the answer is taken from the channel: polling
                // `pending` polls every running cell's channel, not only the first.
                let answer = submit(&state, job)
                    .await
                    .map(|returned| returned.map(|(answer, _slot)| answer));
                pending.push_back(answer);
            }
        }
    }
    for summary in experiment.summaries(&reports) {
        if events.send(event("summary", &summary)).await.is_err() {
            return;
        }
    }
    let end = ExperimentEnd {
        done: end,
        total,
        elapsed_ms: started.elapsed().as_secs_f64() * 1e3,
    };
    let _ = events.send(event("end", &end)).await;
}

/// Runs cell `index` of `experiment` on the calling pool thread, until `cancel` is raised
/// or the cell's deadline, and counts it in the plan metrics.
fn run_cell_job(
    state: &AppState,
    experiment: &Experiment,
    index: usize,
    cancel: Arc<AtomicBool>,
) -> CellAnswer {
    let (job, request) = experiment.cell_job(index)?;
    let termination = Termination::with_timeout(job.timeout).with_cancel_flag(cancel);
    let outcome = run_cell(&job, &termination);
    let report = experiment.report(index, &request, &outcome);
    state
        .metrics
        .record_plan(report.status, report.planning_time_ms / 1e3);
    Ok(report)
}

/// Submits `job` to the pool, waiting while the pool is full of plans.
async fn submit<F>(state: &AppState, job: F) -> oneshot::Receiver<CellReturn>
where
    F: FnOnce() -> CellReturn + Send + 'static,
{
    let job = Arc::new(std::sync::Mutex::new(Some(job)));
    loop {
        let attempt = Arc::clone(&job);
        let submitted = state.pool.try_submit(move || {
            let job = attempt
                .lock()
                .expect("cell job lock")
                .take()
                .expect("a cell runs once");
            job()
        });
        match submitted {
            Ok(receiver) => return receiver,
            Err(_) => tokio::time::sleep(SATURATED_RETRY).await,
        }
    }
}
