//! `panda-planner experiment merge --document DOC --out OUT SHARD.jsonl...`: the cells of an
//! experiment's shards (`--shard i/N --out x.jsonl`) joined into the whole experiment, with
//! its summary table.
//!
//! # Behaviour
//! Every line must be a cell of `DOC`: its `document_sha256` is compared with the
//! document's, so a shard of another document (or another version of it) is refused, naming
//! the file and line. A cell in several files must agree everywhere but its wall-clock
//! `planning_time_ms` (the first is kept); cells that disagree, cells beyond the document,
//! and cells no file holds are refused, naming them. Nothing is written unless every cell is
//! there exactly once.
//!
//! # Cost
//! Linear in the lines; all cells are held in memory.

use super::output::{DOCUMENT_FIELD, document_sha256, table, write_cells};
use super::{Document, Failure};
use clap::Args;
use panda_planner::api::experiment::CellReport;
use panda_planner::api::experiment::expand::DEFAULT_MAX_CELLS;
use serde_json::Value;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub(super) struct MergeArgs {
    /// The experiment document the shards ran.
    #[arg(long)]
    document: PathBuf,
    /// Write every cell here: `.csv` or `.jsonl`.
    #[arg(long)]
    out: PathBuf,
    /// The shards' `.jsonl` outputs, in any order.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Most cells the document may have.
    #[arg(long, default_value_t = DEFAULT_MAX_CELLS)]
    max_cells: usize,
}

/// A cell and where it was read (`file:line`).
struct Found {
    cell: CellReport,
    at: String,
}

pub(super) fn merge(args: &MergeArgs) -> Result<(), Failure> {
    let document = Document::read(&args.document, args.max_cells)?;
    let sha256 = document_sha256(&document.request);
    let total = document.experiment.total();
    let mut found: Vec<Option<Found>> = std::iter::repeat_with(|| None).take(total).collect();
    for file in &args.shards {
        let text = std::fs::read_to_string(file)
            .map_err(|e| Failure::Other(format!("cannot read {}: {e}", file.display())))?;
        for (number, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let at = format!("{}:{}", file.display(), number + 1);
            let cell = read_cell(line, &sha256, &at, &args.document.display().to_string())?;
            let index = cell.index;
            let Some(slot) = found.get_mut(index) else {
                return Err(Failure::Other(format!(
                    "{at}: cell {index} is beyond the document's {total} cells"
                )));
            };
            match slot {
                None => *slot = Some(Found { cell, at }),
                Some(earlier) if same_result(&earlier.cell, &cell) => {}
                Some(earlier) => {
                    return Err(Failure::Other(format!(
                        "cell {index}: {} and {at} disagree (the same cell must give the same \
                         result)",
                        earlier.at
                    )));
                }
            }
        }
    }
    let missing: Vec<usize> = (0..total).filter(|&i| found[i].is_none()).collect();
    if !missing.is_empty() {
        return Err(Failure::Other(format!(
            "{} of {total} cells missing: {} (run the shards that hold them)",
            missing.len(),
            index_runs(&missing)
        )));
    }
    let cells: Vec<CellReport> = found
        .into_iter()
        .map(|f| f.expect("no cell is missing").cell)
        .collect();
    print!(
        "{}",
        table(&document.experiment, &document.experiment.summaries(&cells))
    );
    write_cells(&args.out, &document, &cells)
        .map_err(|e| Failure::Other(format!("cannot write {}: {e}", args.out.display())))
}

/// The cell on one line of a shard, refused unless it belongs to the document `sha256`.
fn read_cell(line: &str, sha256: &str, at: &str, document: &str) -> Result<CellReport, Failure> {
    let value: Value = serde_json::from_str(line)
        .map_err(|e| Failure::Other(format!("{at}: not a JSON line: {e}")))?;
    match value.get(DOCUMENT_FIELD).and_then(Value::as_str) {
        None => {
            return Err(Failure::Other(format!(
                "{at}: no {DOCUMENT_FIELD}: merge reads the .jsonl output of `panda-planner \
                 experiment --out`"
            )));
        }
        Some(theirs) if theirs != sha256 => {
            return Err(Failure::Other(format!(
                "{at}: a cell of another document ({DOCUMENT_FIELD} {theirs}; {document} has \
                 {sha256})"
            )));
        }
        Some(_) => {}
    }
    serde_json::from_value(value).map_err(|e| Failure::Other(format!("{at}: not a cell: {e}")))
}

/// Equal but for the wall-clock planning time.
fn same_result(a: &CellReport, b: &CellReport) -> bool {
    let untimed = |cell: &CellReport| CellReport {
        planning_time_ms: 0.0,
        ..cell.clone()
    };
    untimed(a) == untimed(b)
}

/// Ascending indices as runs: `0-3, 7, 9-10`.
fn index_runs(indices: &[usize]) -> String {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for &index in indices {
        match runs.last_mut() {
            Some((_, last)) if *last + 1 == index => *last = index,
            _ => runs.push((index, index)),
        }
    }
    runs.iter()
        .map(|&(first, last)| {
            if first == last {
                first.to_string()
            } else {
                format!("{first}-{last}")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests {
    use super::index_runs;

    #[test]
    fn missing_cells_are_named_as_runs() {
        assert_eq!(index_runs(&[0, 1, 2, 3, 7, 9, 10]), "0-3, 7, 9-10");
        assert_eq!(index_runs(&[5]), "5");
    }
}
