//! `cargo bench --bench service`: the HTTP service against the same plan in-process.
//!
//! The map3 course pair is planned (path, trajectory and diagnostics: the pipeline and its
//! response, then the JSON body) in-process, and through the real `panda-planner serve`
//! process on a loopback port, driven by `wrk` (installed by `scripts/setup.sh`) with 1, 2 and 16 connections,
//! against one and against two planning workers. `wrk` is a separate process that takes a
//! few percent of one core, as a load generator on another machine would take none; the
//! bench prints that share so the reader can judge it. This machine's speed drifts by tens
//! of percent over a minute (a shared VM), so the measurements run in interleaved rounds
//! and every ratio is taken within a round; the figures printed are medians over the
//! rounds. Printed: plans per second and latency percentiles, the HTTP overhead at one
//! client over the in-process median, the throughput ratio of two workers to one at 16
//! clients, and beside them what bounds those two figures on the machine at hand: the fixed
//! cost of a loopback HTTP round trip, the cost of waking a thread that slept through a
//! plan, the share of one in-process thread's rate that one saturated worker reaches, and
//! the throughput ratio of two planning threads to one with no HTTP at all. It also prints
//! how the machine's idle CPUs wait (the cpuidle governor and, on a KVM guest, the haltpoll
//! window), since a lone request on a VM pays for resuming the vCPUs that halted while it
//! was being planned.
//!
//! Beside the one map3 body, the same servers are driven with the seeded 5-box problems of
//! the request and planners benches (`benches/common/seeded_bodies.rs`: `auto`, the capsules
//! asked for explicitly, a different problem each request, round-robin from wrk's Lua) at 1
//! and 16 connections: plans/s, latency percentiles, the server's cores, and one core's
//! planning rate, plans/s per server core, beside two workers' throughput.
//!
//! `SERVICE_QUICK=1` runs one round of 1 s runs, to try the bench out; its figures are one
//! sample each, not medians.

use panda_planner::api::{
    PlanJob, PlanResponse, PlanStatus, RequestLimits, parse_plan_request, plan_job,
};
use panda_planner::core::pipeline;
use panda_planner::core::planner::Termination;
#[path = "../tests/common/process.rs"]
mod process;
#[path = "common/seeded_bodies.rs"]
mod seeded_bodies;
#[path = "common/seeded_problems.rs"]
mod seeded_problems;

use process::ServeProcess;
use std::path::Path;
use std::process::Command;
use std::sync::LazyLock;
use std::time::{Duration, Instant};

/// The service binary's allocator (`src/main.rs`), so that the in-process figure is the same
/// code the server runs.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The map3 course pair with the default planner, asking for the capsules as the seeded
/// bodies do: the meshes are the default where they are installed, and plan this pair about
/// six times slower, so a row's figure would depend on the machine's installation.
const BODY: &str = r#"{"map":"map3","start":[-1.2,0.4,0.7,-1.5,-0.2,1.8,0.707],"goal":[1.2,0.4,-0.7,-1.5,0.2,1.8,0.707],"link_model":"capsules"}"#;
/// The same plan answered with 1 s trajectory samples on top of the default answer
/// (waypoints and segment profiles, a few kB); `cargo bench --bench request` compares the
/// default with the 1 ms samples that used to be it.
const SPARSE_BODY: &str = r#"{"map":"map3","start":[-1.2,0.4,0.7,-1.5,-0.2,1.8,0.707],"goal":[1.2,0.4,-0.7,-1.5,0.2,1.8,0.707],"link_model":"capsules","sample_period":1.0}"#;
/// Rounds and seconds per run of a full run, and of a `SERVICE_QUICK=1` run.
const ROUNDS: [usize; 2] = [7, 1];
const RUN_SECONDS: [u64; 2] = [2, 1];
const IN_PROCESS_PLANS: usize = 60;
const WAKE_UPS: usize = 200;
const WORKERS: [u16; 2] = [1, 2];
const CLIENTS: [usize; 3] = [1, 2, 16];
/// Connections the seeded problems are posted with: one request at a time, and saturation.
const SEEDED_CLIENTS: [usize; 2] = [1, 16];
/// Seeded 5-box problems the seeded rows cycle through.
const SEEDED_PROBLEMS: usize = 50;
const WRK_SCRIPT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/wrk_report.lua");

