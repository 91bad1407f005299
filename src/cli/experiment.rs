//! `panda-planner experiment FILE.json`: an experiment document run on the local cores, or
//! streamed from a service with `--server URL`, with a progress bar on a terminal, the
//! summary table on stdout, and the cells as CSV or JSON Lines (`--out`).
//!
//! # Behaviour
//! The document is validated locally first (the same code as the service's), so a bad
//! document is refused without running anything, exit status 2 with the problem document on
//! stderr. Locally, cells run on one thread per core and are written in index order; with
//! `--server`, the service's `cell` events are collected and the summaries computed here over
//! every cell. `--out` writes `.csv` (one row per cell: `index, problem, problem_name,
//! setting, seed`, the grid keys in setting order, then `status, planner, iterations,
//! random_walks, path_length, planning_time_ms, final_error`) or `.jsonl` (each cell event
//! with `problem_name` added). The progress bar is drawn only when stderr is a terminal.
//!
//! # Cost
//! The cells' plans; everything else is linear in the cells.

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use panda_planner::api::experiment::{
    CellReport, Experiment, ExperimentLimits, SettingSummary, parse_experiment_request,
};
use panda_planner::api::{ApiError, RequestLimits};
use panda_planner::core::experiment::run_cell;
use panda_planner::core::planner::Termination;
use panda_planner::robot_meshes::local_arm_meshes;
use serde_json::Value;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

#[derive(Debug, Args)]
pub struct ExperimentArgs {
    /// The experiment document (JSON, as `POST /v1/experiments` takes it).
    file: PathBuf,
    /// Run on this service (`http://host:port`) instead of the local cores.
    #[arg(long)]
    server: Option<String>,
    /// Write every cell here: `.csv` or `.jsonl` (JSON Lines).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Local planning threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// Most cells the document may have.
    #[arg(long, default_value_t = panda_planner::api::experiment::expand::DEFAULT_MAX_CELLS)]
    max_cells: usize,
}

pub fn run(args: ExperimentArgs) -> ExitCode {
    match experiment(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Refused(error)) => {
            let problem =
                serde_json::to_string_pretty(&error.problem()).expect("problems serialize");
            eprintln!("{problem}");
            ExitCode::from(2)
        }
        Err(Failure::Other(message)) => {
            eprintln!("panda-planner experiment: {message}");
            ExitCode::FAILURE
        }
    }
}

enum Failure {
    /// The document was refused (exit 2).
    Refused(ApiError),
    /// Reading, writing or talking to the server failed (exit 1).
    Other(String),
}

impl From<ApiError> for Failure {
    fn from(error: ApiError) -> Self {
        Failure::Refused(error)
    }
}

fn experiment(args: &ExperimentArgs) -> Result<(), Failure> {
    let body = std::fs::read(&args.file)
        .map_err(|e| Failure::Other(format!("cannot read {}: {e}", args.file.display())))?;
    let limits = ExperimentLimits {
        max_cells: args.max_cells,
        plan: RequestLimits {
            arm_meshes: local_arm_meshes(),
            ..RequestLimits::default()
        },
    };
    let experiment = Experiment::new(parse_experiment_request(&body)?, &limits)?;
    let bar = progress_bar(experiment.total() as u64);
    let cells = match &args.server {
        None => run_locally(&experiment, args.threads, &bar)?,
        Some(server) => run_on_server(server, &body, &bar)?,
    };
    bar.finish_and_clear();
    let summaries = experiment.summaries(&cells);
    print!("{}", table(&experiment, &summaries));
    if let Some(out) = &args.out {
        write_cells(out, &experiment, &cells)
            .map_err(|e| Failure::Other(format!("cannot write {}: {e}", out.display())))?;
    }
    Ok(())
}

/// Cells done, rate and ETA on stderr, only when it is a terminal.
fn progress_bar(total: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
    }
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} cells  {per_sec}  ETA {eta}")
            .expect("the progress template parses"),
    );
    bar
}

/// Every cell on `threads` threads (one per core by default), in index order.
fn run_locally(
    experiment: &Experiment,
    threads: Option<usize>,
    bar: &ProgressBar,
) -> Result<Vec<CellReport>, Failure> {
    let total = experiment.total();
    let threads = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
        .clamp(1, total.max(1));
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<CellReport, ApiError>>>> = Mutex::new(vec![None; total]);
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    if index >= total {
                        return;
                    }
                    let result = experiment.cell_job(index).map(|(job, request)| {
                        let outcome = run_cell(&job, &Termination::with_timeout(job.timeout));
                        experiment.report(index, &request, &outcome)
                    });
                    results.lock().expect("results lock")[index] = Some(result);
                    bar.inc(1);
                }
            });
        }
    });
    let results = results.into_inner().expect("results lock");
    results
        .into_iter()
        .map(|r| r.expect("every cell ran").map_err(Failure::Refused))
        .collect()
}

