//! Figures for the trajectory layer, printed (not asserted):
//!
//! 1. What post-processing and timing cost: `TimedPath::new` (shortcut, time law, 1 ms
//!    samples) and the time law with sampling alone, medians over repeated runs, on seeded
//!    detour paths around map1's plate shaped like a planner's output (0.02 rad steps).
//! 2. The choice of time law: the project's rest-to-rest S-curve per segment against
//!    `rsruckig` 3 with phase synchronization on the same segments and limits: total
//!    duration, worst distance of a 1 ms sample from the straight segment, and the time to
//!    compute the profiles.
//!
//! Run: `cargo bench --bench trajectory`. Without `--bench` (as `cargo test --all-targets`
//! runs it) it measures one path once, as a smoke test.

use panda_planner::core::planner::Termination;
use panda_planner::core::robot::{DOF, JointVector, RobotProfile};
use panda_planner::core::time_law::{CONTROL_PERIOD, MotionLimits};
use panda_planner::core::trajectory::{
    SampledTrajectory, TimedPath, Trajectory, TrajectoryOptions,
};
use rsruckig::prelude::{
    DataArrayOrVec, InputParameter, Ruckig, Synchronization, ThrowErrorHandler,
};
use std::time::{Duration, Instant};

#[path = "../tests/common/detours.rs"]
mod detours;

fn median(mut samples: Vec<Duration>) -> Duration {
    samples.sort();
    samples[samples.len() / 2]
}

fn time<T>(runs: usize, mut f: impl FnMut() -> T) -> Duration {
    median(
        (0..runs)
            .map(|_| {
                let started = Instant::now();
                std::hint::black_box(f());
                started.elapsed()
            })
            .collect(),
    )
}

/// Rest-to-rest per segment with rsruckig's phase synchronization: total duration, worst
/// distance of a 1 ms sample from its segment, compute time.
fn ruckig_per_segment(waypoints: &[JointVector], limits: &MotionLimits) -> (f64, f64, Duration) {
    let mut otg = Ruckig::<DOF, ThrowErrorHandler>::new(None, CONTROL_PERIOD);
    let mut total = 0.0;
    let mut worst: f64 = 0.0;
    let mut compute = Duration::ZERO;
    for w in waypoints.windows(2) {
        let mut input = InputParameter::<DOF>::new(None);
        input.current_position = DataArrayOrVec::Stack(w[0].into());
        input.target_position = DataArrayOrVec::Stack(w[1].into());
        input.max_velocity = DataArrayOrVec::Stack(limits.velocity);
        input.max_acceleration = DataArrayOrVec::Stack(limits.acceleration);
        input.max_jerk = DataArrayOrVec::Stack(limits.jerk);
        input.synchronization = Synchronization::Phase;
        let mut trajectory = rsruckig::prelude::Trajectory::<DOF>::new(None);
        let started = Instant::now();
        otg.calculate(&input, &mut trajectory)
            .expect("ruckig computes a rest-to-rest motion");
        compute += started.elapsed();
        let duration = trajectory.get_duration();
        total += duration;
        let delta = w[1] - w[0];
        let steps = (duration / CONTROL_PERIOD).ceil() as usize;
        for k in 0..=steps {
            let mut position = DataArrayOrVec::Stack([0.0; DOF]);
            trajectory.at_time(
                k as f64 * CONTROL_PERIOD,
                &mut Some(&mut position),
                &mut None,
                &mut None,
                &mut None,
                &mut None,
            );
            let q = JointVector::from_fn(|j, _| position[j]);
            let s = ((q - w[0]).dot(&delta) / delta.norm_squared()).clamp(0.0, 1.0);
            worst = worst.max((q - (w[0] + delta * s)).norm());
        }
    }
    (total, worst, compute)
}

fn main() {
    let measure = std::env::args().any(|a| a == "--bench");
    let (paths, runs) = if measure { (6, 21) } else { (1, 1) };
    let robot = RobotProfile::panda();
    let limits = MotionLimits::streaming(&robot.limits);
    let options = TrajectoryOptions::default();
    println!(
        "| path | rows | waypoints | TimedPath::new | time law + samples | S-curve duration | ruckig phase-sync duration | ratio | ruckig off-segment | S-curve compute | ruckig compute |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    let mut ratios = Vec::new();
    for (i, (problem, path)) in detours::map1_detours(paths).into_iter().enumerate() {
        let checker = problem.checker();
        let timed = TimedPath::new(
            &path,
            checker,
            &robot.limits,
            &options,
            0,
            &Termination::unbounded(),
        )
        .unwrap();
        let waypoints = timed.trajectory.waypoints().to_vec();
        let full = time(runs, || {
            TimedPath::new(
                &path,
                checker,
                &robot.limits,
                &options,
                0,
                &Termination::unbounded(),
            )
            .unwrap()
        });
        let law = time(runs, || {
            let t = Trajectory::new(&waypoints, &limits);
            SampledTrajectory::new(&t, CONTROL_PERIOD)
                .unwrap()
                .samples
                .len()
        });
        let profiles = time(runs * 10, || Trajectory::new(&waypoints, &limits));
        let (ruckig_duration, off_segment, ruckig_compute) =
            ruckig_per_segment(&waypoints, &limits);
        let ours = timed.trajectory.duration();
        ratios.push(ruckig_duration / ours);
        println!(
            "| map1 detour {i} | {} | {} | {:.2} ms | {:.3} ms | {:.4} s | {:.4} s | {:.4} | {:.1e} rad | {:.1} µs | {:.1} µs |",
            path.len(),
            waypoints.len(),
            full.as_secs_f64() * 1e3,
            law.as_secs_f64() * 1e3,
            ours,
            ruckig_duration,
            ruckig_duration / ours,
            off_segment,
            profiles.as_secs_f64() * 1e6,
            ruckig_compute.as_secs_f64() * 1e6,
        );
    }
    ratios.sort_by(f64::total_cmp);
    println!(
        "\nmedian ruckig/S-curve duration ratio: {:.4}",
        ratios[ratios.len() / 2]
    );
}