/// Whether `SERVICE_QUICK` is set: one round of shorter runs.
static QUICK: LazyLock<bool> = LazyLock::new(|| std::env::var_os("SERVICE_QUICK").is_some());

fn rounds() -> usize {
    ROUNDS[usize::from(*QUICK)]
}

/// How long each wrk run and each in-process throughput run lasts.
fn run_for() -> Duration {
    Duration::from_secs(RUN_SECONDS[usize::from(*QUICK)])
}

fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted[sorted.len() / 2]
}

/// The median, lowest and highest of per-round figures, each times `scale`.
fn spread(values: &[f64], scale: f64) -> [f64; 3] {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    [median(values), sorted[0], sorted[sorted.len() - 1]].map(|v| v * scale)
}

/// What a planning worker does for one request: the pipeline (with the service's default
/// 1000 path rows), its response document, then the JSON body. Returns the plan's status
/// and the body.
fn plan_and_serialize(job: &PlanJob) -> (PlanStatus, Vec<u8>) {
    let result = pipeline::run(job, &Termination::with_timeout(job.timeout), 1000);
    let response = PlanResponse::new(job, &result);
    (response.status, serde_json::to_vec(&response).unwrap())
}

/// Median seconds of a plan plus serialising the response, on this thread, and the
/// body's size in bytes.
fn in_process(job: &PlanJob) -> (f64, usize) {
    let mut bytes = 0;
    let seconds: Vec<f64> = (0..IN_PROCESS_PLANS)
        .map(|_| {
            let started = Instant::now();
            let (status, body) = plan_and_serialize(job);
            assert_eq!(status, PlanStatus::Reached);
            bytes = std::hint::black_box(body).len();
            started.elapsed().as_secs_f64()
        })
        .collect();
    (median(&seconds), bytes)
}

/// Plans per second of `threads` OS threads planning in-process for [`run_for`]: the
/// ceiling the machine itself puts on the service's scaling, with no HTTP at all.
fn in_process_throughput(job: &PlanJob, threads: usize) -> f64 {
    let started = Instant::now();
    let plans: usize = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut plans = 0;
                    while started.elapsed() < run_for() {
                        std::hint::black_box(plan_and_serialize(job));
                        plans += 1;
                    }
                    plans
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).sum()
    });
    plans as f64 / started.elapsed().as_secs_f64()
}

/// Median seconds for a thread blocked on a channel to run again after another thread,
/// busy for `busy` (one plan's time), sends to it. An answer over HTTP pays two such
/// wake-ups (the planning thread, then the async worker that writes the answer) that an
/// in-process loop never pays; on a VM a vCPU that idled has to be resumed by the host.
fn wake_up_seconds(busy: Duration) -> f64 {
    let (sender, receiver) = std::sync::mpsc::channel::<Instant>();
    let sleeper = std::thread::spawn(move || {
        let delays: Vec<f64> = receiver
            .iter()
            .map(|sent| sent.elapsed().as_secs_f64())
            .collect();
        median(&delays)
    });
    for _ in 0..WAKE_UPS {
        let started = Instant::now();
        while started.elapsed() < busy {
            std::hint::spin_loop();
        }
        sender.send(Instant::now()).unwrap();
    }
    drop(sender);
    sleeper.join().unwrap()
}

/// A `panda-planner serve` process on an ephemeral loopback port, in its default
/// configuration but for the worker count and a queue deep enough for 16 clients.
fn server(workers: u16) -> ServeProcess {
    ServeProcess::start(&[
        "--workers",
        &workers.to_string(),
        "--queue-per-worker",
        "16",
    ])
}

/// Seconds of CPU (user and system) a server process has used so far.
fn server_cpu_seconds(server: &ServeProcess) -> f64 {
    proc_cpu_seconds(&server.child.id().to_string(), false)
}

