//! One plan, whole: plan → shortcut → time → final check, the pipeline every request runs
//! (`POST /v1/plan`, `panda-planner plan`, the benches), so that what the service answers is
//! decided here and the wire layer only converts it.
//!
//! # Behaviour
//! The job's planner solves its problem under the caller's termination value. A reached path
//! is shortened, timed and sampled ([`TimedPath`]), and the timed trajectory is checked at
//! every 1 ms sample ([`final_check()`]); a path its planner already shortened (RRT-Connect's,
//! also inside `auto`) is timed as it is, so every path is shortened exactly once; a trajectory that fails the check is never returned
//! and turns the status into [`Status::FinalCheckFailed`]. Every stage asks the problem's one
//! [`ValidityChecker`](crate::planner::ValidityChecker), built when the problem was. The path
//! is thinned to at most `max_path_rows` rows for the answer, each with its distance to the
//! goal and its clearance from the nearest box. Each stage's wall time is kept
//! ([`StageTimes`]) so that where a plan's time goes is always visible.
//!
//! # Cost
//! The planner's, then for a path no planner shortened (the field's) the shortening (at most
//! [`SHORTCUT_ATTEMPTS`](crate::planner::simplify::SHORTCUT_ATTEMPTS) motion checks after the greedy reduction), timing, and one forward kinematics and clearance query per 1 ms sample
//! of the final check, plus one per returned row.

use crate::collision::arm_clearance;
use crate::planner::simplify::simplify_seeded;
use crate::planner::{Outcome, Planner, PlanningProblem, Status, Termination};
use crate::robot::{JointVector, forward_kinematics};
use crate::trajectory::final_check::FinalCheck;
use crate::trajectory::{TimedPath, TrajectoryError, TrajectoryOptions, final_check};
use std::time::{Duration, Instant};

/// A validated request: everything the pipeline needs.
#[derive(Debug, Clone)]
pub struct PlanJob {
    pub problem: PlanningProblem,
    pub planner: Planner,
    pub seed: u64,
    /// The plan's deadline, from the moment the caller starts its termination value.
    pub timeout: Duration,
    pub trajectory: TrajectoryOptions,
}

impl PlanJob {
    /// The same job planned with another seed (an attempt of a best-of-N request).
    pub fn with_seed(&self, seed: u64) -> PlanJob {
        PlanJob {
            seed,
            ..self.clone()
        }
    }
}

/// One returned row of the path, with what the answer plots along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathRow {
    pub q: JointVector,
    /// ‖q − goal‖, rad: the measure of the tolerance and of the final error.
    pub distance_to_goal: f64,
    /// The arm's clearance from the nearest box with the problem's link model, metres (the box
    /// query alone: self-collision and the floor are not plotted); `None` without boxes.
    pub clearance: Option<f64>,
}

/// The final check of a timed trajectory, and what it cost.
#[derive(Debug, Clone, PartialEq)]
pub struct CheckRun {
    pub check: FinalCheck,
    pub time: Duration,
}

/// Wall time of each stage of one plan, from the planner on (validation happens before the
/// pipeline); a stage that did not run took zero.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StageTimes {
    /// The planner's whole run, its own shortcutting included.
    pub planning: Duration,
    /// The trajectory stage's path shortening ([`simplify_seeded`]), zero for a path the
    /// planner already shortened (its shortening is then part of `planning`).
    pub shortcut: Duration,
    /// The time law, the 1 ms command count and the samples asked for.
    pub timing: Duration,
    /// The final 1 ms check.
    pub final_check: Duration,
}

/// What one plan produced.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanResult {
    /// The planner's status, unless its trajectory failed the final check.
    pub status: Status,
    /// The status in words.
    pub message: String,
    /// The planner's own answer: its status, full path and diagnostics.
    pub outcome: Outcome,
    /// The path thinned to at most the requested number of rows.
    pub rows: Vec<PathRow>,
    /// The timed trajectory of a reached plan that passed the final check, or why there is
    /// none.
    pub trajectory: Result<TimedPath, String>,
    /// The final check, when a trajectory was timed.
    pub final_check: Option<CheckRun>,
    /// Where the time went.
    pub times: StageTimes,
}

/// Runs `job` under `termination`: plans, shortens, times and checks, and thins the path to
/// at most `max_path_rows` rows.
pub fn run(job: &PlanJob, termination: &Termination, max_path_rows: usize) -> PlanResult {
    let mut times = StageTimes::default();
    let clock = Instant::now();
    let outcome = job.planner.solve(&job.problem, job.seed, termination);
    times.planning = clock.elapsed();
    let (trajectory, final_check) = timed_and_checked(job, &outcome, termination, &mut times);
    let summary = outcome.summary(job.problem.checker().obstacles());
    let (status, message) = verdict(&outcome, summary, &trajectory, final_check.as_ref());
    let rows = path_rows(&job.problem, &outcome.path, max_path_rows);
    PlanResult {
        status,
        message,
        outcome,
        rows,
        trajectory,
        final_check,
        times,
    }
}

