//! `--dry-run`: the command stream written to a file, one command per cycle, as CSV or
//! NDJSON. Commands are kept in memory during the motion and written after it, so the 1 kHz
//! loop never waits on the disk.

use super::backend::Command;
use panda_planner_core::time_law::CONTROL_PERIOD;
use std::io::Write;

/// The file format of a command log.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LogFormat {
    /// `t,q1,…,q7,finished` with a header line.
    Csv,
    /// One `{"t": …, "position": […], "finished": …}` object per line.
    Ndjson,
}

/// Every command of one motion, in order.
#[derive(Debug, Clone, Default)]
pub struct CommandLog {
    commands: Vec<Command>,
}

impl CommandLog {
    pub fn push(&mut self, command: Command) {
        self.commands.push(command);
    }

    pub fn commands(&self) -> &[Command] {
        &self.commands
    }

    /// Writes the log; command `k` is stamped `t = k × 1 ms`.
    pub fn write(&self, out: &mut impl Write, format: LogFormat) -> std::io::Result<()> {
        if format == LogFormat::Csv {
            writeln!(out, "t,q1,q2,q3,q4,q5,q6,q7,finished")?;
        }
        for (k, command) in self.commands.iter().enumerate() {
            let t = k as f64 * CONTROL_PERIOD;
            let q: [f64; 7] = command.position.into();
            match format {
                LogFormat::Csv => {
                    let values: Vec<String> = q.iter().map(f64::to_string).collect();
                    writeln!(out, "{t},{},{}", values.join(","), command.finished)?;
                }
                LogFormat::Ndjson => {
                    let line =
                        serde_json::json!({ "t": t, "position": q, "finished": command.finished });
                    writeln!(out, "{line}")?;
                }
            }
        }
        out.flush()
    }
}
