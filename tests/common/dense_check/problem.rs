//! The dense re-check of a trajectory the core made for a planning problem, for the tests that
//! plan in process: the problem's scene, floor, link model and robot, and the trajectory as the
//! wire would carry it.

use super::arm::Arm;
use super::commands::commands;
use super::world::World;
use super::{DenseCheck, Minimums};
use crate::common::assert_within_robot_limits;
use panda_planner::api::trajectory::TrajectoryReport;
use panda_planner::core::collision::link_model::LinkShape;
use panda_planner::core::planner::PlanningProblem;
use panda_planner::core::trajectory::Trajectory;

/// The dense check of `problem`'s scene, link model and robot.
pub fn problem_check(problem: &PlanningProblem) -> DenseCheck {
    let model = problem.link_model();
    let arm = match (model.shape(), model.meshes()) {
        (LinkShape::Meshes, Some(meshes)) => Arm::meshes(meshes, model.margin()),
        (shape, _) => Arm::capsules(shape, model.margin()),
    };
    let scene = problem.scene();
    let world = World::new(scene, scene.floor.map(|floor| floor.height()));
    DenseCheck::new(world, arm, problem.robot().limits)
}

/// Re-checks `trajectory`, made for `problem`: its 1 ms commands, its limits and its
/// segments; panics naming `label` and what failed. The smallest clearances over the
/// commands.
pub fn recheck_trajectory(
    label: &str,
    problem: &PlanningProblem,
    trajectory: &Trajectory,
) -> Minimums {
    let check = problem_check(problem);
    let report = TrajectoryReport::new(trajectory, None);
    let samples = commands(&report);
    let minimums = check
        .check_samples(&samples)
        .unwrap_or_else(|finding| panic!("{label}: dense re-check: {finding}"));
    assert_within_robot_limits(label, &samples, &check.limits);
    check
        .check_segments(trajectory.waypoints())
        .unwrap_or_else(|finding| panic!("{label}: dense re-check: {finding}"));
    minimums
}
