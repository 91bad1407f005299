//! What `panda-planner experiment` writes: the summary table on stdout and the cells as CSV
//! or JSON Lines (`--out`), for a run and for a merge alike.
//!
//! # Behaviour
//! `.csv` has one row per cell: `index, problem, problem_name, setting, seed`, the grid keys
//! in setting order, then `status, planner, iterations, random_walks, path_length,
//! planning_time_ms, final_error`. `.jsonl` has each cell event with `problem_name` and
//! `document_sha256` added: the SHA-256 of the document as parsed (so layout and key order
//! do not count), by which `merge` knows the shards of one document.
//!
//! # Cost
//! Linear in the cells.

use super::Document;
use panda_planner::api::experiment::{CellReport, Experiment, ExperimentRequest, SettingSummary};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::io::Write;
use std::path::Path;

/// The `.jsonl` field naming the document a cell belongs to.
pub(super) const DOCUMENT_FIELD: &str = "document_sha256";

/// The SHA-256 (hex) of `request` as parsed: the same for every layout of one document.
pub(super) fn document_sha256(request: &ExperimentRequest) -> String {
    let canonical = serde_json::to_vec(request).expect("experiment documents serialize");
    Sha256::digest(canonical)
        .iter()
        .map(|byte| format!("{byte:02x}"))
        .collect()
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
pub(super) fn table(experiment: &Experiment, summaries: &[SettingSummary]) -> String {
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

/// Writes `cells` of `document` to `out`, as its extension says.
pub(super) fn write_cells(
    out: &Path,
    document: &Document,
    cells: &[CellReport],
) -> std::io::Result<()> {
    let experiment = &document.experiment;
    let name = |cell: &CellReport| experiment.problems()[cell.problem].name.clone();
    let extension = out.extension().and_then(|e| e.to_str()).unwrap_or("");
    if extension == "jsonl" {
        let sha256 = document_sha256(&document.request);
        let mut file = std::io::BufWriter::new(std::fs::File::create(out)?);
        for cell in cells {
            let mut line = serde_json::to_value(cell).expect("cells serialize");
            line["problem_name"] = name(cell).into();
            line[DOCUMENT_FIELD] = sha256.clone().into();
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
