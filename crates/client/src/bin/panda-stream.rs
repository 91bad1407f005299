//! `panda-stream`: the robot-side client. It gets a plan from the planning service (or a
//! saved plan response), checks that the arm is at the trajectory's start, streams one joint
//! position command per millisecond until the goal, and reports what happened.
//!
//! Exit status: 0 when the goal was reached within the limits; 1 when the client refused to
//! move, the robot reported an error or the goal was missed; 2 for bad arguments; 3 when a
//! stop was requested (Ctrl-C, SIGTERM, SIGHUP) and the arm was brought to rest.

use clap::{Parser, ValueEnum};
use panda_planner_api::args::{joints, map_spec};
use panda_planner_client::backend::{Backend, SimulatedPanda};
use panda_planner_client::fetch::{PlanQuery, fetch_plan, read_plan_file};
use panda_planner_client::link::ServerLink;
use panda_planner_client::plan::StreamPlan;
use panda_planner_client::report::{Outcome, StreamReport};
use panda_planner_client::sink::{CommandLog, LogFormat};
use panda_planner_client::stream::{MAX_START_TOLERANCE, START_TOLERANCE, StreamOptions, stream};
use panda_planner_client::token::BearerToken;
use panda_planner_client::trust::Trust;
use panda_planner_core::robot::{JointVector, RobotProfile};
use panda_planner_core::time_law::CONTROL_PERIOD;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum BackendChoice {
    /// The simulated Panda: the robot's 1 kHz loop and its checks, nothing moves.
    Sim,
    /// The real robot through franka-rs (needs the `franka` cargo feature and --robot).
    Franka,
}

/// A robot profile name.
fn profile(text: &str) -> Result<RobotProfile, String> {
    RobotProfile::from_name(text).ok_or_else(|| {
        format!(
            "unknown robot profile {text:?} (expected one of {})",
            RobotProfile::NAMES.join(", ")
        )
    })
}

/// A start tolerance: more than 0 and at most [`MAX_START_TOLERANCE`] rad.
fn start_tolerance(text: &str) -> Result<f64, String> {
    let value: f64 = text
        .trim()
        .parse()
        .map_err(|e| format!("{text:?} is not a number ({e})"))?;
    if value > 0.0 && value <= MAX_START_TOLERANCE {
        Ok(value)
    } else {
        Err(format!(
            "{value} rad: must be > 0 and <= {MAX_START_TOLERANCE} (a larger offset is another pose: plan from the robot's position)"
        ))
    }
}

