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
//!
//! # Cost
//! The differences and the limits are taken on two four-lane vectors for the seven joints
//! (`wide`'s `f64x4`, each lane the scalar IEEE operation, so the estimates are the scalar
//! ones to the bit; a test compares them), and the search for which limit breaks first runs
//! only when one does. On the final check of 30 seeded 5-box plans (75,080 commands,
//! callgrind) that took the commands from 19.4 M instructions to 10.6 M.

use crate::robot::{DOF, JointLimits, JointVector};
use crate::time_law::CONTROL_PERIOD;
use wide::f64x4;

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

/// The stream as the robot has received it so far: the limits it is held to, the last
/// command and the velocity and acceleration it estimated there.
#[derive(Debug, Clone, Copy)]
pub struct CommandStream {
    limits: LimitLanes,
    last: Lanes,
    velocity: Lanes,
    acceleration: Lanes,
}

impl CommandStream {
    /// A stream of a robot at rest at `position`, before its first command, held to
    /// `limits`.
    pub fn at_rest(position: JointVector, limits: &JointLimits) -> Self {
        let zero = Lanes::of(&JointVector::zeros());
        CommandStream {
            limits: LimitLanes::of(limits),
            last: Lanes::of(&position),
            velocity: zero,
            acceleration: zero,
        }
    }

    /// The last command received (the robot's position before the first).
    pub fn last(&self) -> JointVector {
        self.last.joints()
    }

    /// Takes `q` as the next command and returns the first limit it breaks. The command is
    /// taken either way; a caller that refuses it keeps a copy of the stream.
    pub fn command(&mut self, q: &JointVector) -> Result<(), LimitBreach> {
        let position = Lanes::of(q);
        let velocity = position.less(&self.last).per_period();
        let acceleration = velocity.less(&self.velocity).per_period();
        let jerk = acceleration.less(&self.acceleration).per_period();
        self.last = position;
        self.velocity = velocity;
        self.acceleration = acceleration;
        if self
            .limits
            .hold_every_joint(&position, [&velocity, &acceleration, &jerk])
        {
            return Ok(());
        }
        let rates = [velocity, acceleration, jerk].map(|lanes| lanes.joints());
        first_breach(q, &rates, &self.limits.joints).map_or(Ok(()), Err)
    }
}

/// Seven joint values on two four-lane vectors (the eighth lane is padding), so that the
/// robot's estimates and their limits are taken four joints per instruction. Each lane does
/// the scalar IEEE operation, so the values are those of the scalar rules to the bit.
#[derive(Debug, Clone, Copy)]
struct Lanes([f64x4; 2]);

impl Lanes {
    /// The joints' values, `pad` in the eighth lane.
    fn padded(value: impl Fn(usize) -> f64, pad: f64) -> Self {
        let lane = |first: usize| {
            f64x4::from(std::array::from_fn::<f64, 4, _>(|k| {
                let joint = first + k;
                if joint < DOF { value(joint) } else { pad }
            }))
        };
        Lanes([lane(0), lane(4)])
    }

    fn of(values: &JointVector) -> Self {
        Lanes::padded(|j| values[j], 0.0)
    }

    fn joints(&self) -> JointVector {
        let (low, high) = (self.0[0].to_array(), self.0[1].to_array());
        JointVector::from_fn(|j, _| if j < 4 { low[j] } else { high[j - 4] })
    }

    fn less(&self, other: &Lanes) -> Lanes {
        Lanes([self.0[0] - other.0[0], self.0[1] - other.0[1]])
    }

    /// The backward difference's rate: divided by the control period.
    fn per_period(&self) -> Lanes {
        let period = f64x4::splat(CONTROL_PERIOD);
        Lanes([self.0[0] / period, self.0[1] / period])
    }
}

/// A profile's limits on lanes: the range's ends (infinite in the padding lane) and the
/// velocity, acceleration and jerk limits (infinite there too), with the limits themselves
/// for naming the one broken.
#[derive(Debug, Clone, Copy)]
struct LimitLanes {
    lower: Lanes,
    upper: Lanes,
    rates: [Lanes; 3],
    joints: JointLimits,
}

impl LimitLanes {
    fn of(limits: &JointLimits) -> Self {
        let lanes = |values: &[f64; DOF], pad: f64| Lanes::padded(|j| values[j], pad);
        LimitLanes {
            lower: lanes(&limits.lower, f64::NEG_INFINITY),
            upper: lanes(&limits.upper, f64::INFINITY),
            rates: [&limits.velocity, &limits.acceleration, &limits.jerk]
                .map(|values| lanes(values, f64::INFINITY)),
            joints: *limits,
        }
    }

    /// Whether every joint's position is in its range and every rate within its limit:
    /// exactly when [`first_breach`] finds nothing (a NaN is never within), decided for all
    /// joints at once.
    fn hold_every_joint(&self, position: &Lanes, rates: [&Lanes; 3]) -> bool {
        (0..2).all(|half| {
            let q = position.0[half];
            let mut within = q.simd_ge(self.lower.0[half]) & q.simd_le(self.upper.0[half]);
            for (rate, limit) in rates.iter().zip(&self.rates) {
                within &= rate.0[half].abs().simd_le(limit.0[half]);
            }
            within.all()
        })
    }
}

