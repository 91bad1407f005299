//! The Panda's constants: the course's standard-DH table, joint-centre offsets, the two
//! virtual hand points, the link segments checked for collision, and Franka's joint limits.
//!
//! Sources: the MEAM 520 Lab 4 course's standard-DH geometry and its expanded forward
//! kinematics' virtual hand points, the joint-space limits of Franka's FCI documentation for
//! the Panda, and Franka's FR3 limits (see [`RobotProfile::fr3`]).

use nalgebra::{SVector, Vector3};

/// Degrees of freedom of the arm.
pub const DOF: usize = 7;

/// A joint configuration in radians, joint 1 first.
pub type JointVector = SVector<f64, DOF>;

/// Number of control points the potential field acts on: 7 joint centres, 2 virtual hand
/// points, and the end effector.
pub const CONTROL_POINT_COUNT: usize = 10;

/// Index of a control point in [`CONTROL_POINT_NAMES`] order.
pub type ControlPoint = usize;

/// Names of the control points, in the order every per-point array uses.
pub const CONTROL_POINT_NAMES: [&str; CONTROL_POINT_COUNT] = [
    "joint1",
    "joint2",
    "joint3",
    "joint4",
    "joint5",
    "joint6",
    "joint7",
    "hand_left",
    "hand_right",
    "end_effector",
];

/// One row of the standard DH table: `A = RotZ(θ) TransZ(d) TransX(a) RotX(α)`.
///
/// α is always 0 or ±π/2 on the Panda, so it is stored as its exact sine and cosine.
#[derive(Debug, Clone, Copy)]
pub struct DhRow {
    pub a: f64,
    pub d: f64,
    pub sin_alpha: f64,
    pub cos_alpha: f64,
    /// Added to the joint angle: θ = q + theta_offset.
    pub theta_offset: f64,
}

/// The course's standard-DH table (notes §2b); row 7 carries the 0.21 m end effector and the
/// hand's −π/4 rotation.
pub const DH: [DhRow; DOF] = [
    DhRow {
        a: 0.0,
        d: 0.333,
        sin_alpha: -1.0,
        cos_alpha: 0.0,
        theta_offset: 0.0,
    },
    DhRow {
        a: 0.0,
        d: 0.0,
        sin_alpha: 1.0,
        cos_alpha: 0.0,
        theta_offset: 0.0,
    },
    DhRow {
        a: 0.0825,
        d: 0.316,
        sin_alpha: 1.0,
        cos_alpha: 0.0,
        theta_offset: 0.0,
    },
    DhRow {
        a: -0.0825,
        d: 0.0,
        sin_alpha: -1.0,
        cos_alpha: 0.0,
        theta_offset: 0.0,
    },
    DhRow {
        a: 0.0,
        d: 0.384,
        sin_alpha: 1.0,
        cos_alpha: 0.0,
        theta_offset: 0.0,
    },
    DhRow {
        a: 0.088,
        d: 0.0,
        sin_alpha: 1.0,
        cos_alpha: 0.0,
        theta_offset: 0.0,
    },
    DhRow {
        a: 0.0,
        d: 0.21,
        sin_alpha: 0.0,
        cos_alpha: 1.0,
        theta_offset: -std::f64::consts::FRAC_PI_4,
    },
];

/// Where a control point sits: fixed in DH frame `frame` (0 = base) at `offset`, expressed in
/// that frame. A point fixed in frame k moves with joints 1..=k only.
#[derive(Debug, Clone, Copy)]
pub struct PointMount {
    pub frame: usize,
    pub offset: Vector3<f64>,
}

const fn mount(frame: usize, x: f64, y: f64, z: f64) -> PointMount {
    PointMount {
        frame,
        offset: Vector3::new(x, y, z),
    }
}

/// The control points' mounts (notes §2b joint-centre offsets along each joint's axis, §2d
/// hand points at (0, ±0.1, −0.105) in the end-effector frame).
pub const MOUNTS: [PointMount; CONTROL_POINT_COUNT] = [
    mount(0, 0.0, 0.0, 0.141),
    mount(1, 0.0, 0.0, 0.0),
    mount(2, 0.0, 0.0, 0.195),
    mount(3, 0.0, 0.0, 0.0),
    mount(4, 0.0, 0.0, 0.125),
    mount(5, 0.0, 0.0, -0.015),
    mount(6, 0.0, 0.0, 0.051),
    mount(7, 0.0, 0.1, -0.105),
    mount(7, 0.0, -0.1, -0.105),
    mount(7, 0.0, 0.0, 0.0),
];

/// A straight link segment between two control points, checked against obstacles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Link {
    pub from: ControlPoint,
    pub to: ControlPoint,
}

impl Link {
    /// A readable name such as `joint4-joint5`.
    pub fn name(&self) -> String {
        format!(
            "{}-{}",
            CONTROL_POINT_NAMES[self.from], CONTROL_POINT_NAMES[self.to]
        )
    }
}

/// The arm's collision segments: the course's seven links between consecutive joint centres
/// and the end effector, plus the bar across the hand between the two virtual points.
pub const LINKS: [Link; 8] = [
    Link { from: 0, to: 1 },
    Link { from: 1, to: 2 },
    Link { from: 2, to: 3 },
    Link { from: 3, to: 4 },
    Link { from: 4, to: 5 },
    Link { from: 5, to: 6 },
    Link { from: 6, to: 9 },
    Link { from: 7, to: 8 },
];

