//! `panda-planner experiment`, the real binary: the summary table, the cells as CSV and JSON
//! Lines with stable columns, the same cells locally, with `--server` (retrying 503s) and as
//! merged shards, and refusals of bad documents, flags and merges.

use crate::common::process::ServeProcess;
use serde_json::{Value, json};
use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::{Arc, Mutex};
use std::time::Instant;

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

/// `panda-planner experiment merge --document DOCUMENT --out OUT SHARDS...`.
fn merge(document: &Path, out: &Path, shards: &[&Path]) -> Output {
    Command::new(BIN)
        .args(["experiment", "merge", "--document"])
        .arg(document)
        .arg("--out")
        .arg(out)
        .args(shards)
        .output()
        .expect("the binary runs")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn the_shards_of_a_document_merge_into_the_cells_of_a_whole_run() {
    let dir = scratch("experiment-shards");
    let whole = dir.join("whole.jsonl");
    let run = experiment(&dir, &document(), &["--out", whole.to_str().unwrap()]);
    assert!(run.status.success(), "{run:?}");
    let shards: Vec<PathBuf> = (0..3)
        .map(|i| dir.join(format!("shard-{i}.jsonl")))
        .collect();
    for (i, shard) in shards.iter().enumerate() {
        let spec = format!("{i}/3");
        let run = experiment(
            &dir,
            &document(),
            &["--shard", &spec, "--out", shard.to_str().unwrap()],
        );
        assert!(run.status.success(), "{run:?}");
        let indices: Vec<Value> = cells(shard).iter().map(|c| c["index"].clone()).collect();
        let expected: Vec<Value> = (i * 8..(i + 1) * 8).map(Value::from).collect();
        assert_eq!(
            indices, expected,
            "shard {spec} is the {i}th third of the 24 cells"
        );
    }
    let doc = dir.join("experiment.json");
    let merged = dir.join("merged.jsonl");
    // In any order, and overlapping a whole run (equal but for the planning times).
    let run = merge(&doc, &merged, &[&shards[2], &shards[0], &whole, &shards[1]]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert_eq!(cells(&merged), cells(&whole));
    let table = String::from_utf8(run.stdout).unwrap();
    assert_eq!(table.lines().count(), 1 + 4, "{table}");
    assert!(
        table
            .lines()
            .nth(4)
            .unwrap()
            .starts_with("3        0.03       gaussian         6 ")
    );
    let merged_csv = dir.join("merged.csv");
    let run = merge(&doc, &merged_csv, &[&whole]);
    assert!(run.status.success(), "{}", stderr(&run));
    assert_eq!(
        csv::Reader::from_path(&merged_csv)
            .unwrap()
            .records()
            .count(),
        24
    );

    // A shard missing: its cells are named.
    let run = merge(&doc, &merged, &[&shards[0], &shards[2]]);
    assert_eq!(run.status.code(), Some(1));
    assert_eq!(
        stderr(&run),
        "panda-planner experiment: 8 of 24 cells missing: 8-15 (run the shards that hold them)\n"
    );

    // The same cell twice with different results.
    let altered = dir.join("altered.jsonl");
    let mut lines: Vec<Value> = std::fs::read_to_string(&shards[1])
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    lines[2]["iterations"] = json!(lines[2]["iterations"].as_u64().unwrap() + 1);
    let text: Vec<String> = lines.iter().map(Value::to_string).collect();
    std::fs::write(&altered, text.join("\n") + "\n").unwrap();
    let run = merge(&doc, &merged, &[&shards[1], &altered]);
    assert_eq!(run.status.code(), Some(1));
    assert_eq!(
        stderr(&run),
        format!(
            "panda-planner experiment: cell 10: {}:3 and {}:3 disagree (the same cell must give the same result)\n",
            shards[1].display(),
            altered.display()
        )
    );

    // Shards of another document (here: another deadline).
    let mut other = document();
    other["timeout_ms"] = json!(19000);
    let other_doc = dir.join("other.json");
    std::fs::write(&other_doc, other.to_string()).unwrap();
    let run = merge(&other_doc, &merged, &[&shards[0]]);
    assert_eq!(run.status.code(), Some(1));
    let message = stderr(&run);
    assert!(
        message.starts_with(&format!(
            "panda-planner experiment: {}:1: a cell of another document (document_sha256 ",
            shards[0].display()
        )),
        "{message}"
    );
    assert!(
        message.contains(&format!("; {} has ", other_doc.display())),
        "{message}"
    );

    // Not a shard's output.
    let run = merge(&doc, &merged, &[&merged_csv]);
    assert_eq!(run.status.code(), Some(1));
    assert!(
        stderr(&run).contains("merged.csv:1: not a JSON line"),
        "{}",
        stderr(&run)
    );
}

#[test]
fn a_document_laid_out_differently_is_the_same_document_to_merge() {
    let dir = scratch("experiment-layout");
    let shard = dir.join("shard.jsonl");
    let run = experiment(
        &dir,
        &document(),
        &["--shard", "5/6", "--out", shard.to_str().unwrap()],
    );
    assert!(run.status.success(), "{run:?}");
    let pretty = dir.join("pretty.json");
    std::fs::write(&pretty, serde_json::to_string_pretty(&document()).unwrap()).unwrap();
    let run = merge(&pretty, &dir.join("m.jsonl"), &[&shard]);
    // Same document: only the other shards' cells are missing.
    assert_eq!(
        stderr(&run),
        "panda-planner experiment: 20 of 24 cells missing: 0-19 (run the shards that hold them)\n"
    );
}

#[test]
fn bad_shard_and_stream_flags_are_refused_naming_the_flag_and_the_rule() {
    let dir = scratch("experiment-bad-flags");
    for (args, message) in [
        (
            ["--shard", "3/3"],
            "invalid value '3/3' for '--shard <I/N>': i = 3: must be less than N = 3 (shards are numbered 0 to N - 1)",
        ),
        (
            ["--shard", "1"],
            "invalid value '1' for '--shard <I/N>': expected i/N (shard i of N, e.g. 0/4), got \"1\"",
        ),
        (
            ["--shard", "0/0"],
            "invalid value '0/0' for '--shard <I/N>': N = 0: must be between 1 and 10000",
        ),
        (
            ["--concurrency", "0"],
            "invalid value '0' for '--concurrency <CONCURRENCY>': 0 is not in 1..=256",
        ),
    ] {
        let run = experiment(&dir, &document(), &args);
        assert_eq!(run.status.code(), Some(2), "{args:?}");
        assert!(stderr(&run).contains(message), "{args:?}: {}", stderr(&run));
        assert!(run.stdout.is_empty());
    }
}

/// A loopback front that answers the first `refusals` connections `503` with
/// `Retry-After: 1` (as a draining replica or a balancer without a ready replica does) and
/// passes later ones to `upstream`; it records when each refusal was sent.
struct UnavailableFront {
    addr: String,
    refused_at: Arc<Mutex<Vec<Instant>>>,
}

impl UnavailableFront {
    fn start(refusals: usize, upstream: Option<String>) -> UnavailableFront {
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = listener.local_addr().unwrap().to_string();
        let refused_at = Arc::new(Mutex::new(Vec::new()));
        let log = Arc::clone(&refused_at);
        std::thread::spawn(move || {
            for (n, client) in listener.incoming().enumerate() {
                let client = client.unwrap();
                match &upstream {
                    Some(upstream) if n >= refusals => pass(client, upstream),
                    _ => {
                        refuse(client);
                        log.lock().unwrap().push(Instant::now());
                    }
                }
            }
        });
        UnavailableFront { addr, refused_at }
    }
}

/// Reads one request whole (so that closing does not reset it) and answers 503.
fn refuse(mut client: TcpStream) {
    let mut request = Vec::new();
    let mut buffer = [0u8; 4096];
    loop {
        let n = client.read(&mut buffer).unwrap();
        request.extend_from_slice(&buffer[..n]);
        let text = String::from_utf8_lossy(&request).to_string();
        if let Some(head_end) = text.find("\r\n\r\n") {
            let length: usize = text[..head_end]
                .lines()
                .find_map(|l| {
                    l.to_ascii_lowercase()
                        .strip_prefix("content-length:")
                        .map(|v| v.trim().parse().unwrap())
                })
                .unwrap_or(0);
            if request.len() >= head_end + 4 + length || n == 0 {
                break;
            }
        }
        if n == 0 {
            break;
        }
    }
    let body = r#"{"type":"/problems/shutting-down","title":"Service unavailable","status":503,"detail":"the service is shutting down"}"#;
    let answer = format!(
        "HTTP/1.1 503 Service Unavailable\r\ncontent-type: application/problem+json\r\nretry-after: 1\r\nconnection: close\r\ncontent-length: {}\r\n\r\n{body}",
        body.len()
    );
    client.write_all(answer.as_bytes()).unwrap();
}

/// Copies bytes both ways between `client` and a new connection to `upstream`.
fn pass(client: TcpStream, upstream: &str) {
    let server = TcpStream::connect(upstream).unwrap();
    let (mut client_read, mut server_write) =
        (client.try_clone().unwrap(), server.try_clone().unwrap());
    std::thread::spawn(move || {
        let _ = std::io::copy(&mut client_read, &mut server_write);
        let _ = server_write.shutdown(std::net::Shutdown::Write);
    });
    let (mut server_read, mut client_write) = (server, client);
    std::thread::spawn(move || {
        let _ = std::io::copy(&mut server_read, &mut client_write);
        let _ = client_write.shutdown(std::net::Shutdown::Write);
    });
}

#[test]
fn streams_answered_503_are_posted_again_after_retry_after() {
    let dir = scratch("experiment-retry");
    let local = dir.join("local.jsonl");
    assert!(
        experiment(&dir, &document(), &["--out", local.to_str().unwrap()])
            .status
            .success()
    );
    let service = ServeProcess::start(&[]);
    let front = UnavailableFront::start(2, Some(service.addr.to_string()));
    let remote = dir.join("remote.jsonl");
    let url = format!("http://{}", front.addr);
    let run = experiment(
        &dir,
        &document(),
        &[
            "--server",
            &url,
            "--concurrency",
            "1",
            "--out",
            remote.to_str().unwrap(),
        ],
    );
    assert!(run.status.success(), "{}", stderr(&run));
    assert_eq!(cells(&remote), cells(&local));
    let notes = stderr(&run);
    assert_eq!(notes.matches("trying again in 1s").count(), 2, "{notes}");
    assert!(
        notes.starts_with("panda-planner experiment: cells 0..6: "),
        "{notes}"
    );
    let refused = front.refused_at.lock().unwrap().clone();
    assert_eq!(refused.len(), 2);
    assert!(
        refused[1] - refused[0] >= std::time::Duration::from_secs(1),
        "the second attempt waited for Retry-After"
    );
}

#[test]
fn a_service_that_stays_unavailable_fails_the_run_naming_the_cell() {
    let dir = scratch("experiment-unavailable");
    let front = UnavailableFront::start(usize::MAX, None);
    let url = format!("http://{}", front.addr);
    let run = experiment(
        &dir,
        &document(),
        &["--server", &url, "--concurrency", "1", "--retries", "1"],
    );
    assert_eq!(run.status.code(), Some(1));
    let message = stderr(&run);
    let last = message.lines().last().unwrap();
    assert!(
        last.starts_with(&format!(
            "panda-planner experiment: cell 0 (of cells 0..6): {url}/v1/experiments answered 503 Service Unavailable: "
        )),
        "{message}"
    );
    assert!(
        last.ends_with("; gave up after 2 attempts in a row (--retries 1)"),
        "{message}"
    );
    assert!(run.stdout.is_empty());
}