/// Times a reached plan and runs the final check on it, recording each stage's time.
fn timed_and_checked(
    job: &PlanJob,
    outcome: &Outcome,
    termination: &Termination,
    times: &mut StageTimes,
) -> (Result<TimedPath, String>, Option<CheckRun>) {
    if outcome.status != Status::Reached {
        let reason = format!(
            "no trajectory: the plan ended with status {}",
            outcome.status.as_str()
        );
        return (Err(reason), None);
    }
    let problem = &job.problem;
    let clock = Instant::now();
    let waypoints = job
        .trajectory
        .validate()
        .map_err(TrajectoryError::from)
        .and_then(|()| {
            if outcome.is_shortened() {
                return Ok(outcome.path.clone());
            }
            Ok(simplify_seeded(
                &outcome.path,
                problem.checker(),
                &problem.envelope(),
                job.seed,
                termination,
            )?)
        });
    times.shortcut = clock.elapsed();
    let clock = Instant::now();
    let timed =
        waypoints.and_then(|w| TimedPath::time(&w, &problem.robot().limits, &job.trajectory));
    times.timing = clock.elapsed();
    match timed {
        Ok(timed) => {
            let (trajectory, check) = checked(problem, timed, termination);
            times.final_check = check.as_ref().map_or(Duration::ZERO, |run| run.time);
            (trajectory, check)
        }
        Err(e) => (Err(format!("no trajectory: {e}")), None),
    }
}

/// The final check of `timed`: the trajectory when it passes, or why it cannot be returned.
fn checked(
    problem: &PlanningProblem,
    timed: TimedPath,
    termination: &Termination,
) -> (Result<TimedPath, String>, Option<CheckRun>) {
    let started = termination.elapsed();
    let check = final_check(
        &timed.trajectory,
        problem.checker(),
        &problem.robot().limits,
    );
    let time = termination.elapsed().saturating_sub(started);
    let trajectory = match &check.failure {
        None => Ok(timed),
        Some(failure) => Err(format!(
            "no trajectory: the final check failed at {} ({} profile)",
            failure.describe(problem.checker().obstacles()),
            problem.robot().name
        )),
    };
    (trajectory, Some(CheckRun { check, time }))
}

/// The status and message of a plan: the planner's, unless its trajectory failed the final
/// check, which is never reported as success.
fn verdict(
    outcome: &Outcome,
    summary: String,
    trajectory: &Result<TimedPath, String>,
    final_check: Option<&CheckRun>,
) -> (Status, String) {
    let failed = final_check.is_some_and(|run| run.check.failure.is_some());
    match trajectory {
        Err(reason) if failed => (Status::FinalCheckFailed, format!("{summary}; {reason}")),
        _ => (outcome.status, summary),
    }
}

/// Keeps at most `max_rows` rows, evenly spread (row `k * last / (kept - 1)` for the k-th
/// kept row), always the first and the last.
pub fn thin_path(path: &[JointVector], max_rows: usize) -> Vec<JointVector> {
    if path.len() <= max_rows.max(2) {
        return path.to_vec();
    }
    let keep = max_rows.max(2);
    let last = path.len() - 1;
    (0..keep).map(|k| path[k * last / (keep - 1)]).collect()
}

/// The thinned path with the distance to the goal and the box clearance at each row.
fn path_rows(problem: &PlanningProblem, path: &[JointVector], max_rows: usize) -> Vec<PathRow> {
    let checker = problem.checker();
    thin_path(path, max_rows)
        .into_iter()
        .map(|q| {
            let arm = forward_kinematics(&q);
            let clearance = arm_clearance(&arm, checker.obstacles(), checker.link_model());
            PathRow {
                q,
                distance_to_goal: (q - problem.goal()).norm(),
                clearance: clearance.map(|c| c.distance),
            }
        })
        .collect()
}

