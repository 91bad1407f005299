//! What the Panda enforces on a joint position command stream, with the robot's own error
//! names (Franka's FCI documentation of the joint-space limits; names as libfranka's `getErrorName` spells them).
//!
//! # Behaviour
//! The first command must be the robot's position (it starts at rest). Every command is then
//! held to the rules of [`panda_planner_core::trajectory::command_stream`], the same the
//! service's final check applies: within the joint ranges, the backward-difference velocity
//! within the velocity limits, the change of velocity within the acceleration limits
//! (`velocity_discontinuity`) and the change of acceleration within the jerk limits
//! (`acceleration_discontinuity`). After the final command the robot holds it, so a motion
//! that ends while moving breaks the same limits one cycle later.

use panda_planner_core::robot::{DOF, JointLimits, JointVector};
use panda_planner_core::trajectory::command_stream::{
    CommandStream, HOLD_CYCLES, LimitBreach, Quantity, within,
};
use thiserror::Error;

/// How far (rad) the first command may be from the robot's position.
pub const START_POSE_TOLERANCE: f64 = 1e-6;

/// A motion generator error the robot reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RobotError {
    StartPoseInvalid,
    PositionLimits,
    VelocityLimits,
    VelocityDiscontinuity,
    AccelerationDiscontinuity,
}

impl RobotError {
    /// The robot's name for the error.
    pub fn as_str(self) -> &'static str {
        match self {
            RobotError::StartPoseInvalid => "joint_position_motion_generator_start_pose_invalid",
            RobotError::PositionLimits => "joint_motion_generator_position_limits_violation",
            RobotError::VelocityLimits => "joint_motion_generator_velocity_limits_violation",
            RobotError::VelocityDiscontinuity => "joint_motion_generator_velocity_discontinuity",
            RobotError::AccelerationDiscontinuity => {
                "joint_motion_generator_acceleration_discontinuity"
            }
        }
    }

    /// The error the robot reports for a command that breaks the limit of `quantity`.
    fn of_limit(quantity: Quantity) -> Self {
        match quantity {
            Quantity::Position => RobotError::PositionLimits,
            Quantity::Velocity => RobotError::VelocityLimits,
            Quantity::Acceleration => RobotError::VelocityDiscontinuity,
            Quantity::Jerk => RobotError::AccelerationDiscontinuity,
        }
    }
}

/// A command the robot refuses: which rule, at which command and joint, by how much.
#[derive(Debug, Clone, PartialEq, Error)]
#[error(
    "{}: command {command}, joint {joint}: {quantity} {value} beyond the limit {limit}",
    error.as_str()
)]
pub struct Violation {
    pub error: RobotError,
    /// 0-based index of the command in the motion.
    pub command: u64,
    /// 1-based joint number.
    pub joint: usize,
    pub quantity: &'static str,
    pub value: f64,
    pub limit: f64,
}

impl Violation {
    /// The robot's error for command `command`, which broke a limit as `breach` says.
    fn of_limit(command: u64, breach: LimitBreach) -> Self {
        Violation {
            error: RobotError::of_limit(breach.quantity),
            command,
            joint: breach.joint,
            quantity: breach.quantity.as_str(),
            value: breach.value,
            limit: breach.limit,
        }
    }
}

/// Checks commands one at a time, as the robot receives them.
#[derive(Debug, Clone)]
pub struct MotionMonitor {
    /// The commands accepted so far, as the robot has estimated their motion; before the
    /// first, the robot at rest at its position.
    stream: CommandStream,
    commands: u64,
}

impl MotionMonitor {
    /// A motion starting at rest at `position`.
    pub fn new(limits: JointLimits, position: JointVector) -> Self {
        MotionMonitor {
            stream: CommandStream::at_rest(position, &limits),
            commands: 0,
        }
    }

    /// Commands accepted so far.
    pub fn commands(&self) -> u64 {
        self.commands
    }

    /// Checks and accepts the next command; a refused command is not accepted.
    pub fn command(&mut self, q: &JointVector) -> Result<(), Violation> {
        let index = self.commands;
        if index == 0 {
            let position = self.stream.last();
            for j in 0..DOF {
                let offset = q[j] - position[j];
                if !within(offset, START_POSE_TOLERANCE) {
                    return Err(Violation {
                        error: RobotError::StartPoseInvalid,
                        command: index,
                        joint: j + 1,
                        quantity: "offset from the robot's position",
                        value: offset,
                        limit: START_POSE_TOLERANCE,
                    });
                }
            }
        }
        let mut stream = self.stream;
        stream
            .command(q)
            .map_err(|breach| Violation::of_limit(index, breach))?;
        self.stream = stream;
        self.commands += 1;
        Ok(())
    }