/// The first limit of `limits` that the command `q` with the robot's estimates `rates`
/// (velocity, acceleration, jerk) breaks, joint by joint, in the order of the module's rules.
fn first_breach(
    q: &JointVector,
    rates: &[JointVector; 3],
    limits: &JointLimits,
) -> Option<LimitBreach> {
    (0..DOF).find_map(|j| {
        if let Some(limit) = limits.position_bound_broken(j, q[j]) {
            return Some(LimitBreach {
                quantity: Quantity::Position,
                joint: j + 1,
                value: q[j],
                limit,
            });
        }
        let checks = [
            (Quantity::Velocity, rates[0][j], limits.velocity[j]),
            (Quantity::Acceleration, rates[1][j], limits.acceleration[j]),
            (Quantity::Jerk, rates[2][j], limits.jerk[j]),
        ];
        checks
            .into_iter()
            .find(|&(_, value, limit)| !within(value, limit))
            .map(|(quantity, value, limit)| LimitBreach {
                quantity,
                joint: j + 1,
                value,
                limit,
            })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::RobotProfile;
    use rand::{RngExt, SeedableRng};

    const START: [f64; 7] = [0.0, 0.0, 0.0, -1.5, 0.0, 1.5, 0.0];

    /// The first breach of joint 2 commanded to `offsets` from [`START`], then held.
    fn first_breach_of(offsets: &[f64]) -> Option<LimitBreach> {
        let limits = RobotProfile::panda().limits;
        let start = JointVector::from(START);
        let mut stream = CommandStream::at_rest(start, &limits);
        let held = *offsets.last().unwrap_or(&0.0);
        let hold = std::iter::repeat_n(&held, HOLD_CYCLES);
        offsets.iter().chain(hold).find_map(|&offset| {
            let mut q = start;
            q[1] += offset;
            stream.command(&q).err()
        })
    }

    #[test]
    fn nan_is_never_within() {
        assert!(within(-1.0, 1.0) && within(1.0, 1.0));
        assert!(!within(1.0 + 1e-12, 1.0) && !within(f64::NAN, 1.0));
    }

    #[test]
    fn holding_still_breaks_nothing() {
        assert_eq!(first_breach_of(&[0.0; 5]), None);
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
            let breach = first_breach_of(offsets).unwrap();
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
            velocity: Lanes::of(&JointVector::from([0.0, 0.0, 2.1, 0.0, 0.0, 0.0, 0.0])),
            ..CommandStream::at_rest(start, &limits)
        };
        let mut q = start;
        q[2] += 2.2e-3;
        let breach = stream.command(&q).unwrap_err();
        assert_eq!((breach.quantity, breach.joint), (Quantity::Velocity, 3));
        assert_eq!(stream.last(), q);
    }

    #[test]
    fn the_estimates_on_lanes_are_the_scalar_differences_to_the_bit() {
        let limits = RobotProfile::panda().limits;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let start = JointVector::from(START);
        let mut stream = CommandStream::at_rest(start, &limits);
        let (mut last, mut velocity, mut acceleration) =
            (start, JointVector::zeros(), JointVector::zeros());
        for _ in 0..1000 {
            let q = last + JointVector::from_fn(|_, _| rng.random_range(-1e-3..=1e-3));
            let new_velocity = (q - last) / CONTROL_PERIOD;
            let new_acceleration = (new_velocity - velocity) / CONTROL_PERIOD;
            let jerk = (new_acceleration - acceleration) / CONTROL_PERIOD;
            let expected = first_breach(&q, &[new_velocity, new_acceleration, jerk], &limits);
            assert_eq!(stream.command(&q).err(), expected);
            (last, velocity, acceleration) = (q, new_velocity, new_acceleration);
            let bits = |v: JointVector| v.map(f64::to_bits);
            assert_eq!(bits(stream.last()), bits(last));
            assert_eq!(bits(stream.velocity.joints()), bits(velocity));
            assert_eq!(bits(stream.acceleration.joints()), bits(acceleration));
        }
    }

    #[test]
    fn the_all_joints_test_agrees_with_the_search_for_the_first_breach() {
        let limits = RobotProfile::panda().limits;
        let lanes = LimitLanes::of(&limits);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        // Each value drawn around its limits (now and then NaN), so that every rule is
        // broken on its own and in company.
        let mut near = |lower: &[f64; DOF], upper: &[f64; DOF]| {
            JointVector::from_fn(|j, _| {
                let width = upper[j] - lower[j];
                if rng.random_bool(0.02) {
                    f64::NAN
                } else {
                    rng.random_range(lower[j] - 0.02 * width..=upper[j] + 0.02 * width)
                }
            })
        };
        let negated = |values: &[f64; DOF]| values.map(|v| -v);
        let (mut held, mut broken) = (0, 0);
        for _ in 0..20_000 {
            let q = near(&limits.lower, &limits.upper);
            let rates = [&limits.velocity, &limits.acceleration, &limits.jerk]
                .map(|limit| near(&negated(limit), limit));
            let rate_lanes = rates.map(|rate| Lanes::of(&rate));
            let all_held = lanes.hold_every_joint(&Lanes::of(&q), rate_lanes.each_ref());
            assert_eq!(
                all_held,
                first_breach(&q, &rates, &limits).is_none(),
                "{q:?} {rates:?}"
            );
            (held, broken) = if all_held {
                (held + 1, broken)
            } else {
                (held, broken + 1)
            };
        }
        assert!(held > 100 && broken > 100, "{held} held, {broken} broken");
        // The limits themselves hold.
        let at_limits = [
            JointVector::from(limits.velocity),
            -JointVector::from(limits.acceleration),
            JointVector::from(limits.jerk),
        ]
        .map(|r| Lanes::of(&r));
        let upper = Lanes::of(&JointVector::from(limits.upper));
        assert!(lanes.hold_every_joint(&upper, at_limits.each_ref()));
    }
}
