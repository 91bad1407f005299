//! The loop's timing as the operator cares about it: how many cycles ran, how many missed
//! their 1 ms slot, and the longest time between two commands.

use std::time::{Duration, Instant};

/// The robot's control period.
pub const CYCLE: Duration = Duration::from_millis(1);

/// Timing of one motion's loop.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoopTiming {
    /// Cycles in which a command was sent.
    pub cycles: u64,
    /// Cycles whose command came too late for the robot's next tick.
    pub late_cycles: u64,
    /// The longest wall time between two consecutive commands.
    pub worst_cycle: Duration,
}

/// Accumulates [`LoopTiming`] from the instants commands were sent.
#[derive(Debug, Clone, Default)]
pub struct TimingRecorder {
    timing: LoopTiming,
    previous: Option<Instant>,
}

impl TimingRecorder {
    /// A command left at `sent`; `late` when it missed the robot's tick.
    pub fn record(&mut self, sent: Instant, late: bool) {
        if let Some(previous) = self.previous {
            self.timing.worst_cycle = self.timing.worst_cycle.max(sent - previous);
        }
        self.previous = Some(sent);
        self.timing.cycles += 1;
        self.timing.late_cycles += u64::from(late);
    }

    /// Counts cycles the robot reports having missed.
    pub fn missed(&mut self, cycles: u64) {
        self.timing.late_cycles += cycles;
    }

    pub fn timing(&self) -> LoopTiming {
        self.timing
    }
}
