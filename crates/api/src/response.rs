//! The answer to `POST /v1/plan` (and `panda-planner plan`), and running one validated job
//! into it: plan, time the path, and run the final check before any trajectory is returned.

use super::clearance::ClearanceReport;
use super::convert::PlanJob;
use super::final_check::FinalCheckReport;
use super::plan::GainValue;
use super::trajectory::TrajectoryReport;
use panda_planner_core::collision::arm_clearance;
use panda_planner_core::planner::apf::{ApfParams, Gain};
use panda_planner_core::planner::{Outcome, Status, Termination, ValidityChecker};
use panda_planner_core::robot::{JointVector, forward_kinematics};
use panda_planner_core::trajectory::{SampledTrajectory, TimedPath, Trajectory, final_check};
use serde::Serialize;

/// The parameters a plan actually ran with.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EffectiveParams {
    pub step_size: f64,
    pub attractive_gain: GainValue,
    pub repulsive_gain: GainValue,
    pub influence_distance: f64,
    pub conic_threshold: f64,
    pub tolerance: f64,
    pub max_iterations: u64,
    pub minimum_progress: f64,
    pub walk_size: f64,
    pub max_random_walks: u32,
}

fn gain_value(gain: &Gain) -> GainValue {
    match gain {
        Gain::Uniform(g) => GainValue::Uniform(*g),
        Gain::PerPoint(g) => GainValue::PerPoint(g.to_vec()),
    }
}

impl From<&ApfParams> for EffectiveParams {
    fn from(p: &ApfParams) -> Self {
        EffectiveParams {
            step_size: p.step_size,
            attractive_gain: gain_value(&p.attractive_gain),
            repulsive_gain: gain_value(&p.repulsive_gain),
            influence_distance: p.influence_distance,
            conic_threshold: p.conic_threshold,
            tolerance: p.tolerance,
            max_iterations: p.max_iterations,
            minimum_progress: p.minimum_progress,
            walk_size: p.walk_size,
            max_random_walks: p.max_random_walks,
        }
    }
}

/// How the path was shortened for the response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathRows {
    /// Rows the planner produced.
    pub total: usize,
    /// Rows in `path`.
    pub returned: usize,
    /// Whether rows were dropped (the first and last are always kept).
    pub thinned: bool,
}

/// One stage of a plan and its share of the time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageReport {
    pub stage: &'static str,
    pub status: &'static str,
    pub iterations: u64,
    pub time_ms: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DiagnosticsReport {
    /// The planner whose path this is (`apf` or `rrt_connect`).
    pub planner: &'static str,
    pub stages: Vec<StageReport>,
    pub iterations: u64,
    pub random_walks: u32,
    pub final_error: f64,
    pub min_clearance: Option<ClearanceReport>,
    pub contact: Option<ClearanceReport>,
    pub path_length: f64,
    pub planning_time_ms: f64,
    pub seed: u64,
    pub link_model: &'static str,
    pub link_radius: f64,
    /// The floor's height, metres, when the plan had one.
    pub floor: Option<f64>,
    pub params: EffectiveParams,
    /// The dense check of the trajectory's 1 ms samples; `null` when there is no
    /// trajectory to check.
    pub final_check: Option<FinalCheckReport>,
}

/// The answer to a plan request that ran.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlanResponse {
    pub status: &'static str,
    /// The robot profile the plan and its trajectory were made for.
    pub robot: &'static str,
    /// The status in words, e.g. "stopped: local minimum after 2 random walks".
    pub message: String,
    pub path: Vec<[f64; 7]>,
    pub path_rows: PathRows,
    /// Per row of `path`: the joint-space distance to the goal, ‖q − goal‖ in rad (the
    /// measure of `tolerance` and `final_error`).
    pub path_distance_to_goal: Vec<f64>,
    /// Per row of `path`: the arm's clearance from the nearest box in metres with the plan's
    /// link model; `null` in a scene without boxes.
    pub path_clearance: Vec<Option<f64>>,
    /// The timed motion of a `reached` plan; `null` otherwise, with `trajectory_error` saying
    /// why.
    pub trajectory: Option<TrajectoryReport>,
    pub trajectory_error: Option<String>,
    pub diagnostics: DiagnosticsReport,
}