/// Posts the document to `server` and collects its `cell` events.
fn run_on_server(server: &str, body: &[u8], bar: &ProgressBar) -> Result<Vec<CellReport>, Failure> {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .map_err(|e| Failure::Other(format!("cannot start the async runtime: {e}")))?;
    runtime.block_on(async {
        let url = format!("{}/v1/experiments", server.trim_end_matches('/'));
        let other = |e: reqwest::Error| Failure::Other(format!("{url}: {e}"));
        let mut response = reqwest::Client::new()
            .post(&url)
            .header("content-type", "application/json")
            .body(body.to_vec())
            .send()
            .await
            .map_err(other)?;
        if !response.status().is_success() {
            let status = response.status();
            let text = response.text().await.unwrap_or_default();
            return Err(Failure::Other(format!("{url} answered {status}: {text}")));
        }
        let mut buffer = String::new();
        let mut cells = Vec::new();
        while let Some(chunk) = response.chunk().await.map_err(other)? {
            buffer.push_str(&String::from_utf8_lossy(&chunk));
            while let Some(end) = buffer.find("\n\n") {
                let block: String = buffer.drain(..end + 2).collect();
                let (name, data) = sse_event(&block);
                match name.as_deref() {
                    Some("cell") => {
                        let cell: CellReport = serde_json::from_str(&data)
                            .map_err(|e| Failure::Other(format!("a cell event: {e}")))?;
                        cells.push(cell);
                        bar.inc(1);
                    }
                    Some("error") => {
                        return Err(Failure::Other(format!(
                            "the service stopped the experiment: {data}"
                        )));
                    }
                    Some("end") => return Ok(cells),
                    _ => {}
                }
            }
        }
        Err(Failure::Other(format!(
            "{url}: the stream ended before its end event"
        )))
    })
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

/// A grid value as a table or CSV cell: strings bare, everything else as JSON.
fn plain(value: &Value) -> String {
    match value {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

fn optional(value: Option<f64>, decimals: usize) -> String {
    value.map_or("-".to_string(), |v| format!("{v:.decimals$}"))
}

/// The summary table: one row per setting.
fn table(experiment: &Experiment, summaries: &[SettingSummary]) -> String {
    let keys = experiment.grid_keys();
    let mut header: Vec<String> = vec!["setting".into()];
    header.extend(keys.iter().map(|k| k.to_string()));
    header.extend(
        [
            "cells",
            "reached",
            "reach rate",
            "95% interval",
            "median ms",
            "p95 ms",
            "median length",
            "median iterations",
        ]
        .map(String::from),
    );
    let mut rows = vec![header];
    for s in summaries {
        let mut row = vec![s.setting.to_string()];
        row.extend(keys.iter().map(|k| plain(&s.values[*k])));
        row.push(s.cells.to_string());
        row.push(s.reached.to_string());
        row.push(optional(s.reach_rate, 3));
        row.push(
            s.reach_interval
                .map_or("-".into(), |(l, h)| format!("[{l:.3}, {h:.3}]")),
        );
        row.push(optional(s.median_time_ms, 1));
        row.push(optional(s.p95_time_ms, 1));
        row.push(optional(s.median_path_length, 3));
        row.push(optional(s.median_iterations, 0));
        rows.push(row);
    }
    let widths: Vec<usize> = (0..rows[0].len())
        .map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for row in rows {
        let cells: Vec<String> = row
            .iter()
            .zip(&widths)
            .map(|(cell, w)| format!("{cell:<w$}"))
            .collect();
        out.push_str(cells.join("  ").trim_end());
        out.push('\n');
    }
    out
}

/// The CSV columns after the grid keys.
const MEASURES: [&str; 7] = [
    "status",
    "planner",
    "iterations",
    "random_walks",
    "path_length",
    "planning_time_ms",
    "final_error",
];

fn write_cells(out: &Path, experiment: &Experiment, cells: &[CellReport]) -> std::io::Result<()> {
    let name = |cell: &CellReport| experiment.problems()[cell.problem].name.clone();
    let extension = out.extension().and_then(|e| e.to_str()).unwrap_or("");
    if extension == "jsonl" {
        let mut file = std::io::BufWriter::new(std::fs::File::create(out)?);
        for cell in cells {
            let mut line = serde_json::to_value(cell).expect("cells serialize");
            line["problem_name"] = name(cell).into();
            writeln!(file, "{line}")?;
        }
        return file.flush();
    }
    if extension != "csv" {
        return Err(std::io::Error::other("--out must end in .csv or .jsonl"));
    }
    let keys = experiment.grid_keys();
    let mut writer = csv::Writer::from_path(out)?;
    let mut header = vec!["index", "problem", "problem_name", "setting", "seed"];
    header.extend(keys.iter().copied());
    header.extend(MEASURES);
    writer.write_record(&header)?;
    for cell in cells {
        let mut record = vec![
            cell.index.to_string(),
            cell.problem.to_string(),
            name(cell),
            cell.setting.to_string(),
            cell.seed.to_string(),
        ];
        record.extend(keys.iter().map(|k| plain(&cell.values[*k])));
        record.extend([
            cell.status.as_str().to_string(),
            cell.planner.clone(),
            cell.iterations.to_string(),
            cell.random_walks.to_string(),
            cell.path_length.to_string(),
            cell.planning_time_ms.to_string(),
            cell.final_error.to_string(),
        ]);
        writer.write_record(&record)?;
    }
    writer.flush()
}
