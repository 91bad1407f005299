//! A planning problem: robot, scene, link model, start and goal, validated on construction
//! so that a planner only ever sees a start and goal inside the limits and free of contact
//! with the boxes, the floor and the arm itself.
//!
//! The problem owns the one [`ValidityChecker`] of its scene and link model: it is built
//! once, to validate the start and goal, and every stage of the plan (the planners,
//! shortcutting, timing, the final check) asks the same one. The fields are read through
//! accessors, so the checker can never disagree with the scene it was built for.

use super::validity::{Hazard, ValidityChecker};
use crate::catalogue::named_scene;
use crate::collision::self_capsules::SELF_COLLISION_MARGIN;
use crate::collision::{LinkModel, Obstacles};
use crate::robot::{DOF, JointVector, RobotProfile};
use crate::scene::{CoursePair, Scene};
use crate::time_law::MotionLimits;
use thiserror::Error;

/// Why a start or goal cannot be planned from or to. `field` is `"start"` or `"goal"`;
/// joints are reported as the 0-based index `field[i]` and the 1-based joint number.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ProblemError {
    #[error("{field}[{index}] = {value} is not a finite number")]
    NotFinite {
        field: &'static str,
        index: usize,
        value: f64,
    },
    #[error("{field}[{index}] = {value} is below joint {joint}'s lower limit {limit}", joint = index + 1)]
    BelowLimit {
        field: &'static str,
        index: usize,
        value: f64,
        limit: f64,
    },
    #[error("{field}[{index}] = {value} is above joint {joint}'s upper limit {limit}", joint = index + 1)]
    AboveLimit {
        field: &'static str,
        index: usize,
        value: f64,
        limit: f64,
    },
    #[error("course pair {pair:?} names {map:?}, which is not a built-in map")]
    UnknownCourseMap {
        pair: &'static str,
        map: &'static str,
    },
    /// `obstacle` as messages name it: `box 0`, `object "shelf"`, `object 2`.
    #[error("{field} is in collision with {obstacle} (link {link})")]
    InCollision {
        field: &'static str,
        obstacle: String,
        link: String,
    },
    #[error(
        "{field} is in self-collision: Franka's capsules of {first} and {second} overlap by \
         {overlap:.4} m (with the {margin} m margin)",
        overlap = -distance
    )]
    SelfCollision {
        field: &'static str,
        first: &'static str,
        second: &'static str,
        distance: f64,
        margin: f64,
    },
    #[error(
        "{field} is below the floor: link {link} reaches {depth:.4} m below the floor at \
         z = {height} m"
    )]
    BelowFloor {
        field: &'static str,
        link: String,
        height: f64,
        depth: f64,
    },
}

/// A validated planning problem.
#[derive(Debug, Clone)]
pub struct PlanningProblem {
    robot: RobotProfile,
    scene: Scene,
    link_model: LinkModel,
    start: JointVector,
    goal: JointVector,
    checker: ValidityChecker,
}

impl PlanningProblem {
    /// Builds the problem, refusing a start or goal that is not finite, leaves the joint
    /// limits, is in self-collision, reaches the floor or touches a box. The start is
    /// checked first.
    pub fn new(
        robot: RobotProfile,
        scene: Scene,
        link_model: LinkModel,
        start: JointVector,
        goal: JointVector,
    ) -> Result<Self, ProblemError> {
        for (field, q) in [("start", &start), ("goal", &goal)] {
            check_limits(&robot, field, q)?;
        }
        let checker = ValidityChecker::new(&scene, link_model);
        for (field, q) in [("start", &start), ("goal", &goal)] {
            if let Some(contact) = checker.check_state(q).contact() {
                return Err(ProblemError::in_contact(
                    field,
                    contact,
                    checker.obstacles(),
                ));
            }
        }
        Ok(PlanningProblem {
            robot,
            scene,
            link_model,
            start,
            goal,
            checker,
        })
    }

    /// A named pair (a course pair or a lab example's) on its named scene, for the Panda with
    /// the course's segment links.
    pub fn course(pair: &CoursePair) -> Result<Self, ProblemError> {
        let scene =
            named_scene(pair.map)
                .map(|m| m.scene())
                .ok_or(ProblemError::UnknownCourseMap {
                    pair: pair.name,
                    map: pair.map,
                })?;
        PlanningProblem::new(
            RobotProfile::panda(),
            scene,
            LinkModel::default(),
            JointVector::from(pair.start),
            JointVector::from(pair.goal),
        )
    }

    pub fn robot(&self) -> &RobotProfile {
        &self.robot
    }

    /// The robot's full streaming envelope: what the shortcuts weigh a path's time by.
    pub fn envelope(&self) -> MotionLimits {
        MotionLimits::streaming(&self.robot.limits)
    }

    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    pub fn link_model(&self) -> LinkModel {
        self.link_model
    }

    pub fn start(&self) -> JointVector {
        self.start
    }

    pub fn goal(&self) -> JointVector {
        self.goal
    }

    /// The same problem with its checker measuring every step exactly
    /// ([`ValidityChecker::exact_only`]), to compare the two.
    pub fn with_exact_checks(self) -> Self {
        PlanningProblem {
            checker: self.checker.exact_only(),
            ..self
        }
    }

    /// The validity checker of the problem's scene and link model, shared by every stage.
    pub fn checker(&self) -> &ValidityChecker {
        &self.checker
    }
}

impl ProblemError {
    /// The refusal of a start or goal (`field`) that touches `contact` among `obstacles`.
    pub fn in_contact(field: &'static str, contact: Hazard, obstacles: &Obstacles) -> Self {
        match contact {
            Hazard::Box(c) => ProblemError::InCollision {
                field,
                obstacle: obstacles.label(c.obstacle).to_string(),
                link: c.part.name(),
            },
            Hazard::SelfCollision(c) => {
                let (first, second) = c.names();
                ProblemError::SelfCollision {
                    field,
                    first,
                    second,
                    distance: c.distance,
                    margin: SELF_COLLISION_MARGIN,
                }
            }
            Hazard::Floor(c) => ProblemError::BelowFloor {
                field,
                link: c.part.name(),
                height: c.floor_height,
                depth: -c.distance,
            },
        }
    }
}

fn check_limits(
    robot: &RobotProfile,
    field: &'static str,
    q: &JointVector,
) -> Result<(), ProblemError> {
    let limits = &robot.limits;
    for index in 0..DOF {
        let value = q[index];
        if !value.is_finite() {
            return Err(ProblemError::NotFinite {
                field,
                index,
                value,
            });
        }
        if value < limits.lower[index] {
            return Err(ProblemError::BelowLimit {
                field,
                index,
                value,
                limit: limits.lower[index],
            });
        }
        if value > limits.upper[index] {
            return Err(ProblemError::AboveLimit {
                field,
                index,
                value,
                limit: limits.upper[index],
            });
        }
    }
    Ok(())
}
