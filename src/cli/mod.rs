//! Command-line interface: argument types and dispatch to the subcommands.

mod experiment;
mod fk;
mod health;
mod maps;
mod plan;

use clap::{Parser, Subcommand};
use panda_planner::config::ServeConfig;
use std::process::ExitCode;

#[derive(Debug, Parser)]
#[command(
    name = "panda-planner",
    version,
    about = "Motion planning for the Franka Emika Panda"
)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Serve the HTTP/JSON API (the default when no subcommand is given).
    Serve(Box<ServeConfig>),
    /// Plan once and print the same JSON document `POST /v1/plan` answers.
    Plan(Box<plan::PlanArgs>),
    /// Run an experiment document locally or on a service, printing its summary table.
    Experiment(experiment::ExperimentArgs),
    /// Print the 10 control points at a configuration.
    Fk(fk::FkArgs),
    /// List the built-in maps.
    Maps,
    /// Exit 0 if a running service answers `/healthz` (a container's health check).
    Health(health::HealthArgs),
    /// Print the OpenAPI document generated from the code (`openapi/openapi.json`).
    Openapi,
}

pub fn run(cli: Cli) -> ExitCode {
    match cli.command {
        None => serve(ServeConfig::from_env_and_defaults()),
        Some(Command::Serve(config)) => serve(*config),
        Some(Command::Plan(args)) => plan::run(*args),
        Some(Command::Experiment(args)) => experiment::run(args),
        Some(Command::Fk(args)) => fk::run(args),
        Some(Command::Maps) => maps::run(),
        Some(Command::Health(args)) => health::run(args),
        Some(Command::Openapi) => {
            print!("{}", panda_planner::http::routes::openapi::document_json());
            ExitCode::SUCCESS
        }
    }
}

fn serve(config: ServeConfig) -> ExitCode {
    match panda_planner::http::serve_blocking(config) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("panda-planner: {err}");
            ExitCode::FAILURE
        }
    }
}
