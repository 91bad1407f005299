//! The robot: the Panda's geometry as the MEAM 520 course defines it, its limits, and the
//! forward kinematics and Jacobians of the planner's control points.
//!
//! Everything here is pure arithmetic on fixed-size nalgebra types, so the planner's hot loop
//! can call it without allocating.

pub mod handout;
pub mod kinematics;
pub mod link_frames;
pub mod link_sweep;
pub mod panda;
pub mod sin_cos;

pub use handout::HANDOUT_POSE;
pub use kinematics::{ArmState, forward_kinematics};
pub use panda::{
    CONTROL_POINT_COUNT, CONTROL_POINT_NAMES, ControlPoint, DOF, JointLimits, JointVector, LINKS,
    Link, RobotProfile,
};
