//! The planner a request asks for (`apf`, `rrt_connect` or `auto`), the link shape each uses
//! by default, and one entry point that runs the chosen planner.

use super::apf::{ApfParams, ApfPlanner, ParamError};
use super::auto::AutoPlanner;
use super::outcome::Outcome;
use super::problem::PlanningProblem;
use super::rrt::{RrtConnect, RrtParams};
use super::termination::Termination;
use crate::collision::LinkShape;

/// The planner a request asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum PlannerChoice {
    /// The report's artificial potential field, unchanged.
    Apf,
    /// RRT-Connect in joint space, then shortcutting.
    RrtConnect,
    /// The potential field, then RRT-Connect where the field stops short.
    #[default]
    Auto,
}

impl PlannerChoice {
    /// Every choice, in the order the wire contract lists them.
    pub const ALL: [PlannerChoice; 3] = [
        PlannerChoice::Apf,
        PlannerChoice::RrtConnect,
        PlannerChoice::Auto,
    ];

    /// The choice as the wire contract spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            PlannerChoice::Apf => "apf",
            PlannerChoice::RrtConnect => "rrt_connect",
            PlannerChoice::Auto => "auto",
        }
    }

    /// The choice with this wire name, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|choice| choice.as_str() == name)
    }

    /// The link shape used when a request names none: the course's segments for `apf`, which
    /// reproduces the report, and for the planners meant to give a path the robot can follow
    /// the real arm's collision meshes when `meshes_loaded`, else Franka's capsules.
    pub fn default_link_shape(self, meshes_loaded: bool) -> LinkShape {
        match self {
            PlannerChoice::Apf => LinkShape::Segments,
            PlannerChoice::RrtConnect | PlannerChoice::Auto if meshes_loaded => LinkShape::Meshes,
            PlannerChoice::RrtConnect | PlannerChoice::Auto => LinkShape::Capsules,
        }
    }
}

/// A chosen planner with validated parameters. Every plan reports the potential-field
/// parameters it was asked for (the wire contract's effective parameters), so the sampling
/// planner keeps them beside its own.
#[derive(Debug, Clone)]
pub enum Planner {
    Apf(ApfPlanner),
    RrtConnect(RrtConnect, ApfParams),
    Auto(AutoPlanner),
}

impl Planner {
    /// Validates the parameters the choice uses. The potential-field parameters are checked
    /// for every choice, since every outcome reports them.
    pub fn new(choice: PlannerChoice, apf: ApfParams, rrt: RrtParams) -> Result<Self, ParamError> {
        let field = ApfPlanner::new(apf)?;
        Ok(match choice {
            PlannerChoice::Apf => Planner::Apf(field),
            PlannerChoice::RrtConnect => Planner::RrtConnect(RrtConnect::new(rrt)?, apf),
            PlannerChoice::Auto => Planner::Auto(AutoPlanner::new(apf, rrt)?),
        })
    }

    /// The potential-field parameters the plan reports: the request's, within `auto`'s
    /// budget for `auto`.
    pub fn apf_params(&self) -> &ApfParams {
        match self {
            Planner::Apf(apf) => apf.params(),
            Planner::RrtConnect(_, apf) => apf,
            Planner::Auto(auto) => auto.apf_params(),
        }
    }

    pub fn solve(
        &self,
        problem: &PlanningProblem,
        seed: u64,
        termination: &Termination,
    ) -> Outcome {
        match self {
            Planner::Apf(apf) => apf.solve(problem, seed, termination),
            Planner::RrtConnect(rrt, _) => rrt.solve(problem, seed, termination),
            Planner::Auto(auto) => auto.solve(problem, seed, termination),
        }
    }
}
