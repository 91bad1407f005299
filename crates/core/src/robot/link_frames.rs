//! The frames of Franka's own link description, in which Franka publishes the coarse
//! capsules of the robot's internal self-collision model.
//!
//! # Behaviour
//! [`link_frames`] chains the joint origins of `franka_description` (frankaemika/franka_ros,
//! `franka_description/robots/common/franka_arm.xacro` @ b2a62ff): link `i` is link `i − 1`
//! moved by joint `i`'s fixed origin (a translation, then a rotation about x) and turned by
//! `q_i` about its z axis; the hand is the flange (`link8`, 0.107 m along link 7's z axis)
//! turned by −π/4 about z (`franka_robot.xacro`). These are the modified-DH frames of the same
//! arm the course describes in standard DH, so the two chains agree (the course's joint
//! centres lie on these frames' z axes; `tests/self_collision.rs` checks it).
//!
//! # Cost
//! Seven rotation products and translations on the stack.

use super::panda::{DOF, JointVector};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

/// Franka's links carrying self-collision capsules: `link0` (the base) to `link7`, and the
/// hand.
pub const FRANKA_LINK_COUNT: usize = 9;

/// The links' names as `franka_description` spells them (without the `panda_` prefix).
pub const FRANKA_LINK_NAMES: [&str; FRANKA_LINK_COUNT] = [
    "link0", "link1", "link2", "link3", "link4", "link5", "link6", "link7", "hand",
];

/// Index of the hand in [`FRANKA_LINK_NAMES`].
pub const HAND: usize = 8;

/// A joint's fixed origin in its parent link: translate by `xyz`, then rotate by `roll`
/// about x (every Panda joint origin has zero pitch and yaw).
#[derive(Debug, Clone, Copy)]
struct JointOrigin {
    xyz: [f64; 3],
    roll: f64,
}

const fn origin(x: f64, y: f64, z: f64, roll: f64) -> JointOrigin {
    JointOrigin {
        xyz: [x, y, z],
        roll,
    }
}

/// `franka_arm.xacro`'s `<origin>` of joints 1 to 7.
const JOINT_ORIGINS: [JointOrigin; DOF] = [
    origin(0.0, 0.0, 0.333, 0.0),
    origin(0.0, 0.0, 0.0, -FRAC_PI_2),
    origin(0.0, -0.316, 0.0, FRAC_PI_2),
    origin(0.0825, 0.0, 0.0, FRAC_PI_2),
    origin(-0.0825, 0.384, 0.0, -FRAC_PI_2),
    origin(0.0, 0.0, 0.0, FRAC_PI_2),
    origin(0.088, 0.0, 0.0, FRAC_PI_2),
];

/// The flange (`link8`) along link 7's z axis, metres.
pub const FLANGE_OFFSET: f64 = 0.107;

/// The hand's rotation about the flange's z axis (`franka_robot.xacro`: `rpy="0 0 -pi/4"`).
const HAND_YAW: f64 = -FRAC_PI_4;

/// Every Franka link frame at one configuration, in the base frame.
#[derive(Debug, Clone, Copy)]
pub struct LinkFrames {
    pub rotations: [Matrix3<f64>; FRANKA_LINK_COUNT],
    pub origins: [Vector3<f64>; FRANKA_LINK_COUNT],
}

impl LinkFrames {
    /// A point given in link `link`'s frame, in the base frame.
    #[inline]
    pub fn to_base(&self, link: usize, local: &Vector3<f64>) -> Vector3<f64> {
        self.origins[link] + self.rotations[link] * local
    }
}

/// A rotation about z by `angle`.
pub fn rotation_z(angle: f64) -> Matrix3<f64> {
    let (s, c) = angle.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `parent · RotX(roll) · RotZ(q)`, column by column; `roll` is 0 or ±π/2, whose sine and
/// cosine are taken exactly.
fn child_rotation(parent: &Matrix3<f64>, roll: f64, q: f64) -> Matrix3<f64> {
    let (x, y, z) = (parent.column(0), parent.column(1), parent.column(2));
    let (y, z) = if roll == 0.0 {
        (y.into_owned(), z.into_owned())
    } else {
        let sign = roll.signum();
        (z * sign, y * -sign)
    };
    let (s, c) = q.sin_cos();
    Matrix3::from_columns(&[x * c + y * s, y * c - x * s, z])
}

/// Franka's link frames at `q`.
pub fn link_frames(q: &JointVector) -> LinkFrames {
    let mut rotations = [Matrix3::identity(); FRANKA_LINK_COUNT];
    let mut origins = [Vector3::zeros(); FRANKA_LINK_COUNT];
    for (i, joint) in JOINT_ORIGINS.iter().enumerate() {
        let parent = rotations[i];
        origins[i + 1] = origins[i] + parent * Vector3::from(joint.xyz);
        rotations[i + 1] = child_rotation(&parent, joint.roll, q[i]);
    }
    let flange = rotations[DOF];
    origins[HAND] = origins[DOF] + flange.column(2) * FLANGE_OFFSET;
    rotations[HAND] = flange * rotation_z(HAND_YAW);
    LinkFrames { rotations, origins }
}

/// For each joint, an upper bound on the distance from its axis to any of `points` (each
/// fixed in a Franka link) that the joint moves: the chain of joint-origin offsets from the
/// joint to the point's link, plus the point's offset in that link.
///
/// A joint-space motion `Δq` moves none of those points farther than
/// `Σ_j |Δq_j| · bound[j]`, as [`super::kinematics::sweep_radii`] does for the course's arm.
pub fn sweep_radii_of(points: &[(usize, Vector3<f64>)]) -> [f64; DOF] {
    let spacing: [f64; FRANKA_LINK_COUNT] = std::array::from_fn(|link| match link {
        0 => 0.0,
        HAND => FLANGE_OFFSET,
        _ => Vector3::from(JOINT_ORIGINS[link - 1].xyz).norm(),
    });
    // Joint j + 1 turns link j + 1 about that link's z axis, through its origin; `spacing[k]`
    // is how far link k's origin sits from link k − 1's.
    std::array::from_fn(|j| {
        points
            .iter()
            .filter(|(link, _)| *link > j)
            .map(|(link, offset)| spacing[j + 2..=*link].iter().sum::<f64>() + offset.norm())
            .fold(0.0, f64::max)
    })
}
