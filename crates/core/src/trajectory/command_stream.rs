//! The rules a 1 kHz joint position command stream must obey, as the robot checks them
//! (Franka's FCI documentation of the joint-space limits): every command within the joint ranges, and the robot's own
//! estimates of velocity, acceleration and jerk within their limits.
//!
//! # Behaviour
//! The robot differentiates the commanded positions by backward differences at
//! [`CONTROL_PERIOD`], starting at rest: before the first command its previous velocity and
//! acceleration are zero. A command is checked joint by joint, joint 1 first, and for each
//! joint position, velocity, acceleration and jerk in that order; the first limit broken is
//! the one reported. After the last command the robot holds it for [`HOLD_CYCLES`] cycles,
//! so a motion that ends while moving breaks a limit there.
//!
//! The final check runs these rules over a trajectory's 1 ms samples and the simulated
//! Panda's motion monitor runs them command by command; both use this module, so what the
//! service checks is what the simulator (and the robot) enforces.

use crate::robot::{DOF, JointLimits, JointVector};
use crate::time_law::CONTROL_PERIOD;

/// Cycles the robot holds the last command after a motion: enough for the jerk of the hold
/// to show.
pub const HOLD_CYCLES: usize = 3;

/// Whether |value| ≤ limit; a NaN is never within.
pub fn within(value: f64, limit: f64) -> bool {
    value.abs() <= limit
}

/// A limited quantity of one joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    Position,
    Velocity,
    Acceleration,
    Jerk,
}

impl Quantity {
    pub fn as_str(self) -> &'static str {
        match self {
            Quantity::Position => "position",
            Quantity::Velocity => "velocity",
            Quantity::Acceleration => "acceleration",
            Quantity::Jerk => "jerk",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Position => "rad",
            Quantity::Velocity => "rad/s",
            Quantity::Acceleration => "rad/s²",
            Quantity::Jerk => "rad/s³",
        }
    }
}

/// A limit a command breaks: which quantity of which joint (1-based), its value, and the
/// limit (for a position, the bound of the range it left).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitBreach {
    pub quantity: Quantity,
    pub joint: usize,
    pub value: f64,
    pub limit: f64,
}

/// The stream as the robot has received it so far: the last command and the velocity and
/// acceleration it estimated there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandStream {
    last: JointVector,
    velocity: JointVector,
    acceleration: JointVector,
}

impl CommandStream {
    /// A stream of a robot at rest at `position`, before its first command.
    pub fn at_rest(position: JointVector) -> Self {
        CommandStream {
            last: position,
            velocity: JointVector::zeros(),
            acceleration: JointVector::zeros(),
        }
    }

    /// The last command received (the robot's position before the first).
    pub fn last(&self) -> JointVector {
        self.last
    }

    /// Takes `q` as the next command and returns the first limit of `limits` it breaks. The
    /// command is taken either way; a caller that refuses it keeps a copy of the stream.
    pub fn command(&mut self, q: &JointVector, limits: &JointLimits) -> Result<(), LimitBreach> {
        let velocity = (q - self.last) / CONTROL_PERIOD;
        let acceleration = (velocity - self.velocity) / CONTROL_PERIOD;
        let jerk = (acceleration - self.acceleration) / CONTROL_PERIOD;
        *self = CommandStream {
            last: *q,
            velocity,
            acceleration,
        };
        for j in 0..DOF {
            if let Some(limit) = limits.position_bound_broken(j, q[j]) {
                return Err(LimitBreach {
                    quantity: Quantity::Position,
                    joint: j + 1,
                    value: q[j],
                    limit,
                });
            }
            let rates = [
                (Quantity::Velocity, velocity[j], limits.velocity[j]),
                (
                    Quantity::Acceleration,
                    acceleration[j],
                    limits.acceleration[j],
                ),
                (Quantity::Jerk, jerk[j], limits.jerk[j]),
            ];
            for (quantity, value, limit) in rates {
                if !within(value, limit) {
                    return Err(LimitBreach {
                        quantity,
                        joint: j + 1,
                        value,
                        limit,
                    });
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::RobotProfile;

    const START: [f64; 7] = [0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0];

    /// The first breach of joint 2 commanded to `offsets` from [`START`], then held.
    fn first_breach(offsets: &[f64]) -> Option<LimitBreach> {
        let limits = RobotProfile::panda().limits;
        let start = JointVector::from(START);
        let mut stream = CommandStream::at_rest(start);
        let held = *offsets.last().unwrap_or(&0.0);
        let hold = std::iter::repeat_n(&held, HOLD_CYCLES);
        offsets.iter().chain(hold).find_map(|&offset| {
            let mut q = start;
            q[1] += offset;
            stream.command(&q, &limits).err()
        })
    }

    #[test]
    fn nan_is_never_within() {
        assert!(within(-1.0, 1.0) && within(1.0, 1.0));
        assert!(!within(1.0 + 1e-12, 1.0) && !within(f64::NAN, 1.0));
    }

    #[test]
    fn holding_still_breaks_nothing() {
        assert_eq!(first_breach(&[0.0; 5]), None);
    }

    #[test]
    fn each_rule_names_its_quantity_and_joint() {
        // Joint 2's limits: range ±1.7628 rad, 7.5 rad/s², 3750 rad/s³.
        let cases: [(&[f64], Quantity); 3] = [
            (&[1.8], Quantity::Position),
            // A 3 µrad step: jerk 3000 (allowed), then -6000 when the hold stops it.
            (&[3e-6], Quantity::Jerk),
            // Jerk 3000 from rest for 3 ms reaches 9.5 mrad/s; stopping that in one cycle
            // on the hold is an acceleration of -9.5 rad/s².
            (&[0.5e-6, 4e-6, 13.5e-6], Quantity::Acceleration),
        ];
        for (offsets, quantity) in cases {
            let breach = first_breach(offsets).unwrap();
            assert_eq!(
                (breach.quantity, breach.joint),
                (quantity, 2),
                "{offsets:?}"
            );
        }
    }

    #[test]
    fn a_velocity_above_the_limit_is_a_velocity_breach() {
        let limits = RobotProfile::panda().limits;
        let start = JointVector::from(START);
        // A stream already moving joint 3 at 2.1 rad/s, then one cycle at 2.2 rad/s.
        let mut stream = CommandStream {
            last: start,
            velocity: JointVector::from([0.0, 0.0, 2.1, 0.0, 0.0, 0.0, 0.0]),
            acceleration: JointVector::zeros(),
        };
        let mut q = start;
        q[2] += 2.2e-3;
        let breach = stream.command(&q, &limits).unwrap_err();
        assert_eq!((breach.quantity, breach.joint), (Quantity::Velocity, 3));
        assert_eq!(stream.last(), q);
    }
}
