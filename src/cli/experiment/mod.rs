//! `panda-planner experiment FILE.json`: an experiment document run on the local cores, or
//! spread over a service with `--server URL`, whole or one shard (`--shard i/N`), with a
//! progress bar on a terminal, the summary table on stdout, and the cells as CSV or JSON
//! Lines (`--out`); and `panda-planner experiment merge`, which joins shards' outputs.
//!
//! # Behaviour
//! The document is validated locally first (the same code as the service's), so a bad
//! document is refused without running anything, exit status 2 with the problem document on
//! stderr; a bad flag is refused by the argument parser, also with status 2. Locally, cells
//! run on one thread per core ([`local`]); with `--server`, they run as cell-range streams
//! ([`remote`]). Either way the cells are kept in index order and the summaries computed here
//! over every cell the run has ([`output`]).
//!
//! # Cost
//! The cells' plans; everything else is linear in the cells.

mod local;
mod merge;
mod output;
mod remote;

use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use panda_planner::api::experiment::expand::DEFAULT_MAX_CELLS;
use panda_planner::api::experiment::{
    Experiment, ExperimentLimits, ExperimentRequest, Shard, parse_experiment_request,
};
use panda_planner::api::{ApiError, RequestLimits};
use panda_planner::robot_meshes::local_arm_meshes;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct ExperimentArgs {
    #[command(subcommand)]
    command: Option<ExperimentCommand>,
    #[command(flatten)]
    run: RunArgs,
}

#[derive(Debug, Subcommand)]
enum ExperimentCommand {
    /// Merge the `--out x.jsonl` files of an experiment's shards into all its cells and
    /// print the summary table.
    Merge(merge::MergeArgs),
}

#[derive(Debug, Args)]
struct RunArgs {
    /// The experiment document (JSON, as `POST /v1/experiments` takes it).
    #[arg(required = true)]
    file: Option<PathBuf>,
    /// Run on this service (`http://host:port`, e.g. a Kubernetes Service in front of
    /// several replicas) instead of the local cores.
    #[arg(long)]
    server: Option<String>,
    /// With `--server`: how many cell-range streams run at once.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u16).range(1..=256))]
    concurrency: u16,
    /// With `--server`: how often one cell range is tried again after a 503 (honouring
    /// `Retry-After`) or a lost connection before the run fails.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(0..=100))]
    retries: u32,
    /// Run only shard i of N (`i/N`, 0 <= i < N): a contiguous N-th of the cells.
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    /// Write every cell here: `.csv` or `.jsonl` (JSON Lines, what `merge` reads).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Local planning threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// Most cells the document may have.
    #[arg(long, default_value_t = DEFAULT_MAX_CELLS)]
    max_cells: usize,
}

pub fn run(args: ExperimentArgs) -> ExitCode {
    let outcome = match &args.command {
        Some(ExperimentCommand::Merge(merge)) => merge::merge(merge),
        None => experiment(&args.run),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Refused(error)) => {
            let problem =
                serde_json::to_string_pretty(&error.problem()).expect("problems serialize");
            eprintln!("{problem}");
            ExitCode::from(2)
        }
        Err(Failure::Other(message)) => {
            eprintln!("panda-planner experiment: {message}");
            ExitCode::FAILURE
        }
    }
}

enum Failure {
    /// The document was refused (exit 2).
    Refused(ApiError),
    /// Reading, writing, merging or talking to the server failed (exit 1).
    Other(String),
}

impl From<ApiError> for Failure {
    fn from(error: ApiError) -> Self {
        Failure::Refused(error)
    }
}

/// A document read from `file` and validated: the raw body, the request and its expansion.
struct Document {
    body: Vec<u8>,
    request: ExperimentRequest,
    experiment: Experiment,
}

impl Document {
    fn read(file: &Path, max_cells: usize) -> Result<Document, Failure> {
        let body = std::fs::read(file)
            .map_err(|e| Failure::Other(format!("cannot read {}: {e}", file.display())))?;
        let request = parse_experiment_request(&body)?;
        // The meshes a service started here would load, so that a document gets the same
        // default link model locally and on the server.
        let limits = ExperimentLimits {
            max_cells,
            plan: RequestLimits {
                arm_meshes: local_arm_meshes(),
                ..RequestLimits::default()
            },
        };
        let experiment = Experiment::new(request.clone(), &limits)?;
        Ok(Document {
            body,
            request,
            experiment,
        })
    }
}

fn experiment(args: &RunArgs) -> Result<(), Failure> {
    let file = args
        .file
        .as_deref()
        .expect("clap requires FILE without a subcommand");
    let document = Document::read(file, args.max_cells)?;
    let experiment = &document.experiment;
    let cells = args.shard.unwrap_or(Shard::WHOLE).cells(experiment.total());
    let bar = progress_bar(cells.len() as u64);
    let reports = match &args.server {
        None => local::run(experiment, cells, args.threads, &bar)?,
        Some(server) => {
            let streams = remote::Streams {
                server,
                body: &document.body,
                concurrency: usize::from(args.concurrency),
                retries: args.retries,
            };
            streams.run(cells, &bar)?
        }
    };
    bar.finish_and_clear();
    print!(
        "{}",
        output::table(experiment, &experiment.summaries(&reports))
    );
    if let Some(out) = &args.out {
        output::write_cells(out, &document, &reports)
            .map_err(|e| Failure::Other(format!("cannot write {}: {e}", out.display())))?;
    }
    Ok(())
}

/// Cells done, rate and ETA on stderr, only when it is a terminal.
fn progress_bar(total: u64) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::hidden());
    }
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} cells  {per_sec}  ETA {eta}")
            .expect("the progress template parses"),
    );
    bar
}
