//! The real binary runs the planning and async thread counts it is configured with, and by
//! default one async thread per 8 cores: the async side needs a few percent of a core per
//! planning core, and more threads would contend with the planners.

use crate::common::process::ServeProcess;
use std::time::{Duration, Instant};

/// How many threads of the process have a name starting with `prefix`
/// (`/proc/<pid>/task/*/comm`), once that is `expected` or after 5 s: a thread takes its
/// name a moment after it starts.
fn threads_named(pid: u32, prefix: &str, expected: usize) -> usize {
    let count = || {
        std::fs::read_dir(format!("/proc/{pid}/task"))
            .expect("the process's task list")
            .filter_map(|task| std::fs::read_to_string(task.ok()?.path().join("comm")).ok())
            .filter(|name| name.starts_with(prefix))
            .count()
    };
    let started = Instant::now();
    loop {
        let now = count();
        if now == expected || started.elapsed() > Duration::from_secs(5) {
            return now;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn the_configured_thread_counts_are_the_threads_that_run() {
    let server = ServeProcess::start(&["--workers", "3", "--async-threads", "2"]);
    let pid = server.child.id();
    assert_eq!(threads_named(pid, "planner-", 3), 3);
    assert_eq!(threads_named(pid, "tokio-rt-worker", 2), 2);
}

#[test]
fn by_default_one_async_thread_per_eight_cores_and_one_planner_per_core() {
    let cores = std::thread::available_parallelism().unwrap().get();
    let server = ServeProcess::start(&[]);
    let pid = server.child.id();
    assert_eq!(threads_named(pid, "planner-", cores), cores);
    let async_threads = cores.div_ceil(8);
    assert_eq!(
        threads_named(pid, "tokio-rt-worker", async_threads),
        async_threads
    );
}

#[test]
fn an_async_thread_count_out_of_range_is_refused_naming_the_flag() {
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_panda-planner"))
        .args(["serve", "--addr", "127.0.0.1:0", "--async-threads", "0"])
        .output()
        .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("--async-threads"), "{stderr}");
}
