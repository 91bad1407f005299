//! `cargo bench --bench service`: the HTTP service against the same plan in-process.
//!
//! The map3 course pair is planned (path, trajectory and diagnostics: `run_plan`, then the
//! JSON body) in-process and through real servers on loopback ports by 1, 2 and 16
//! concurrent reqwest clients, against one and against two planning workers. This machine's
//! speed drifts by tens of percent over a minute (a shared VM), so the measurements run in
//! interleaved rounds and every ratio is taken within a round; the figures printed are
//! medians over the rounds. Printed: plans per second, latency percentiles over all rounds,
//! the HTTP overhead at one client over the in-process median, the throughput ratio of two
//! workers to one at 16 clients, and beside them what bounds those two figures on the
//! machine at hand: the fixed cost of a loopback HTTP round trip, and the throughput ratio
//! of two planning threads to one with no HTTP at all.

use panda_planner::api::{PlanJob, RequestLimits, parse_plan_request, run_plan};
use panda_planner::config::ServeConfig;
use panda_planner::core::planner::Termination;
use panda_planner::http::{AppState, serve};
use std::time::{Duration, Instant};
use tokio::net::TcpListener;

const BODY: &str = r#"{"map":"map3","start":[-1.2,0.4,0.7,-1.5,-0.2,1.8,0.707],"goal":[1.2,0.4,-0.7,-1.5,0.2,1.8,0.707]}"#;
const ROUNDS: usize = 7;
const RUN_FOR: Duration = Duration::from_secs(2);
const IN_PROCESS_PLANS: usize = 60;
const WORKERS: [u16; 2] = [1, 2];
const CLIENTS: [usize; 3] = [1, 2, 16];

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted[sorted.len() / 2]
}

/// Median seconds of `run_plan` plus serialising the response, on this thread, and the
/// body's size in bytes.
fn in_process(job: &PlanJob) -> (f64, usize) {
    let mut bytes = 0;
    let seconds: Vec<f64> = (0..IN_PROCESS_PLANS)
        .map(|_| {
            let started = Instant::now();
            let response = run_plan(job, &Termination::with_timeout(job.timeout), 1000);
            assert_eq!(response.status, "reached");
            bytes = std::hint::black_box(serde_json::to_vec(&response).unwrap()).len();
            started.elapsed().as_secs_f64()
        })
        .collect();
    (median(&seconds), bytes)
}

