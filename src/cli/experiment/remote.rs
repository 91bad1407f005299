//! The cells of a range run on a service (`--server URL`), which may be several replicas
//! behind one address (a Kubernetes Service, haproxy): the range is cut into cell ranges,
//! each posted as its own `POST /v1/experiments?from_cell=A&to_cell=B` stream, at most
//! `concurrency` at once.
//!
//! # Behaviour
//! A range is cut into up to four streams per place of `concurrency` (shorter streams even
//! out cells of unequal cost over the replicas). A stream answered 503 (a replica draining,
//! a balancer without a ready replica) is posted again after its `Retry-After` (1 s when
//! absent, at most 60 s); one whose connection fails, goes silent for 60 s, or that ends
//! early or with a 503 `error` event continues from its first cell not yet received. After
//! `retries` attempts in a row without a new cell the run fails, naming that cell; any other
//! answer fails it at once. Cells are deterministic, so the reports, sorted by index, are
//! those of a local run.
//!
//! # Cost
//! One validation of the document on the service per stream; the cells' plans there.

use super::Failure;
use futures_util::StreamExt;
use indicatif::ProgressBar;
use panda_planner::api::experiment::{CellReport, Shard};
use reqwest::StatusCode;
use reqwest::header::{HeaderMap, RETRY_AFTER};
use serde_json::Value;
use std::ops::Range;
use std::time::Duration;

/// Streams per place of `--concurrency`.
const STREAMS_PER_PLACE: usize = 4;
/// The wait before a retry when the service gives no `Retry-After`.
const DEFAULT_RETRY_WAIT: Duration = Duration::from_secs(1);
/// The longest `Retry-After` honoured.
const MAX_RETRY_WAIT: Duration = Duration::from_secs(60);
/// Silence after which a stream counts as lost (the service sends a keep-alive every 15 s).
const READ_TIMEOUT: Duration = Duration::from_secs(60);
const CONNECT_TIMEOUT: Duration = Duration::from_secs(10);

/// Where and how to run cell ranges.
pub(super) struct Streams<'a> {
    /// The service's base URL.
    pub server: &'a str,
    /// The experiment document as read.
    pub body: &'a [u8],
    /// Most streams at once (at least 1).
    pub concurrency: usize,
    /// Attempts in a row without a new cell before a range fails.
    pub retries: u32,
}

/// Why one stream stopped before its `end` event.
enum Interruption {
    /// A 503, or an `error` event with status 503: post again after `wait`.
    Unavailable { wait: Duration, reason: String },
    /// The connection failed or the stream ended early: post again.
    Lost(String),
    /// Any other answer: no retry helps.
    Fatal(String),
}

impl Streams<'_> {
    /// Runs `cells` on the service and answers their reports in index order.
    pub(super) fn run(
        &self,
        cells: Range<usize>,
        bar: &ProgressBar,
    ) -> Result<Vec<CellReport>, Failure> {
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
            .map_err(|e| Failure::Other(format!("cannot start the async runtime: {e}")))?;
        runtime.block_on(async {
            panda_planner_client::trust::install_ring_provider();
            let client = reqwest::Client::builder()
                .connect_timeout(CONNECT_TIMEOUT)
                .read_timeout(READ_TIMEOUT)
                .build()
                .map_err(|e| Failure::Other(format!("cannot build the HTTP client: {e}")))?;
            let url = format!("{}/v1/experiments", self.server.trim_end_matches('/'));
            let ranges = stream_ranges(cells, self.concurrency * STREAMS_PER_PLACE);
            let mut streams = futures_util::stream::iter(
                ranges
                    .into_iter()
                    .map(|range| self.run_range(&client, &url, range, bar)),
            )
            .buffer_unordered(self.concurrency);
            let mut reports = Vec::new();
            while let Some(range_reports) = streams.next().await {
                reports.extend(range_reports?);
            }
            reports.sort_by_key(|cell| cell.index);
            Ok(reports)
        })
    }

    /// One cell range, posted again (from its first missing cell) while retries allow.
    async fn run_range(
        &self,
        client: &reqwest::Client,
        url: &str,
        cells: Range<usize>,
        bar: &ProgressBar,
    ) -> Result<Vec<CellReport>, Failure> {
        let mut reports = Vec::with_capacity(cells.len());
        let mut failed_attempts = 0;
        loop {
            let next = cells.start + reports.len();
            let received = reports.len();
            let outcome = self
                .stream(client, url, next..cells.end, &mut reports, bar)
                .await;
            let (wait, reason) = match outcome {
                Ok(()) => return Ok(reports),
                Err(Interruption::Fatal(reason)) => {
                    return Err(Failure::Other(format!(
                        "cell {next} (of cells {}..{}): {reason}",
                        cells.start, cells.end
                    )));
                }
                Err(Interruption::Unavailable { wait, reason }) => (wait, reason),
                Err(Interruption::Lost(reason)) => (DEFAULT_RETRY_WAIT, reason),
            };
            if reports.len() > received {
                failed_attempts = 0;
            }
            failed_attempts += 1;
            if failed_attempts > self.retries {
                let missing = cells.start + reports.len();
                return Err(Failure::Other(format!(
                    "cell {missing} (of cells {}..{}): {reason}; gave up after {failed_attempts} \
                     attempts in a row (--retries {})",
                    cells.start, cells.end, self.retries
                )));
            }
            bar.suspend(|| {
                eprintln!(
                    "panda-planner experiment: cells {missing}..{}: {reason}; trying again in \
                     {wait:?}",
                    cells.end,
                    missing = cells.start + reports.len()
                );
            });
            tokio::time::sleep(wait).await;
        }
    }

    /// Posts one stream of `cells`, appending its cell reports to `reports`.
    async fn stream(
        &self,
        client: &reqwest::Client,
        url: &str,
        cells: Range<usize>,
        reports: &mut Vec<CellReport>,
        bar: &ProgressBar,
    ) -> Result<(), Interruption> {
        let lost = |e: reqwest::Error| Interruption::Lost(format!("{url}: {e}"));
        let mut response = client
            .post(format!(
                "{url}?from_cell={}&to_cell={}",
                cells.start, cells.end
            ))
            .header("content-type", "application/json")
            .body(self.body.to_vec())
            .send()
            .await
            .map_err(lost)?;
        let status = response.status();
        if status == StatusCode::SERVICE_UNAVAILABLE {
            let wait = retry_after(response.headers());
            let text = response.text().await.unwrap_or_default();
            let reason = format!("{url} answered {status}: {}", text.trim());
            return Err(Interruption::Unavailable { wait, reason });
        }
        if !status.is_success() {
            let text = response.text().await.unwrap_or_default();
            let reason = format!("{url} answered {status}: {}", text.trim());
            return Err(Interruption::Fatal(reason));
        }
        let mut expected = cells.start;
        let mut buffer: Vec<u8> = Vec::new();
        while let Some(chunk) = response.chunk().await.map_err(lost)? {
            buffer.extend_from_slice(&chunk);
            while let Some(end) = buffer.windows(2).position(|pair| pair == b"\n\n") {
                let block: Vec<u8> = buffer.drain(..end + 2).collect();
                let (name, data) = sse_event(&String::from_utf8_lossy(&block));
                match name.as_deref() {
                    Some("cell") => {
                        let cell: CellReport = serde_json::from_str(&data).map_err(|e| {
                            Interruption::Fatal(format!("a cell event that is no cell: {e}"))
                        })?;
                        if cell.index != expected {
                            return Err(Interruption::Fatal(format!(
                                "the service sent cell {} where cell {expected} was due",
                                cell.index
                            )));
                        }
                        expected += 1;
                        reports.push(cell);
                        bar.inc(1);
                    }
                    Some("error") => return Err(stopped(&data)),
                    Some("end") if expected == cells.end => return Ok(()),
                    Some("end") => {
                        return Err(Interruption::Fatal(format!(
                            "the stream ended at cell {expected}, before cell {}",
                            cells.end
                        )));
                    }
                    _ => {}
                }
            }
        }
        Err(Interruption::Lost(format!(
            "{url}: the stream ended before its end event"
        )))
    }
}

