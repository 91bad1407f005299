//! `cargo bench --bench request`: where the time of one `POST /v1/plan` goes.
//!
//! A real `panda-planner serve` process (one planning worker) on a loopback port answers,
//! one request at a time over one kept-alive connection: the course pairs of map3 and map1,
//! in the default answer (waypoints and segment profiles) and with `sample_period` 0.001 (the
//! 1 ms samples that were the default before), and the seeded 5-box problems of the planners
//! bench (`benches/common/seeded_bodies.rs`: inline boxes, `auto` with the capsules asked for,
//! the default answer), a different problem each request, and the lab examples' table,
//! shelf and cage demo pairs (capsules, the default answer), a different seed each request.
//! Printed per body: the median round trip as the client sees it, the answer's size, and the
//! median of each stage the service reports in its `Server-Timing` header (validation,
//! planning, shortcutting, timing, final check, serialisation); what the round trip spends
//! beyond them is HTTP, the async side and the client. The bodies run in interleaved
//! rounds, since this machine's speed drifts.

#[path = "../tests/common/process.rs"]
mod process;
#[path = "common/seeded_bodies.rs"]
mod seeded_bodies;
#[path = "common/seeded_problems.rs"]
mod seeded_problems;

use panda_planner::core::catalogue::named_pair;
use process::ServeProcess;
use std::time::Instant;

const ROUNDS: usize = 5;
const PER_ROUND: usize = 20;
const STAGES: [&str; 6] = [
    "validation",
    "planning",
    "shortcut",
    "timing",
    "final_check",
    "serialisation",
];

/// Seeded 5-box problems the bench cycles through.
const SEEDED_PROBLEMS: usize = 50;

/// Seeds each lab example's demo pair is planned with, one a request.
const LAB_SEEDS: u64 = 20;

/// One body the bench posts: its label and the JSON documents it cycles through.
struct Body {
    label: String,
    json: Vec<String>,
}

fn bodies() -> Vec<Body> {
    let mut bodies = Vec::new();
    // Seeds the pipeline's own tests and benches see reach.
    for (name, seed) in [("map3-demo", 0), ("map1-demo", 1)] {
        let pair = panda_planner::core::scene::COURSE_PAIRS
            .iter()
            .find(|p| p.name == name)
            .unwrap();
        for (form, extra) in [
            ("default", ""),
            ("1 ms samples", r#","sample_period":0.001"#),
        ] {
            bodies.push(Body {
                label: format!("{name}, {form}"),
                json: vec![format!(
                    r#"{{"map":"{}","start":{:?},"goal":{:?},"seed":{seed}{extra}}}"#,
                    pair.map, pair.start, pair.goal
                )],
            });
        }
    }
    bodies.push(Body {
        label: format!("seeded 5-box problems ({SEEDED_PROBLEMS}), capsules, default"),
        json: seeded_bodies::seeded_plan_bodies(SEEDED_PROBLEMS),
    });
    // The lab examples' table, shelf and cage with their demo pairs, capsules asked for: the
    // scenes issue #14 sets its lab round-trip target on, one seed a request.
    for name in ["lab-table-demo", "lab-shelf-demo", "lab-cage-demo"] {
        let pair = named_pair(name).expect("a lab example's pair");
        bodies.push(Body {
            label: format!("{name} ({LAB_SEEDS} seeds), capsules, default"),
            json: (0..LAB_SEEDS)
                .map(|seed| {
                    format!(
                        r#"{{"map":"{}","start":{:?},"goal":{:?},"seed":{seed},"link_model":"capsules"}}"#,
                        pair.map, pair.start, pair.goal
                    )
                })
                .collect(),
        });
    }
    bodies
}

/// The stage durations of a `Server-Timing` header, ms, in [`STAGES`] order.
fn stage_ms(header: &str) -> [f64; 6] {
    let mut ms = [f64::NAN; 6];
    for entry in header.split(", ") {
        let (name, dur) = entry.split_once(";dur=").expect("name;dur=ms");
        let k = STAGES
            .iter()
            .position(|s| *s == name)
            .expect("a known stage");
        ms[k] = dur.parse().unwrap();
    }
    ms
}

fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    sorted[sorted.len() / 2]
}

/// Per body: round trips (ms), stage times (ms) and the answer's size.
#[derive(Default)]
struct Samples {
    round_trip: Vec<f64>,
    stages: Vec<[f64; 6]>,
    bytes: usize,
}

async fn post(client: &reqwest::Client, url: &str, body: &Body, into: &mut Samples) {
    let json = body.json[into.round_trip.len() % body.json.len()].clone();
    let started = Instant::now();
    let response = client
        .post(url)
        .header("content-type", "application/json")
        .body(json)
        .send()
        .await
        .expect("the server answers");
    assert_eq!(response.status(), 200, "{}", body.label);
    let timing = response.headers()["server-timing"]
        .to_str()
        .unwrap()
        .to_string();
    let bytes = response.bytes().await.unwrap();
    into.round_trip.push(started.elapsed().as_secs_f64() * 1e3);
    let answer: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
    assert_eq!(answer["status"], "reached", "{}", body.label);
    into.stages.push(stage_ms(&timing));
    into.bytes = bytes.len();
}

fn main() {
    if !std::env::args().any(|a| a == "--bench") {
        println!("benchmark: run it with `cargo bench --bench request`");
        return;
    }
    let server = ServeProcess::start(&["--workers", "1"]);
    let url = format!("http://{}/v1/plan", server.addr);
    let bodies = bodies();
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        .build()
        .unwrap();
    let mut samples: Vec<Samples> = bodies.iter().map(|_| Samples::default()).collect();
    runtime.block_on(async {
        panda_planner_client::trust::install_ring_provider();
        let client = reqwest::Client::new();
        for body in &bodies {
            post(&client, &url, body, &mut Samples::default()).await;
        }
        for _ in 0..ROUNDS {
            for (body, into) in bodies.iter().zip(&mut samples) {
                for _ in 0..PER_ROUND {
                    post(&client, &url, body, into).await;
                }
            }
        }
    });
    println!(
        "{} requests per body, medians in ms; `other` is the round trip less the stages",
        ROUNDS * PER_ROUND
    );
    println!(
        "| body | answer | round trip | {} | other |",
        STAGES.join(" | ")
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for (body, s) in bodies.iter().zip(&samples) {
        let stage: Vec<f64> = (0..STAGES.len())
            .map(|k| median(&s.stages.iter().map(|t| t[k]).collect::<Vec<_>>()))
            .collect();
        let other: Vec<f64> = s
            .round_trip
            .iter()
            .zip(&s.stages)
            .map(|(rt, t)| rt - t.iter().sum::<f64>())
            .collect();
        let cells: Vec<String> = stage.iter().map(|ms| format!("{ms:.3}")).collect();
        println!(
            "| {} | {:.1} kB | {:.3} | {} | {:.3} |",
            body.label,
            s.bytes as f64 / 1e3,
            median(&s.round_trip),
            cells.join(" | "),
            median(&other)
        );
    }
    drop(server);
}
