//! `panda-planner plan`: one plan, printed as the JSON document `POST /v1/plan` answers.
//! With `--attempts N`, the N seeds plan on one thread per core under the one deadline and
//! the best answer is printed, as the service answers a best-of-N request.
//!
//! Exit status: 0 when the goal was reached, 1 when the planner ran but stopped short, 2
//! when the input was refused (the RFC 9457 problem document is printed instead).

use clap::Args;
use panda_planner::api::args::{NumberList, map_spec};
use panda_planner::api::attempts::{AttemptAnswer, Attempts, best_answer, best_of_job};
use panda_planner::api::plan::{FloorHeight, FloorSpec, GainValue, ParamsRequest, PlanRequest};
use panda_planner::api::{ApiError, ErrorKind, PlanJob, PlanResponse, PlanStatus, RequestLimits};
use panda_planner::core::best_of::AttemptScore;
use panda_planner::core::pipeline;
use panda_planner::core::planner::Termination;
use panda_planner::robot_meshes::local_arm_meshes;
use std::process::ExitCode;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

#[derive(Debug, Args)]
pub struct PlanArgs {
    /// A built-in map name (see `panda-planner maps`) or a course map file.
    #[arg(long)]
    map: String,
    /// Start configuration: seven comma-separated radians.
    #[arg(long, allow_hyphen_values = true)]
    start: NumberList,
    /// Goal configuration: seven comma-separated radians.
    #[arg(long, allow_hyphen_values = true)]
    goal: NumberList,
    /// Seed of the random walks and of the sampling planner.
    #[arg(long)]
    seed: Option<u64>,
    /// Best-of-N: plan this many seeds (--seed, --seed + 1, …) and print the best plan.
    #[arg(long)]
    attempts: Option<u32>,
    /// What makes one attempt's plan better: path_length (the default) or duration.
    #[arg(long)]
    best_by: Option<String>,
    /// Deadline of the plan in milliseconds.
    #[arg(long)]
    timeout_ms: Option<u64>,
    /// Planner: apf, rrt_connect or auto (the default).
    #[arg(long)]
    planner: Option<String>,
    /// Link model: segments (default for apf) or capsules (default otherwise).
    #[arg(long)]
    link_model: Option<String>,
    /// Metres added to the radius of every link of the link model.
    #[arg(long, allow_hyphen_values = true)]
    link_radius: Option<f64>,
    /// Most path rows to print (the first and last are always kept).
    #[arg(long, default_value_t = 1000)]
    max_path_rows: usize,
    /// α: joint-space length of one gradient step, rad.
    #[arg(long, allow_hyphen_values = true)]
    step_size: Option<f64>,
    /// ζ: one number, or 10 comma-separated (one per control point).
    #[arg(long, allow_hyphen_values = true)]
    attractive_gain: Option<NumberList>,
    /// η: one number, or 10 comma-separated (one per control point).
    #[arg(long, allow_hyphen_values = true)]
    repulsive_gain: Option<NumberList>,
    /// ρ0: influence distance of a box, m.
    #[arg(long, allow_hyphen_values = true)]
    influence_distance: Option<f64>,
    /// d: conic/parabolic threshold of the attraction, m.
    #[arg(long, allow_hyphen_values = true)]
    conic_threshold: Option<f64>,
    /// Joint-space distance to the goal that counts as reached, rad.
    #[arg(long, allow_hyphen_values = true)]
    tolerance: Option<f64>,
    /// Iteration cap.
    #[arg(long)]
    max_iterations: Option<u64>,
    /// ε of the local-minimum test, rad.
    #[arg(long, allow_hyphen_values = true)]
    minimum_progress: Option<f64>,
    /// Largest per-joint change of a random walk, rad.
    #[arg(long, allow_hyphen_values = true)]
    walk_size: Option<f64>,
    /// Random walks allowed before a local minimum ends the plan.
    #[arg(long)]
    max_random_walks: Option<u32>,
    /// Fraction of the velocity limits the trajectory uses, in (0, 1].
    #[arg(long, allow_hyphen_values = true)]
    max_velocity_scaling_factor: Option<f64>,
    /// Fraction of the acceleration and jerk limits the trajectory uses, in (0, 1].
    #[arg(long, allow_hyphen_values = true)]
    max_acceleration_scaling_factor: Option<f64>,
    /// Seconds between the trajectory samples to include (default: none; the waypoints and
    /// segments define the trajectory).
    #[arg(long, allow_hyphen_values = true)]
    sample_period: Option<f64>,
    /// Robot profile: panda (the default) or fr3.
    #[arg(long)]
    robot: Option<String>,
    /// A floor at this height, metres (the course's is 0.05); no floor by default.
    #[arg(long, allow_hyphen_values = true)]
    floor: Option<f64>,
}

