//! `panda-planner`: the planning service and its command-line tools.
//!
//! With no subcommand it serves, so `cargo run --release` starts the service on its
//! built-in maps.

mod cli;

use clap::Parser;
use std::process::ExitCode;

/// mimalloc keeps the memory a plan frees for the next plan. glibc's allocator maps every
/// block over its threshold afresh (a plan's 300 kB answer, its trajectory samples) and
/// returns it on free, so each plan paid about 150 page faults on the planning thread.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    cli::run(cli::Cli::parse())
}