/// Keeps at most `max_rows` rows, evenly spread, always the first and the last.
pub fn thin_path(path: &[JointVector], max_rows: usize) -> Vec<[f64; 7]> {
    let rows = |q: &JointVector| -> [f64; 7] { (*q).into() };
    if path.len() <= max_rows.max(2) {
        return path.iter().map(rows).collect();
    }
    let keep = max_rows.max(2);
    let last = path.len() - 1;
    (0..keep)
        .map(|k| rows(&path[k * last / (keep - 1)]))
        .collect()
}

/// Runs a validated job under `termination` and builds its response document.
pub fn run_plan(job: &PlanJob, termination: &Termination, max_path_rows: usize) -> PlanResponse {
    let outcome = job.planner.solve(&job.problem, job.seed, termination);
    respond(job, &outcome, max_path_rows)
}

/// The trajectory of a reached plan after the final check, or why there is none.
#[derive(Debug, Clone, PartialEq)]
struct Timed {
    trajectory: Result<TrajectoryReport, String>,
    final_check: Option<FinalCheckReport>,
}

/// Times a reached plan and runs the final check on it.
fn timed_trajectory(job: &PlanJob, outcome: &Outcome, checker: &ValidityChecker) -> Timed {
    if outcome.status != Status::Reached {
        return Timed {
            trajectory: Err(format!(
                "no trajectory: the plan ended with status {}",
                outcome.status.as_str()
            )),
            final_check: None,
        };
    }
    let limits = &job.problem.robot.limits;
    match TimedPath::new(&outcome.path, checker, limits, &job.trajectory, job.seed) {
        Ok(timed) => checked(job, checker, &timed.trajectory, &timed.sampled),
        Err(e) => Timed {
            trajectory: Err(format!("no trajectory: {e}")),
            final_check: None,
        },
    }
}

/// The final check of `trajectory` (sampled for the response as `sampled`): the report of a
/// passing one, or why it cannot be returned.
fn checked(
    job: &PlanJob,
    checker: &ValidityChecker,
    trajectory: &Trajectory,
    sampled: &SampledTrajectory,
) -> Timed {
    let started = std::time::Instant::now();
    let check = final_check(trajectory, checker, &job.problem.robot.limits);
    let report = FinalCheckReport::new(&check, started.elapsed());
    let trajectory = match &check.failure {
        None => Ok(TrajectoryReport::new(trajectory.waypoints(), sampled)),
        Some(failure) => Err(format!(
            "no trajectory: the final check failed at {failure} ({} profile)",
            job.problem.robot.name
        )),
    };
    Timed {
        trajectory,
        final_check: Some(report),
    }
}

/// The status and message of a plan: the planner's, unless its trajectory failed the final
/// check, which is never reported as success.
fn verdict(outcome: &Outcome, timed: &Timed) -> (Status, String) {
    let failed = timed
        .final_check
        .as_ref()
        .is_some_and(|check| check.failure.is_some());
    if failed {
        let reason = timed.trajectory.as_ref().err().cloned().unwrap_or_default();
        (
            Status::FinalCheckFailed,
            format!("{}; {reason}", outcome.summary()),
        )
    } else {
        (outcome.status, outcome.summary())
    }
}

/// Distance to the goal and clearance from the nearest box at each returned row, for
/// plotting along the path (the box query alone: self-collision and floor are not plotted).
fn row_measures(
    rows: &[[f64; 7]],
    goal: &JointVector,
    checker: &ValidityChecker,
) -> (Vec<f64>, Vec<Option<f64>>) {
    rows.iter()
        .map(|row| {
            let q = JointVector::from(*row);
            let arm = forward_kinematics(&q);
            let clearance = arm_clearance(&arm, checker.obstacles(), checker.link_model());
            ((q - goal).norm(), clearance.map(|c| c.distance))
        })
        .unzip()
}

