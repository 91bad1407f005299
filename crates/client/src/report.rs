//! What `panda-stream` reports: one document, printed as text or as JSON.

use serde::Serialize;

/// How a streaming run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The arm reached the goal within the tolerance and the robot accepted every command.
    Reached,
    /// The motion finished, but the arm ended farther from the goal than the tolerance.
    MissedGoal,
    /// A stop was requested (Ctrl-C, SIGTERM, SIGHUP); the arm was brought to rest.
    Stopped,
    /// The client refused to move: the plan, the start position or the preflight check.
    Refused,
    /// The robot (or the simulator) reported an error.
    RobotError,
}

impl Outcome {
    /// The process exit status: 0 only for [`Outcome::Reached`].
    pub fn exit_code(self) -> u8 {
        match self {
            Outcome::Reached => 0,
            Outcome::Stopped => 3,
            Outcome::MissedGoal | Outcome::Refused | Outcome::RobotError => 1,
        }
    }
}

/// The report of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StreamReport {
    pub outcome: Outcome,
    pub backend: &'static str,
    /// What happened, in words.
    pub message: String,
    /// The robot's error names, when it reported any.
    pub robot_errors: Vec<String>,
    pub commands_sent: u64,
    /// Commands the motion would have had without a stop.
    pub commands_planned: u64,
    pub late_cycles: u64,
    /// Longest wall time between two commands, ms.
    pub worst_cycle_ms: f64,
    /// Joint-space distance from the measured position to the goal at the end, rad.
    pub final_error: Option<f64>,
    /// The file the command stream was written to, for a dry run.
    pub dry_run: Option<String>,
}

impl StreamReport {
    /// A report of a run that sent no command.
    pub fn new(outcome: Outcome, backend: &'static str, message: String) -> Self {
        StreamReport {
            outcome,
            backend,
            message,
            robot_errors: Vec::new(),
            commands_sent: 0,
            commands_planned: 0,
            late_cycles: 0,
            worst_cycle_ms: 0.0,
            final_error: None,
            dry_run: None,
        }
    }

    /// The report as lines of text.
    pub fn text(&self) -> String {
        let outcome = serde_json::to_value(self.outcome).expect("outcomes serialize");
        let mut lines = vec![
            format!("outcome:        {}", outcome.as_str().unwrap_or_default()),
            format!("message:        {}", self.message),
            format!("backend:        {}", self.backend),
            format!(
                "commands sent:  {} of {}",
                self.commands_sent, self.commands_planned
            ),
            format!("late cycles:    {}", self.late_cycles),
            format!("worst cycle:    {:.3} ms", self.worst_cycle_ms),
        ];
        if let Some(error) = self.final_error {
            lines.push(format!("final error:    {error:.6} rad"));
        }
        if !self.robot_errors.is_empty() {
            lines.push(format!("robot errors:   {}", self.robot_errors.join(", ")));
        }
        if let Some(file) = &self.dry_run {
            lines.push(format!("dry run:        commands written to {file}"));
        }
        lines.join("\n")
    }
}