fn gain(values: Option<NumberList>) -> Option<GainValue> {
    values.map(|NumberList(v)| {
        if v.len() == 1 {
            GainValue::Uniform(v[0])
        } else {
            GainValue::PerPoint(v)
        }
    })
}

fn request(args: PlanArgs) -> Result<PlanRequest, ApiError> {
    Ok(PlanRequest {
        map: map_spec("map", &args.map)
            .map_err(|err| ApiError::new(ErrorKind::InvalidValue, err.to_string()))?,
        start: args.start.0,
        goal: args.goal.0,
        params: ParamsRequest {
            step_size: args.step_size,
            attractive_gain: gain(args.attractive_gain),
            repulsive_gain: gain(args.repulsive_gain),
            influence_distance: args.influence_distance,
            conic_threshold: args.conic_threshold,
            tolerance: args.tolerance,
            max_iterations: args.max_iterations,
            minimum_progress: args.minimum_progress,
            walk_size: args.walk_size,
            max_random_walks: args.max_random_walks,
        },
        seed: args.seed,
        attempts: args.attempts,
        best_by: args.best_by,
        timeout_ms: args.timeout_ms,
        planner: args.planner,
        link_model: args.link_model,
        link_radius: args.link_radius,
        max_velocity_scaling_factor: args.max_velocity_scaling_factor,
        max_acceleration_scaling_factor: args.max_acceleration_scaling_factor,
        sample_period: args.sample_period,
        robot: args.robot,
        floor: args
            .floor
            .map(|height| FloorSpec::At(FloorHeight { height })),
    })
}

fn print_json<T: serde::Serialize>(value: &T) {
    println!(
        "{}",
        serde_json::to_string_pretty(value).expect("response documents serialize")
    );
}

pub fn run(args: PlanArgs) -> ExitCode {
    let max_path_rows = args.max_path_rows;
    let validating = std::time::Instant::now();
    let limits = RequestLimits {
        arm_meshes: local_arm_meshes(),
        ..RequestLimits::default()
    };
    let job = request(args).and_then(|r| best_of_job(r, &limits));
    let validation = validating.elapsed();
    match job {
        Ok((job, attempts)) => {
            let termination = Termination::with_timeout(job.timeout);
            let response = best_of_locally(&job, attempts, &termination, max_path_rows)
                .with_validation_time(validation);
            print_json(&response);
            if response.status == PlanStatus::Reached {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(1)
            }
        }
        Err(err) => {
            print_json(&err.problem());
            eprintln!("panda-planner plan: {}", err.detail);
            ExitCode::from(2)
        }
    }
}

/// Plans the attempts of `job` on one thread per core (at most one per attempt) and answers
/// the best; once `termination` stops, no further attempt starts (the first always runs).
fn best_of_locally(
    job: &PlanJob,
    attempts: Attempts,
    termination: &Termination,
    max_path_rows: usize,
) -> PlanResponse {
    let seeds = attempts.seeds(job);
    let plan = |seed: u64| {
        let attempt = job.with_seed(seed);
        let result = pipeline::run(&attempt, termination, max_path_rows);
        AttemptAnswer {
            score: AttemptScore::of(&result),
            response: PlanResponse::new(&attempt, &result),
        }
    };
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, seeds.len());
    let next = AtomicUsize::new(0);
    let answers: Mutex<Vec<Option<AttemptAnswer>>> =
        Mutex::new(seeds.iter().map(|_| None).collect());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let index = next.fetch_add(1, Ordering::Relaxed);
                    if index >= seeds.len() || (index > 0 && termination.poll().is_some()) {
                        return;
                    }
                    let answer = plan(seeds[index]);
                    answers.lock().expect("answers lock")[index] = Some(answer);
                }
            });
        }
    });
    let answers = answers.into_inner().expect("answers lock");
    best_answer(answers, attempts.best_by).expect("the first attempt always runs")
}