    /// Ends the motion: the robot holds the last command, which must leave the arm at rest.
    pub fn finish(&mut self) -> Result<(), Violation> {
        let last = self.stream.last();
        for _ in 0..HOLD_CYCLES {
            self.command(&last)?;
        }
        self.commands -= HOLD_CYCLES as u64;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use panda_planner_core::robot::RobotProfile;
    use panda_planner_core::time_law::{CONTROL_PERIOD, JerkProfile, Limits1};

    const START: [f64; 7] = [0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0];

    /// The first error the robot reports for `stream` (joint 1's offsets from [`START`]),
    /// finishing the motion after it.
    fn first_error(offsets: impl IntoIterator<Item = f64>) -> Option<RobotError> {
        let start = JointVector::from(START);
        let mut monitor = MotionMonitor::new(RobotProfile::panda().limits, start);
        for offset in offsets {
            let mut q = start;
            q[0] += offset;
            if let Err(v) = monitor.command(&q) {
                return Some(v.error);
            }
        }
        monitor.finish().err().map(|v| v.error)
    }

    /// Joint 1 under constant jerk from rest, one offset per cycle.
    fn constant_jerk(jerk: f64, cycles: usize) -> Vec<f64> {
        (0..=cycles)
            .map(|k| jerk * (k as f64 * CONTROL_PERIOD).powi(3) / 6.0)
            .collect()
    }

    #[test]
    fn holding_still_is_accepted() {
        assert_eq!(first_error([0.0; 10]), None);
    }

    #[test]
    fn a_smooth_motion_within_the_limits_is_accepted() {
        let limits = Limits1 {
            velocity: 2.0,
            acceleration: 14.0,
            jerk: 7000.0,
        };
        let profile = JerkProfile::rest_to_rest(1.0, limits);
        let cycles = (profile.duration() / CONTROL_PERIOD).ceil() as usize;
        assert_eq!(
            first_error((0..=cycles).map(|k| profile.at(k as f64 * CONTROL_PERIOD).position)),
            None
        );
    }

    #[test]
    fn a_first_command_away_from_the_robot_is_an_invalid_start_pose() {
        assert_eq!(first_error([1e-3]), Some(RobotError::StartPoseInvalid));
    }

    #[test]
    fn leaving_the_joint_range_is_a_position_limits_violation() {
        let mut start = JointVector::from(START);
        start[3] = -0.0698; // joint 4's upper limit
        let mut monitor = MotionMonitor::new(RobotProfile::panda().limits, start);
        monitor.command(&start).unwrap();
        let mut beyond = start;
        beyond[3] += 1e-7;
        assert_eq!(
            monitor.command(&beyond).unwrap_err().error,
            RobotError::PositionLimits
        );
    }

    #[test]
    fn a_jerk_above_the_limit_is_an_acceleration_discontinuity() {
        // An 8 µrad step: 8 rad/s² (allowed) reached within one cycle, a jerk of 8000 > 7500.
        assert_eq!(
            first_error([0.0, 8e-6]),
            Some(RobotError::AccelerationDiscontinuity)
        );
    }

    #[test]
    fn an_acceleration_above_the_limit_is_a_velocity_discontinuity() {
        // Jerk 7000 (allowed) held for 4 ms: the acceleration estimate reaches 21 > 15.
        assert_eq!(
            first_error(constant_jerk(7000.0, 5)),
            Some(RobotError::VelocityDiscontinuity)
        );
    }

    #[test]
    fn a_velocity_above_the_limit_is_a_velocity_limits_violation() {
        let limits = Limits1 {
            velocity: 2.5,
            acceleration: 10.0,
            jerk: 5000.0,
        };
        let profile = JerkProfile::rest_to_rest(3.0, limits);
        let cycles = (profile.duration() / CONTROL_PERIOD).ceil() as usize;
        let error =
            first_error((0..=cycles).map(|k| profile.at(k as f64 * CONTROL_PERIOD).position));
        assert_eq!(error, Some(RobotError::VelocityLimits));
    }

    #[test]
    fn ending_while_moving_breaks_the_limits_on_the_hold() {
        let moving = constant_jerk(5000.0, 2);
        assert_eq!(
            first_error(moving),
            Some(RobotError::AccelerationDiscontinuity)
        );
    }

    #[test]
    fn errors_carry_the_robots_names() {
        let names = [
            RobotError::StartPoseInvalid,
            RobotError::PositionLimits,
            RobotError::VelocityLimits,
            RobotError::VelocityDiscontinuity,
            RobotError::AccelerationDiscontinuity,
        ]
        .map(RobotError::as_str);
        assert_eq!(
            names,
            [
                "joint_position_motion_generator_start_pose_invalid",
                "joint_motion_generator_position_limits_violation",
                "joint_motion_generator_velocity_limits_violation",
                "joint_motion_generator_velocity_discontinuity",
                "joint_motion_generator_acceleration_discontinuity",
            ]
        );
    }
}
