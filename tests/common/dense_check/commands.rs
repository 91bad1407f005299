//! The 1 ms commands of a wire trajectory, integrated here from its waypoints and its
//! segments' constant-jerk phases rather than evaluated by the core's trajectory code.
//!
//! # Behaviour
//! Segment `k` runs from `waypoints[k]` to `waypoints[k + 1]` along `s(t)`, which starts at
//! rest at 0 and integrates `s''' = jerk` phase by phase in closed form
//! (`s + v·d + a·d²/2 + j·d³/6`); the segments follow each other without pause. The
//! commands are the motion at t = 0, 0.001, … up to the first multiple of 1 ms at or after the
//! sum of the phases, the robot holding the goal after it.

use panda_planner::api::trajectory::TrajectoryReport;
use panda_planner::core::robot::JointVector;

/// The robot's control period, s.
pub const PERIOD: f64 = 0.001;

/// One segment's path parameter at the start of each phase: (start time, s, v, a, jerk).
struct Phases {
    starts: Vec<(f64, f64, f64, f64, f64)>,
    end: f64,
}

impl Phases {
    fn new(start: f64, phases: &[(f64, f64)]) -> Self {
        let (mut t, mut s, mut v, mut a) = (start, 0.0, 0.0, 0.0);
        let mut starts = Vec::with_capacity(phases.len());
        for &(d, j) in phases {
            starts.push((t, s, v, a, j));
            s += v * d + a * d * d / 2.0 + j * d * d * d / 6.0;
            v += a * d + j * d * d / 2.0;
            a += j * d;
            t += d;
        }
        Phases { starts, end: t }
    }

    /// s at time `t` within the segment.
    fn s(&self, t: f64) -> f64 {
        let k = self.starts.partition_point(|p| p.0 <= t).max(1) - 1;
        let (t0, s, v, a, j) = self.starts[k];
        let d = t - t0;
        s + v * d + a * d * d / 2.0 + j * d * d * d / 6.0
    }
}

/// The commands of `trajectory` at the control period.
pub fn commands(trajectory: &TrajectoryReport) -> Vec<JointVector> {
    let waypoints: Vec<JointVector> = trajectory.waypoints.iter().map(|&w| w.into()).collect();
    let mut start = 0.0;
    let segments: Vec<Phases> = trajectory
        .segments
        .iter()
        .map(|segment| {
            let phases: Vec<(f64, f64)> = segment
                .phases
                .iter()
                .map(|p| (p.duration, p.jerk))
                .collect();
            let timed = Phases::new(start, &phases);
            start = timed.end;
            timed
        })
        .collect();
    let duration = start;
    let goal = waypoints[waypoints.len() - 1];
    let last = (duration / PERIOD).ceil() as usize;
    (0..=last)
        .map(|k| {
            let t = k as f64 * PERIOD;
            let segment = segments.iter().position(|s| t < s.end);
            match segment {
                Some(i) => waypoints[i] + (waypoints[i + 1] - waypoints[i]) * segments[i].s(t),
                None => goal,
            }
        })
        .collect()
}