#[derive(Debug, Parser)]
#[command(
    name = "panda-stream",
    version,
    about = "Stream a planned trajectory to a Panda at 1 kHz"
)]
struct Args {
    /// The planning service, e.g. https://planner.lab:8443 or http://127.0.0.1:8080 (not
    /// needed with --plan). Plain http:// is refused beyond loopback unless
    /// --allow-plain-http; an https:// server must show a certificate for its host that
    /// chains to the system's roots, or to --ca-file.
    // The URLs are clap's help text, printed as written; rustdoc would have them be links.
    #[allow(rustdoc::bare_urls)]
    #[arg(long, env = "PANDA_STREAM_SERVER", required_unless_present = "plan")]
    server: Option<String>,
    /// Trust only the CA certificates of this PEM file (e.g. the lab's own CA) to vouch for
    /// an https:// service, instead of the system's roots.
    #[arg(long, env = "PANDA_STREAM_CA_FILE", value_name = "PEM")]
    ca_file: Option<PathBuf>,
    /// Allow plain http:// to a host beyond loopback: anyone on that network could send the
    /// arm a trajectory.
    #[arg(long, env = "PANDA_STREAM_ALLOW_PLAIN_HTTP")]
    allow_plain_http: bool,
    /// A file holding the bearer token to send to the service (else PANDA_STREAM_TOKEN, if
    /// set, holds the token itself).
    #[arg(long, env = "PANDA_STREAM_TOKEN_FILE", value_name = "FILE")]
    token_file: Option<String>,
    /// Where the commands go.
    #[arg(long, value_enum)]
    backend: BackendChoice,
    /// The robot's address (FCI), with --backend franka.
    #[arg(long, env = "PANDA_STREAM_ROBOT", required_if_eq("backend", "franka"))]
    robot: Option<String>,
    /// The robot's profile, panda or fr3: the limits enforced, and the only profile a plan
    /// may be made for. The simulator defaults to panda; with --backend franka the operator
    /// must say which arm is connected, and the connection is refused when the robot's FCI
    /// version says it is the other one.
    #[arg(long, env = "PANDA_STREAM_PROFILE", value_parser = profile,
          required_if_eq("backend", "franka"))]
    profile: Option<RobotProfile>,
    /// A saved plan response (as `POST /v1/plan` or `panda-planner plan` prints it).
    #[arg(long, conflicts_with_all = ["map", "start", "goal"], required_unless_present_all = ["map", "start", "goal"])]
    plan: Option<String>,
    /// A built-in map name or a course map file, to ask the service for a plan.
    #[arg(long, requires_all = ["start", "goal"])]
    map: Option<String>,
    /// Start configuration: seven comma-separated radians.
    #[arg(long, allow_hyphen_values = true, value_parser = joints)]
    start: Option<JointVector>,
    /// Goal configuration: seven comma-separated radians.
    #[arg(long, allow_hyphen_values = true, value_parser = joints)]
    goal: Option<JointVector>,
    /// Seed of the plan.
    #[arg(long)]
    seed: Option<u64>,
    /// Fraction of the velocity limits the trajectory uses, in (0, 1].
    #[arg(long)]
    max_velocity_scaling_factor: Option<f64>,
    /// Fraction of the acceleration and jerk limits the trajectory uses, in (0, 1].
    #[arg(long)]
    max_acceleration_scaling_factor: Option<f64>,
    /// Largest per-joint distance (rad) between the position the robot last commanded and
    /// the trajectory's start (at most 0.001).
    #[arg(long, default_value_t = START_TOLERANCE, value_parser = start_tolerance)]
    start_tolerance: f64,
    /// Largest joint-space distance (rad) from the goal at the end that counts as reached.
    #[arg(long, default_value_t = 0.01)]
    goal_tolerance: f64,
    /// Where the simulated arm starts (default: the trajectory's start).
    #[arg(long, allow_hyphen_values = true, value_parser = joints)]
    sim_start: Option<JointVector>,
    /// With --backend franka: run without a realtime kernel or realtime priority.
    #[arg(long, env = "PANDA_STREAM_NO_REALTIME")]
    no_realtime: bool,
    /// Print the report as one JSON document.
    #[arg(long)]
    json: bool,
    /// Move nothing: write the command stream to this file. The simulator runs it (with
    /// --backend franka, from the real robot's position, which is only read).
    #[arg(long, requires = "format")]
    dry_run: Option<String>,
    /// Format of the --dry-run file.
    #[arg(long, value_enum, requires = "dry_run")]
    format: Option<LogFormat>,
}

fn backend_name(choice: BackendChoice) -> &'static str {
    match choice {
        BackendChoice::Sim => "sim",
        BackendChoice::Franka => "franka",
    }
}

/// The connected robot's profile: the operator's `--profile`, the Panda by default.
fn robot_profile(args: &Args) -> RobotProfile {
    args.profile.clone().unwrap_or_else(RobotProfile::panda)
}

/// The plan to stream, from the file or the service.
fn get_plan(args: &Args, runtime: &tokio::runtime::Runtime) -> Result<StreamPlan, String> {
    let received = match (&args.plan, &args.map, args.start, args.goal) {
        (Some(file), ..) => read_plan_file(file).map_err(|e| e.to_string())?,
        (None, Some(map), Some(start), Some(goal)) => {
            let server = args
                .server
                .as_deref()
                .ok_or("--server is needed to ask for a plan")?;
            let link = ServerLink {
                server: server.to_string(),
                allow_plain_http: args.allow_plain_http,
                trust: args
                    .ca_file
                    .clone()
                    .map_or(Trust::SystemRoots, Trust::CaFile),
            };
            let query = PlanQuery {
                map: map_spec("--map", map).map_err(|e| e.to_string())?,
                start,
                goal,
                seed: args.seed,
                max_velocity_scaling_factor: args.max_velocity_scaling_factor,
                max_acceleration_scaling_factor: args.max_acceleration_scaling_factor,
                robot: Some(robot_profile(args).name.to_string()),
            };
            let token = match &args.token_file {
                Some(file) => Some(BearerToken::read_file(file)?),
                None => BearerToken::from_env()?,
            };
            runtime
                .block_on(fetch_plan(&link, &query, token.as_ref()))
                .map_err(|e| e.to_string())?
        }
        _ => return Err("give --plan FILE, or --map, --start and --goal".into()),
    };
    StreamPlan::new(&received).map_err(|e| e.to_string())
}