/// Seconds of CPU from `/proc/<pid>/stat`: the process's own user and system time, or
/// with `reaped_children` that of its children it has waited for.
fn proc_cpu_seconds(pid: &str, reaped_children: bool) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).expect("read /proc stat");
    // The fields after the parenthesised command name, from the third (state) on: utime and
    // stime are the 14th and 15th, cutime and cstime the 16th and 17th.
    let fields: Vec<&str> = stat[stat.rfind(')').unwrap() + 2..]
        .split_whitespace()
        .collect();
    let first = if reaped_children { 13 } else { 11 };
    let ticks = fields[first].parse::<f64>().unwrap() + fields[first + 1].parse::<f64>().unwrap();
    ticks / 100.0
}

/// One wrk run: throughput, latency percentiles, and the CPU wrk itself took.
struct Run {
    plans_per_second: f64,
    latency_seconds: [f64; 3],
    load_generator_cores: f64,
}

/// What wrk sends.
#[derive(Clone, Copy)]
enum Load<'a> {
    /// Its plain GET.
    Get,
    /// One JSON body, POSTed again and again.
    Post(&'a str),
    /// The JSON bodies of a file, one a line, POSTed round-robin.
    PostEach(&'a Path),
}

/// `connections` wrk connections (one wrk thread) sending `load` for [`run_for`]. Panics on
/// any error answer or socket error.
fn wrk(url: &str, connections: usize, load: Load) -> Run {
    let mut command = Command::new("wrk");
    command
        .args(["--threads", "1", "--connections", &connections.to_string()])
        .args(["--duration", &format!("{}s", run_for().as_secs())])
        .args(["--timeout", "10s", "--script", WRK_SCRIPT, url]);
    match load {
        Load::Get => {}
        Load::Post(body) => {
            command.args(["--", body]);
        }
        Load::PostEach(bodies) => {
            command.args(["--", "--bodies"]).arg(bodies);
        }
    }
    let children_cpu_before = proc_cpu_seconds("self", true);
    let output = command.output().unwrap_or_else(|e| {
        panic!("run wrk (install it with `bash scripts/setup.sh`): {e}");
    });
    let cpu = proc_cpu_seconds("self", true) - children_cpu_before;
    assert!(output.status.success(), "wrk failed: {output:?}");
    let report = String::from_utf8(output.stdout).unwrap();
    let line = report.lines().last().expect("wrk printed its report");
    let report: serde_json::Value = serde_json::from_str(line).expect("wrk's JSON report");
    let number = |key: &str| report[key].as_f64().unwrap();
    assert_eq!(number("not_ok"), 0.0, "answers outside 2xx: {line}");
    assert_eq!(number("socket_errors"), 0.0, "socket errors: {line}");
    Run {
        plans_per_second: number("requests") / number("seconds"),
        latency_seconds: ["p50_us", "p90_us", "p99_us"].map(|key| number(key) / 1e6),
        load_generator_cores: cpu / number("seconds"),
    }
}

/// How this machine's idle CPUs wait, which bounds what a lone request pays: the cpuidle
/// governor, and on a KVM guest the haltpoll window (how long an idle vCPU polls before it
/// halts and has to be resumed by the host). `None` where the kernel does not say.
fn idle_policy() -> Option<String> {
    let read = |path: &str| {
        std::fs::read_to_string(path)
            .ok()
            .map(|s| s.trim().to_string())
    };
    let governor = read("/sys/devices/system/cpu/cpuidle/current_governor")?;
    Some(
        match read("/sys/module/haltpoll/parameters/guest_halt_poll_ns") {
            Some(ns) => format!("cpuidle governor {governor}, guest_halt_poll_ns {ns}"),
            None => format!("cpuidle governor {governor}"),
        },
    )
}

/// Everything measured for one (workers, clients) cell, one entry per round.
#[derive(Default)]
struct Cell {
    plans_per_second: Vec<f64>,
    latency_seconds: [Vec<f64>; 3],
    load_generator_cores: Vec<f64>,
    server_cores: Vec<f64>,
}

impl Cell {
    /// Runs wrk against `server` and keeps the run and the server's cores over it.
    fn measure(&mut self, server: &ServeProcess, clients: usize, load: Load) -> Run {
        let url = format!("http://{}/v1/plan", server.addr);
        let cpu_before = server_cpu_seconds(server);
        let run = wrk(&url, clients, load);
        self.plans_per_second.push(run.plans_per_second);
        for (all, latency) in self.latency_seconds.iter_mut().zip(run.latency_seconds) {
            all.push(latency);
        }
        self.load_generator_cores.push(run.load_generator_cores);
        self.server_cores
            .push((server_cpu_seconds(server) - cpu_before) / run_for().as_secs_f64());
        run
    }

    /// Median plans/s, p50 / p90 / p99 ms, server cores and wrk cores over the rounds.
    fn medians(&self) -> (f64, [f64; 3], f64, f64) {
        (
            median(&self.plans_per_second),
            self.latency_seconds.each_ref().map(|l| median(l) * 1e3),
            median(&self.server_cores),
            median(&self.load_generator_cores),
        )
    }
}

/// The seeded bodies in a file of the system's temporary directory, one a line, for wrk;
/// removed when dropped.
struct BodiesFile(std::path::PathBuf);

impl BodiesFile {
    fn write(bodies: &[String]) -> Self {
        let path = std::env::temp_dir().join(format!(
            "panda-planner-service-bench-{}.jsonl",
            std::process::id()
        ));
        std::fs::write(&path, bodies.join("\n") + "\n").expect("write the seeded bodies");
        BodiesFile(path)
    }
}

impl Drop for BodiesFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

/// The median figures of `cells`, one row per [`WORKERS`] × `clients`, in that order.
fn print_table(cells: &[Cell], clients: &[usize]) {
    println!(
        "| workers | clients | plans/s | p50 ms | p90 ms | p99 ms | server cores | plans/s per server core | wrk cores |\n|---|---|---|---|---|---|---|---|---|"
    );
    for (w, workers) in WORKERS.iter().enumerate() {
        for (c, clients_here) in clients.iter().enumerate() {
            let (rate, [p50, p90, p99], server_cores, wrk_cores) =
                cells[w * clients.len() + c].medians();
            println!(
                "| {workers} | {clients_here} | {rate:.1} | {p50:.2} | {p90:.2} | {p99:.2} | {server_cores:.2} | {:.1} | {wrk_cores:.3} |",
                rate / server_cores
            );
        }
    }
}

fn main() {
    if !std::env::args().any(|a| a == "--bench") {
        println!(
            "benchmark: run it with `cargo bench --bench {}`",
            env!("CARGO_CRATE_NAME")
        );
        return;
    }
    let [job, sparse_job] = [BODY, SPARSE_BODY].map(|body| {
        plan_job(
            parse_plan_request(body.as_bytes()).unwrap(),
            &RequestLimits::default(),
        )
        .unwrap()
    });
    let seeded = BodiesFile::write(&seeded_bodies::seeded_plan_bodies(SEEDED_PROBLEMS));
    let servers = WORKERS.map(server);
    in_process(&job);
    let mut in_process_medians = Vec::new();
    let mut overheads = Vec::new();
    let mut sparse_overheads = Vec::new();
    let mut sparse_bytes = 0;
    let mut scalings = Vec::new();
    let mut ceilings = Vec::new();
    let mut saturated_shares = Vec::new();
    let mut wake_ups = Vec::new();
    let mut cells: Vec<Cell> = (0..WORKERS.len() * CLIENTS.len())
        .map(|_| Cell::default())
        .collect();
    let mut seeded_cells: Vec<Cell> = (0..WORKERS.len() * SEEDED_CLIENTS.len())
        .map(|_| Cell::default())
        .collect();
    let mut body_bytes = 0;
    for _ in 0..rounds() {
        let (seconds, bytes) = in_process(&job);
        body_bytes = bytes;
        in_process_medians.push(seconds);
        let one_thread = in_process_throughput(&job, 1);
        ceilings.push(in_process_throughput(&job, 2) / one_thread);
        wake_ups.push(wake_up_seconds(Duration::from_secs_f64(seconds)));
        let (sparse_seconds, bytes) = in_process(&sparse_job);
        sparse_bytes = bytes;
        let sparse = wrk(
            &format!("http://{}/v1/plan", servers[0].addr),
            1,
            Load::Post(SPARSE_BODY),
        );
        sparse_overheads.push(sparse.latency_seconds[0] / sparse_seconds - 1.0);
        let mut at_16 = [0.0; 2];
        for (w, server) in servers.iter().enumerate() {
            for (c, &clients) in CLIENTS.iter().enumerate() {
                let run = cells[w * CLIENTS.len() + c].measure(server, clients, Load::Post(BODY));
                if w == 0 && clients == 1 {
                    overheads.push(run.latency_seconds[0] / seconds - 1.0);
                }
                if clients == 16 {
                    at_16[w] = run.plans_per_second;
                    if w == 0 {
                        saturated_shares.push(run.plans_per_second / one_thread);
                    }
                }
            }
            for (c, &clients) in SEEDED_CLIENTS.iter().enumerate() {
                seeded_cells[w * SEEDED_CLIENTS.len() + c].measure(
                    server,
                    clients,
                    Load::PostEach(&seeded.0),
                );
            }
        }
        scalings.push(at_16[1] / at_16[0]);
    }
    if let Some(policy) = idle_policy() {
        println!("idle CPUs: {policy}");
    }
    let rounds = rounds();
    println!(
        "in-process map3 plan (pipeline + JSON, {} kB body): median {:.3} ms over {rounds} rounds",
        body_bytes / 1000,
        median(&in_process_medians) * 1e3
    );
    println!();
    print_table(&cells, &CLIENTS);
    println!(
        "\nseeded 5-box problems ({SEEDED_PROBLEMS}, auto, capsules, default answer), round-robin:\n"
    );
    print_table(&seeded_cells, &SEEDED_CLIENTS);
    println!("(every figure is the median over the {rounds} rounds)");
    // The most connections, which keep every worker busy.
    let most = SEEDED_CLIENTS.len() - 1;
    let saturated = |w: usize| seeded_cells[w * SEEDED_CLIENTS.len() + most].medians();
    let (one_rate, _, one_cores, _) = saturated(0);
    let (two_rate, _, two_cores, _) = saturated(1);
    let clients = SEEDED_CLIENTS[most];
    println!(
        "one core's planning rate, seeded problems, 1 worker at {clients} clients: {:.1} plans/s per server core ({one_rate:.1} plans/s on {one_cores:.2} cores)",
        one_rate / one_cores
    );
    println!(
        "two workers' throughput, seeded problems at {clients} clients: {two_rate:.1} plans/s on {two_cores:.2} server cores ({:.2}× one worker)",
        two_rate / one_rate
    );
    let health = wrk(&format!("http://{}/healthz", servers[0].addr), 1, Load::Get);
    println!(
        "fixed cost: a loopback GET /healthz round trip, p50 {:.3} ms",
        health.latency_seconds[0] * 1e3
    );
    let [mid, low, high] = spread(&wake_ups, 1e3);
    println!(
        "waking a thread that slept through one plan: p50 {mid:.3} ms (rounds {low:.3} .. {high:.3} ms; paid twice per answer)"
    );
    let [mid, low, high] = spread(&overheads, 100.0);
    println!(
        "\nHTTP overhead at one client over in-process, p50: {mid:+.1}% (rounds {low:+.1}% .. {high:+.1}%; target ≤ 10%)"
    );
    let [mid, low, high] = spread(&sparse_overheads, 100.0);
    println!(
        "the same at 1 s samples ({sparse_bytes} B body): {mid:+.1}% (rounds {low:+.1}% .. {high:+.1}%)"
    );
    let [mid, low, high] = spread(&scalings, 1.0);
    println!(
        "two workers / one worker at 16 clients: {mid:.2}× (rounds {low:.2}× .. {high:.2}×; target ≥ 1.7×)"
    );
    let [mid, low, high] = spread(&saturated_shares, 100.0);
    println!(
        "one worker at 16 clients / one planning thread in-process: {mid:.1}% of the rate (rounds {low:.1}% .. {high:.1}%)"
    );
    let [mid, low, high] = spread(&ceilings, 1.0);
    println!(
        "the machine's own ceiling, two planning threads in-process / one: {mid:.2}× (rounds {low:.2}× .. {high:.2}×)"
    );
}