/// Per-joint limits the robot enforces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointLimits {
    pub lower: [f64; DOF],
    pub upper: [f64; DOF],
    /// rad/s
    pub velocity: [f64; DOF],
    /// rad/s²
    pub acceleration: [f64; DOF],
    /// rad/s³
    pub jerk: [f64; DOF],
}

impl JointLimits {
    /// The bound of joint `j` (0-based) that `value` lies beyond, or `None` inside the range.
    /// NaN lies beyond the upper bound, so it never passes.
    pub fn position_bound_broken(&self, j: usize, value: f64) -> Option<f64> {
        if value < self.lower[j] {
            Some(self.lower[j])
        } else if value > self.upper[j] || value.is_nan() {
            Some(self.upper[j])
        } else {
            None
        }
    }

    /// Clamps every joint into its position range.
    pub fn clamp(&self, q: &mut JointVector) {
        for j in 0..DOF {
            q[j] = q[j].clamp(self.lower[j], self.upper[j]);
        }
    }
}

/// A robot the service can plan for: its name and its limits. Both profiles share the
/// course's Panda geometry and Franka's self-collision capsules: Franka builds the FR3's
/// description from the same `franka_robot` and `franka_arm` macros as the Panda's, with the
/// same joint origins and capsules and only its own `joint_limits.yaml`
/// (frankaemika/franka_ros, `franka_description/robots/fr3/fr3.urdf.xacro` @ 15d3c01), so
/// the FR3 has the Panda's kinematics and differs in its limits.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotProfile {
    pub name: &'static str,
    pub limits: JointLimits,
}

impl RobotProfile {
    /// The names of every profile, the default first.
    pub const NAMES: [&'static str; 2] = ["panda", "fr3"];

    /// The Franka Emika Panda with the joint-space limits of Franka's FCI documentation.
    pub fn panda() -> Self {
        RobotProfile {
            name: "panda",
            limits: JointLimits {
                lower: [
                    -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973,
                ],
                upper: [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973],
                velocity: [2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100],
                acceleration: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0],
                jerk: [7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0],
            },
        }
    }

    /// Franka Research 3 with Franka's position-independent, conservative joint limits.
    ///
    /// Franka's "Limits for Franka Research 3" (FCI documentation, control parameters)
    /// gives position-dependent velocity limits (what libfranka's
    /// `computeUpperLimitsJointVelocity` implements) and, for planners that need fixed
    /// numbers, a conservative table that holds everywhere in the range; this is that table,
    /// as `franka_description` ships it (frankaemika/franka_ros,
    /// `franka_description/robots/fr3/joint_limits.yaml` @ 2a7414e: positions and
    /// velocities), with the FR3's acceleration of 10 rad/s² and jerk of 5000 rad/s³ on every
    /// joint (`kMaxJointAcceleration` and `kMaxJointJerk` of libfranka's FR3
    /// `include/franka/rate_limiting.h`, whose position-dependent velocity limits cite the
    /// same FCI page). Joint 6's range is [0.8521, 4.2094], not the Panda's [−0.0175, 3.7525].
    pub fn fr3() -> Self {
        RobotProfile {
            name: "fr3",
            limits: JointLimits {
                lower: [-2.3093, -1.5133, -2.4937, -2.7478, -2.4800, 0.8521, -2.6895],
                upper: [2.3093, 1.5133, 2.4937, -0.4461, 2.4800, 4.2094, 2.6895],
                velocity: [2.0, 1.0, 1.5, 1.25, 3.0, 1.5, 3.0],
                acceleration: [10.0; DOF],
                jerk: [5000.0; DOF],
            },
        }
    }

    /// Every profile, the default first.
    pub fn all() -> [RobotProfile; 2] {
        [RobotProfile::panda(), RobotProfile::fr3()]
    }

    /// The profile with this name, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        RobotProfile::all().into_iter().find(|p| p.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_are_found_by_name_and_keep_their_ranges_ordered() {
        for name in RobotProfile::NAMES {
            let profile = RobotProfile::from_name(name).unwrap();
            assert_eq!(profile.name, name);
            let l = &profile.limits;
            assert!((0..DOF).all(|j| l.lower[j] < l.upper[j] && l.velocity[j] > 0.0));
        }
        assert_eq!(RobotProfile::from_name("ur5"), None);
        assert_eq!(RobotProfile::fr3().limits.lower[5], 0.8521);
    }

    #[test]
    fn a_broken_position_bound_is_named_and_the_bounds_themselves_pass() {
        let limits = RobotProfile::fr3().limits;
        assert_eq!(limits.position_bound_broken(5, 0.8521), None);
        assert_eq!(limits.position_bound_broken(5, 4.2094), None);
        assert_eq!(limits.position_bound_broken(5, 0.85), Some(0.8521));
        assert_eq!(limits.position_bound_broken(5, 4.3), Some(4.2094));
        assert_eq!(limits.position_bound_broken(5, f64::NAN), Some(4.2094));
    }
}