/// Plans per second of `threads` OS threads planning in-process for [`RUN_FOR`]: the
/// ceiling the machine itself puts on the service's scaling, with no HTTP at all.
fn in_process_throughput(job: &PlanJob, threads: usize) -> f64 {
    let started = Instant::now();
    let plans: usize = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut plans = 0;
                    while started.elapsed() < RUN_FOR {
                        let response = run_plan(job, &Termination::with_timeout(job.timeout), 1000);
                        std::hint::black_box(serde_json::to_vec(&response).unwrap());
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

/// Median seconds of a loopback HTTP round trip (`GET /healthz`): the fixed cost every plan
/// request pays besides planning and moving its body.
async fn round_trip_seconds(plan_url: &str) -> f64 {
    let client = reqwest::Client::new();
    let health = plan_url.replace("/v1/plan", "/healthz");
    let mut round_trips = Vec::new();
    for _ in 0..1000 {
        let sent = Instant::now();
        client
            .get(&health)
            .send()
            .await
            .unwrap()
            .bytes()
            .await
            .unwrap();
        round_trips.push(sent.elapsed().as_secs_f64());
    }
    median(&round_trips)
}

struct Load {
    plans_per_second: f64,
    latencies: Vec<f64>,
}

/// `clients` loops posting the plan for [`RUN_FOR`]; like a load generator, each reads the
/// whole body and drops it.
async fn load(url: &str, clients: usize) -> Load {
    let started = Instant::now();
    let tasks: Vec<_> = (0..clients)
        .map(|_| {
            let url = url.to_string();
            tokio::spawn(async move {
                let client = reqwest::Client::new();
                let mut latencies = Vec::new();
                while started.elapsed() < RUN_FOR {
                    let sent = Instant::now();
                    let mut response = client
                        .post(&url)
                        .header("content-type", "application/json")
                        .body(BODY)
                        .send()
                        .await
                        .unwrap();
                    assert_eq!(response.status(), 200);
                    while response.chunk().await.unwrap().is_some() {}
                    latencies.push(sent.elapsed().as_secs_f64());
                }
                latencies
            })
        })
        .collect();
    let mut latencies = Vec::new();
    for task in tasks {
        latencies.extend(task.await.unwrap());
    }
    Load {
        plans_per_second: latencies.len() as f64 / started.elapsed().as_secs_f64(),
        latencies,
    }
}

async fn server(workers: u16) -> String {
    let mut config = ServeConfig::for_tests();
    config.workers = Some(workers);
    config.queue_per_worker = 16;
    let listener = TcpListener::bind(config.addr).await.unwrap();
    let addr = listener.local_addr().unwrap();
    tokio::spawn(serve(
        listener,
        AppState::new(&config),
        std::future::pending(),
    ));
    format!("http://{addr}/v1/plan")
}

/// Everything measured for one (workers, clients) cell, over all rounds.
#[derive(Default)]
struct Cell {
    plans_per_second: Vec<f64>,
    latencies: Vec<f64>,
}

#[tokio::main]
async fn main() {
    if !std::env::args().any(|a| a == "--bench") {
        println!(
            "benchmark: run it with `cargo bench --bench {}`",
            env!("CARGO_CRATE_NAME")
        );
        return;
    }
    let job = PlanJob::from_request(
        parse_plan_request(BODY.as_bytes()).unwrap(),
        &RequestLimits::default(),
    )
    .unwrap();
    let urls = [server(WORKERS[0]).await, server(WORKERS[1]).await];
    in_process(&job);
    let mut in_process_medians = Vec::new();
    let mut overheads = Vec::new();
    let mut scalings = Vec::new();
    let mut ceilings = Vec::new();
    let mut cells: Vec<Cell> = (0..WORKERS.len() * CLIENTS.len())
        .map(|_| Cell::default())
        .collect();
    let mut body_bytes = 0;
    for _ in 0..ROUNDS {
        let (seconds, bytes) = in_process(&job);
        body_bytes = bytes;
        in_process_medians.push(seconds);
        ceilings.push(in_process_throughput(&job, 2) / in_process_throughput(&job, 1));
        let mut at_16 = [0.0; 2];
        for (w, url) in urls.iter().enumerate() {
            for (c, &clients) in CLIENTS.iter().enumerate() {
                let mut run = load(url, clients).await;
                run.latencies.sort_by(f64::total_cmp);
                if w == 0 && clients == 1 {
                    overheads.push(percentile(&run.latencies, 0.5) / seconds - 1.0);
                }
                if clients == 16 {
                    at_16[w] = run.plans_per_second;
                }
                let cell = &mut cells[w * CLIENTS.len() + c];
                cell.plans_per_second.push(run.plans_per_second);
                cell.latencies.extend(run.latencies);
            }
        }
        scalings.push(at_16[1] / at_16[0]);
    }
    println!(
        "in-process map3 plan (run_plan + JSON, {} kB body): median {:.3} ms over {ROUNDS} rounds",
        body_bytes / 1000,
        median(&in_process_medians) * 1e3
    );
    println!(
        "\n| workers | clients | plans/s (median of rounds) | p50 ms | p90 ms | p99 ms |\n|---|---|---|---|---|---|"
    );
    for (w, workers) in WORKERS.iter().enumerate() {
        for (c, clients) in CLIENTS.iter().enumerate() {
            let cell = &mut cells[w * CLIENTS.len() + c];
            cell.latencies.sort_by(f64::total_cmp);
            let ms = |p| percentile(&cell.latencies, p) * 1e3;
            println!(
                "| {workers} | {clients} | {:.1} | {:.2} | {:.2} | {:.2} |",
                median(&cell.plans_per_second),
                ms(0.5),
                ms(0.9),
                ms(0.99)
            );
        }
    }
    let range = |values: &[f64]| {
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        (sorted[0], sorted[sorted.len() - 1])
    };
    println!(
        "fixed cost: a loopback GET /healthz round trip, p50 {:.3} ms",
        round_trip_seconds(&urls[0]).await * 1e3
    );
    let (low, high) = range(&overheads);
    println!(
        "\nHTTP overhead at one client over in-process, p50: {:+.1}% (rounds {:+.1}% .. {:+.1}%; target ≤ 10%)",
        median(&overheads) * 100.0,
        low * 100.0,
        high * 100.0
    );
    let (low, high) = range(&scalings);
    println!(
        "two workers / one worker at 16 clients: {:.2}× (rounds {low:.2}× .. {high:.2}×; target ≥ 1.7×)",
        median(&scalings)
    );
    let (low, high) = range(&ceilings);
    println!(
        "the machine's own ceiling, two planning threads in-process / one: {:.2}× (rounds {low:.2}× .. {high:.2}×)",
        median(&ceilings)
    );
}