/// Raises `stop` on SIGINT, SIGTERM or SIGHUP (a closed terminal or a dropped SSH session).
fn watch_signals(runtime: &tokio::runtime::Runtime, stop: Arc<AtomicBool>) -> Result<(), String> {
    use tokio::signal::unix::{SignalKind, signal};
    let mut signals = runtime
        .block_on(async {
            Ok::<_, std::io::Error>([
                ("SIGINT", signal(SignalKind::interrupt())?),
                ("SIGTERM", signal(SignalKind::terminate())?),
                ("SIGHUP", signal(SignalKind::hangup())?),
            ])
        })
        .map_err(|e| format!("cannot watch for signals: {e}"))?;
    runtime.spawn(async move {
        let [(_, int), (_, term), (_, hup)] = &mut signals;
        let name = tokio::select! {
            _ = int.recv() => "SIGINT",
            _ = term.recv() => "SIGTERM",
            _ = hup.recv() => "SIGHUP",
        };
        stop.store(true, Ordering::Relaxed);
        eprintln!("panda-stream: {name}: bringing the arm to rest");
    });
    Ok(())
}

#[cfg(feature = "franka")]
fn connect_franka(
    args: &Args,
) -> Result<panda_planner_client::backend::franka::FrankaBackend, String> {
    let address = args
        .robot
        .as_deref()
        .ok_or("--robot is needed with --backend franka")?;
    panda_planner_client::backend::franka::FrankaBackend::connect(
        address,
        !args.no_realtime,
        robot_profile(args),
    )
    .map_err(|e| e.to_string())
}

/// The backend the commands go to, and whether to check the stream before moving.
fn backend(args: &Args, plan: &StreamPlan) -> Result<(Box<dyn Backend>, bool), String> {
    let profile = robot_profile(args);
    match args.backend {
        BackendChoice::Sim => {
            let start = args.sim_start.unwrap_or(plan.start());
            Ok((Box::new(SimulatedPanda::new(profile, start)), false))
        }
        #[cfg(feature = "franka")]
        BackendChoice::Franka => {
            let mut robot = connect_franka(args)?;
            if args.dry_run.is_some() {
                let reading = robot.read().map_err(|e| e.to_string())?;
                return Ok((Box::new(SimulatedPanda::new(profile, reading.commanded)), false));
            }
            Ok((Box::new(robot), true))
        }
        #[cfg(not(feature = "franka"))]
        BackendChoice::Franka => Err(
            "this panda-stream was built without the `franka` feature; build it with `cargo build --release --features franka`"
                .into(),
        ),
    }
}

fn run(args: &Args) -> StreamReport {
    let name = backend_name(args.backend);
    let refused = |message: String| StreamReport::new(Outcome::Refused, name, message);
    let runtime = match tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
    {
        Ok(runtime) => runtime,
        Err(e) => return refused(format!("cannot start the async runtime: {e}")),
    };
    let plan = match get_plan(args, &runtime) {
        Ok(plan) => plan,
        Err(message) => return refused(message),
    };
    let (mut backend, preflight) = match backend(args, &plan) {
        Ok(backend) => backend,
        Err(message) => return StreamReport::new(Outcome::RobotError, name, message),
    };
    let stop = Arc::new(AtomicBool::new(false));
    if let Err(message) = watch_signals(&runtime, Arc::clone(&stop)) {
        return refused(message);
    }
    let options = StreamOptions {
        start_tolerance: args.start_tolerance,
        goal_tolerance: args.goal_tolerance,
        preflight,
    };
    let mut log = CommandLog::default();
    let mut report = stream(
        &plan,
        backend.as_mut(),
        stop,
        &options,
        &mut log,
        &mut |playback| {
            eprintln!(
                "panda-stream: streaming {} commands ({:.3} s) to {}",
                playback.planned_commands(),
                playback.planned_commands() as f64 * CONTROL_PERIOD,
                name
            );
        },
    );
    if let (Some(file), Some(format)) = (&args.dry_run, args.format) {
        let written = std::fs::File::create(file)
            .map(std::io::BufWriter::new)
            .and_then(|mut out| log.write(&mut out, format));
        match written {
            Ok(()) => report.dry_run = Some(file.clone()),
            Err(e) => {
                report.outcome = Outcome::Refused;
                report.message = format!(
                    "{}; and the command stream could not be written to {file}: {e}",
                    report.message
                );
            }
        }
    }
    report
}

fn main() -> ExitCode {
    let args = Args::parse();
    let report = run(&args);
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&report).expect("reports serialize")
        );
    } else {
        println!("{}", report.text());
    }
    ExitCode::from(report.outcome.exit_code())
}
