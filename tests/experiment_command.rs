//! `panda-planner experiment`, the real binary: the summary table, the cells as CSV and JSON
//! Lines with stable columns, the same cells locally and with `--server`, and refusals.

#[path = "common/process.rs"]
mod process;

use process::ServeProcess;
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_panda-planner");

/// A fresh directory under the target's temporary folder.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn document() -> Value {
    json!({
        "problems": [{"course_pair": "map1-demo"}, {"random_pairs": 2, "map": "map3", "seed": 5}],
        "grid": {"step_size": [0.02, 0.03], "attractive_gain": ["scalar", "gaussian"]},
        "seeds": 2,
        "timeout_ms": 20000,
        "planner": "auto"
    })
}

fn experiment(dir: &Path, document: &Value, args: &[&str]) -> Output {
    let file = dir.join("experiment.json");
    std::fs::write(&file, document.to_string()).unwrap();
    Command::new(BIN)
        .arg("experiment")
        .arg(&file)
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The JSON lines of `path` without the wall-clock time.
fn cells(path: &Path) -> Vec<Value> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|line| {
            let mut cell: Value = serde_json::from_str(line).unwrap();
            cell.as_object_mut().unwrap().remove("planning_time_ms");
            cell
        })
        .collect()
}

#[test]
fn writes_a_summary_table_and_cells_as_csv_with_stable_columns() {
    let dir = scratch("experiment-csv");
    let out = dir.join("cells.csv");
    let run = experiment(
        &dir,
        &document(),
        &["--out", out.to_str().unwrap(), "--threads", "2"],
    );
    assert!(run.status.success(), "{run:?}");
    let table = String::from_utf8(run.stdout).unwrap();
    let lines: Vec<&str> = table.lines().collect();
    assert!(
        lines[0].starts_with("setting  step_size  attractive_gain  cells  reached  reach rate"),
        "{table}"
    );
    assert_eq!(
        lines.len(),
        1 + 4,
        "a header and one row per setting:\n{table}"
    );
    assert!(
        lines[4].starts_with("3        0.03       gaussian         6 "),
        "{table}"
    );
    assert!(
        run.stderr.is_empty(),
        "no progress bar off a terminal: {:?}",
        String::from_utf8_lossy(&run.stderr)
    );

    let mut reader = csv::Reader::from_path(&out).unwrap();
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        header,
        [
            "index",
            "problem",
            "problem_name",
            "setting",
            "seed",
            "step_size",
            "attractive_gain",
            "status",
            "planner",
            "iterations",
            "random_walks",
            "path_length",
            "planning_time_ms",
            "final_error"
        ]
    );
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 3 * 4 * 2);
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row[0], i.to_string());
        row[9].parse::<u64>().unwrap();
        row[11].parse::<f64>().unwrap();
    }
    assert_eq!(&rows[0][2], "map1-demo");
    assert_eq!(&rows[23][2], "map3-random-1");
}

#[test]
fn the_same_document_gives_the_same_cells_locally_and_on_a_server() {
    let dir = scratch("experiment-jsonl");
    let local = dir.join("local.jsonl");
    let run = experiment(&dir, &document(), &["--out", local.to_str().unwrap()]);
    assert!(run.status.success(), "{run:?}");
    let again = dir.join("again.jsonl");
    assert!(
        experiment(
            &dir,
            &document(),
            &["--out", again.to_str().unwrap(), "--threads", "1"]
        )
        .status
        .success()
    );
    assert_eq!(
        cells(&local),
        cells(&again),
        "the same document, the same cells"
    );

    let service = ServeProcess::start(&[]);
    let remote = dir.join("remote.jsonl");
    let url = format!("http://{}", service.addr);
    let run = experiment(
        &dir,
        &document(),
        &["--server", &url, "--out", remote.to_str().unwrap()],
    );
    assert!(run.status.success(), "{run:?}");
    assert_eq!(cells(&remote), cells(&local));
    let first = &cells(&local)[0];
    assert_eq!(first["problem_name"], "map1-demo");
    assert_eq!(
        first["values"],
        json!({"step_size": 0.02, "attractive_gain": "scalar"})
    );
}

#[test]
fn a_bad_document_is_refused_with_exit_status_2_and_the_problem() {
    let dir = scratch("experiment-refused");
    let mut bad = document();
    bad["grid"]["step_size"] = json!([0.02, 3]);
    let run = experiment(&dir, &bad, &[]);
    assert_eq!(run.status.code(), Some(2));
    let problem: Value = serde_json::from_slice(&run.stderr).unwrap();
    assert_eq!(problem["status"], 422);
    assert_eq!(
        problem["detail"],
        "grid.step_size[1]: params.step_size = 3: must be > 0 and <= 1"
    );
    assert!(run.stdout.is_empty());
}