fn respond(job: &PlanJob, outcome: &Outcome, max_path_rows: usize) -> PlanResponse {
    let d = &outcome.diagnostics;
    let checker = ValidityChecker::new(&job.problem);
    let path = thin_path(&outcome.path, max_path_rows);
    let (path_distance_to_goal, path_clearance) = row_measures(&path, &job.problem.goal, &checker);
    let timed = timed_trajectory(job, outcome, &checker);
    let (status, message) = verdict(outcome, &timed);
    let (trajectory, trajectory_error) = match timed.trajectory {
        Ok(report) => (Some(report), None),
        Err(reason) => (None, Some(reason)),
    };
    PlanResponse {
        status: status.as_str(),
        robot: job.problem.robot.name,
        message,
        path_rows: PathRows {
            total: outcome.path.len(),
            returned: path.len(),
            thinned: path.len() < outcome.path.len(),
        },
        path,
        path_distance_to_goal,
        path_clearance,
        trajectory,
        trajectory_error,
        diagnostics: DiagnosticsReport {
            planner: d.planner.as_str(),
            stages: d
                .stages
                .iter()
                .map(|stage| StageReport {
                    stage: stage.kind.as_str(),
                    status: stage.status.as_str(),
                    iterations: stage.iterations,
                    time_ms: stage.time.as_secs_f64() * 1e3,
                })
                .collect(),
            iterations: d.iterations,
            random_walks: d.random_walks,
            final_error: d.final_error,
            min_clearance: d.min_clearance.as_ref().map(ClearanceReport::at),
            contact: d.contact.as_ref().map(ClearanceReport::contact),
            path_length: d.path_length,
            planning_time_ms: d.planning_time.as_secs_f64() * 1e3,
            seed: d.seed,
            link_model: job.problem.link_model.shape().as_str(),
            link_radius: job.problem.link_model.margin(),
            floor: job.problem.scene.floor.map(|f| f.height()),
            params: EffectiveParams::from(&d.params),
            final_check: timed.final_check,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(n: usize) -> Vec<JointVector> {
        (0..n)
            .map(|i| JointVector::from_element(i as f64))
            .collect()
    }

    #[test]
    fn short_paths_are_returned_whole() {
        assert_eq!(thin_path(&path(5), 10).len(), 5);
        assert_eq!(thin_path(&path(10), 10).len(), 10);
    }

    #[test]
    fn a_trajectory_failing_the_final_check_is_never_reported_as_reached() {
        use crate::{RequestLimits, parse_plan_request};
        use panda_planner_core::trajectory::{CONTROL_PERIOD, MotionLimits};
        // The map1 course pair: the planner goes around the plate, the straight motion
        // crosses it (notes §5).
        let body = br#"{"map": "map1", "start": [0, -1, 0, -2, 0, 1.57, 0],
                        "goal": [-1.2, 1.57, 1.57, -2.07, -1.57, 1.57, 0.7], "seed": 1}"#;
        let job =
            PlanJob::from_request(parse_plan_request(body).unwrap(), &RequestLimits::default())
                .unwrap();
        let outcome = job
            .planner
            .solve(&job.problem, job.seed, &Termination::unbounded());
        assert_eq!(outcome.status, Status::Reached, "{}", outcome.summary());
        let checker = ValidityChecker::new(&job.problem);
        let limits = MotionLimits::streaming(&job.problem.robot.limits);
        let straight = Trajectory::new(&[job.problem.start, job.problem.goal], &limits);
        let sampled = SampledTrajectory::new(&straight, CONTROL_PERIOD).unwrap();
        let timed = checked(&job, &checker, &straight, &sampled);
        let (status, message) = verdict(&outcome, &timed);
        assert_eq!(status, Status::FinalCheckFailed);
        assert!(
            message.contains("the final check failed at sample"),
            "{message}"
        );
        let failure = timed.final_check.unwrap().failure.unwrap();
        assert_eq!(failure.check, "collision");
        assert_eq!(failure.contact.unwrap().obstacle, Some(0));
        assert!(timed.trajectory.is_err());
        // The planner's own path passes.
        let passing = timed_trajectory(&job, &outcome, &checker);
        assert_eq!(verdict(&outcome, &passing).0, Status::Reached);
        assert!(passing.final_check.unwrap().passed && passing.trajectory.is_ok());
    }

    #[test]
    fn long_paths_keep_the_first_and_last_rows() {
        let thinned = thin_path(&path(1001), 11);
        assert_eq!(thinned.len(), 11);
        assert_eq!(thinned[0][0], 0.0);
        assert_eq!(thinned[10][0], 1000.0);
        assert_eq!(thinned[5][0], 500.0);
    }
}
