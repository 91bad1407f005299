//! The time law: how long the robot takes along a straight joint-space segment, from rest to
//! rest, under its velocity, acceleration and jerk limits. The trajectory stage times every
//! segment of a path with it ([`crate::trajectory`]), the shortcuts of [`crate::planner`]
//! weigh a path by it, and the robot client brakes with it; it depends on the robot's limits
//! alone, so each of those layers can use it without the others.
//!
//! [`envelope`] is the robot's limits less the margins a command stream keeps, [`jerk_profile`]
//! the 1-D motions under such limits, and [`segment`] one straight segment's profile.

pub mod envelope;
pub mod jerk_profile;
pub mod segment;

pub use envelope::{CONTROL_PERIOD, MotionLimits, Scaling};
pub use jerk_profile::{JerkProfile, Kinematics1, Limits1, PhaseError, PhaseSpec};
pub use segment::{limits_along, segment_duration, segment_profile};