/// `cells` cut into at most `parts` contiguous, non-empty ranges of near-equal length.
fn stream_ranges(cells: Range<usize>, parts: usize) -> Vec<Range<usize>> {
    let count = parts.clamp(1, cells.len().max(1));
    (0..count)
        .map(|index| {
            let part = Shard { index, count }.cells(cells.len());
            cells.start + part.start..cells.start + part.end
        })
        .filter(|range| !range.is_empty())
        .collect()
}

/// The wait a 503 asks for: its `Retry-After` in seconds, bounded, else the default.
fn retry_after(headers: &HeaderMap) -> Duration {
    headers
        .get(RETRY_AFTER)
        .and_then(|value| value.to_str().ok())
        .and_then(|text| text.trim().parse::<u64>().ok())
        .map_or(DEFAULT_RETRY_WAIT, |seconds| {
            Duration::from_secs(seconds).min(MAX_RETRY_WAIT)
        })
}

/// An `error` event's problem: a 503 (the replica is shutting down) is worth a retry.
fn stopped(data: &str) -> Interruption {
    let problem: Value = serde_json::from_str(data).unwrap_or(Value::Null);
    let reason = format!("the service stopped the stream: {data}");
    if problem["status"] == 503 {
        Interruption::Unavailable {
            wait: DEFAULT_RETRY_WAIT,
            reason,
        }
    } else {
        Interruption::Fatal(reason)
    }
}

/// The `event:` name and `data:` of one SSE block.
fn sse_event(block: &str) -> (Option<String>, String) {
    let mut name = None;
    let mut data = String::new();
    for line in block.lines() {
        if let Some(v) = line.strip_prefix("event:") {
            name = Some(v.trim_start().to_string());
        } else if let Some(v) = line.strip_prefix("data:") {
            data.push_str(v.strip_prefix(' ').unwrap_or(v));
        }
    }
    (name, data)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_is_cut_into_contiguous_streams_covering_it_once() {
        assert_eq!(
            stream_ranges(10..20, 4),
            vec![10..12, 12..15, 15..17, 17..20]
        );
        assert_eq!(stream_ranges(3..5, 16), vec![3..4, 4..5]);
        assert_eq!(stream_ranges(7..7, 16), Vec::<Range<usize>>::new());
    }

    #[test]
    fn retry_after_is_honoured_within_bounds() {
        let mut headers = HeaderMap::new();
        assert_eq!(retry_after(&headers), DEFAULT_RETRY_WAIT);
        headers.insert(RETRY_AFTER, "3".parse().unwrap());
        assert_eq!(retry_after(&headers), Duration::from_secs(3));
        headers.insert(RETRY_AFTER, "86400".parse().unwrap());
        assert_eq!(retry_after(&headers), MAX_RETRY_WAIT);
        headers.insert(
            RETRY_AFTER,
            "Fri, 18 Dec 2026 23:00:00 GMT".parse().unwrap(),
        );
        assert_eq!(retry_after(&headers), DEFAULT_RETRY_WAIT);
    }
}