/// The map1 course pair with the defaults of a request (`auto`, capsules, seed 1): the job
/// the pipeline's and the experiment cells' tests run.
#[cfg(test)]
pub(crate) fn map1_job() -> PlanJob {
    use crate::collision::LinkModel;
    use crate::planner::PlannerChoice;
    use crate::planner::apf::ApfParams;
    use crate::planner::rrt::RrtParams;
    use crate::robot::RobotProfile;
    use crate::scene::{COURSE_PAIRS, builtin_map};

    let pair = COURSE_PAIRS.iter().find(|p| p.name == "map1-demo").unwrap();
    let problem = PlanningProblem::new(
        RobotProfile::panda(),
        builtin_map("map1").unwrap().scene(),
        LinkModel::CAPSULES,
        JointVector::from(pair.start),
        JointVector::from(pair.goal),
    )
    .unwrap();
    let planner = Planner::new(
        PlannerChoice::Auto,
        ApfParams::default(),
        RrtParams::default(),
    )
    .unwrap();
    PlanJob {
        problem,
        planner,
        seed: 1,
        timeout: Duration::from_secs(5),
        trajectory: TrajectoryOptions::default(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::Hazard;
    use crate::planner::PlannerChoice;
    use crate::planner::apf::ApfParams;
    use crate::planner::rrt::RrtParams;
    use crate::scene::Scene;
    use crate::time_law::MotionLimits;
    use crate::trajectory::Trajectory;
    use crate::trajectory::final_check::Violation;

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
    fn long_paths_keep_the_first_and_last_rows() {
        let thinned = thin_path(&path(1001), 11);
        assert_eq!(thinned.len(), 11);
        assert_eq!(thinned[0][0], 0.0);
        assert_eq!(thinned[10][0], 1000.0);
        assert_eq!(thinned[5][0], 500.0);
    }

    #[test]
    fn a_trajectory_failing_the_final_check_is_never_reported_as_reached() {
        // The planner goes around map1's plate; the straight motion crosses it (notes §5).
        let job = map1_job();
        let result = run(&job, &Termination::unbounded(), 1000);
        assert_eq!(result.status, Status::Reached, "{}", result.message);
        assert!(result.final_check.as_ref().unwrap().check.passed());
        assert!(result.trajectory.is_ok());

        let problem = &job.problem;
        let limits = MotionLimits::streaming(&problem.robot().limits);
        let trajectory = Trajectory::new(&[problem.start(), problem.goal()], &limits);
        let straight = TimedPath {
            trajectory,
            sampled: None,
        };
        let (trajectory, check) = checked(problem, straight, &Termination::unbounded());
        let summary = result.outcome.summary(problem.checker().obstacles());
        let (status, message) = verdict(&result.outcome, summary, &trajectory, check.as_ref());
        assert_eq!(status, Status::FinalCheckFailed);
        assert!(
            message.contains("the final check failed at sample"),
            "{message}"
        );
        assert!(trajectory.is_err());
        let failure = check.unwrap().check.failure.unwrap();
        assert!(
            matches!(failure.violation, Violation::Collision(Hazard::Box(c)) if c.obstacle == 0),
            "{}",
            failure.describe(problem.checker().obstacles())
        );
    }

    #[test]
    fn each_stage_of_a_reached_plan_is_timed_within_the_whole() {
        let job = map1_job();
        let clock = Instant::now();
        let result = run(&job, &Termination::unbounded(), 10);
        let whole = clock.elapsed();
        let times = result.times;
        assert!(times.planning > Duration::ZERO, "{times:?}");
        assert!(times.timing > Duration::ZERO, "{times:?}");
        assert_eq!(times.final_check, result.final_check.unwrap().time);
        assert!(times.final_check > Duration::ZERO);
        let stages = times.planning + times.shortcut + times.timing + times.final_check;
        assert!(stages <= whole, "{times:?} in {whole:?}");
    }

    #[test]
    fn every_path_is_shortened_once() {
        // RRT-Connect shortened its path itself: the pipeline times it as it is.
        let job = map1_job();
        let result = run(&job, &Termination::unbounded(), 10);
        assert!(result.outcome.is_shortened());
        let waypoints = result.trajectory.as_ref().unwrap().trajectory.waypoints();
        assert_eq!(waypoints, result.outcome.path.as_slice());

        // The field's dense chain of steps is shortened by the pipeline.
        let field = PlanJob {
            planner: Planner::new(
                PlannerChoice::Apf,
                ApfParams::default(),
                RrtParams::default(),
            )
            .unwrap(),
            problem: PlanningProblem::new(
                job.problem.robot().clone(),
                Scene::new(Vec::new()),
                job.problem.checker().link_model(),
                job.problem.start(),
                job.problem.start() + JointVector::from_element(0.1),
            )
            .unwrap(),
            ..job
        };
        let result = run(&field, &Termination::unbounded(), 10);
        assert_eq!(result.status, Status::Reached, "{}", result.message);
        assert!(!result.outcome.is_shortened());
        let waypoints = result.trajectory.as_ref().unwrap().trajectory.waypoints();
        assert!(waypoints.len() < result.outcome.path.len(), "{waypoints:?}");
        assert_eq!(waypoints.first(), result.outcome.path.first());
        assert_eq!(waypoints.last(), result.outcome.path.last());
    }

    #[test]
    fn rows_measure_the_goal_distance_and_the_box_clearance() {
        let job = map1_job();
        let result = run(&job, &Termination::unbounded(), 3);
        assert!(result.outcome.path.len() > 3, "the rows are thinned");
        assert_eq!(result.rows.len(), 3);
        let last = result.rows.last().unwrap();
        assert_eq!(last.q, job.problem.goal());
        assert_eq!(last.distance_to_goal, 0.0);
        assert!(result.rows.iter().all(|row| row.clearance.unwrap() > 0.0));
    }
}
