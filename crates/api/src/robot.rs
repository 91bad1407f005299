//! `GET /v1/robot`: the robot model the service plans with: one profile's limits (the
//! default's, or the one asked for), every profile's limits, the control points, the links
//! checked against boxes and the floor, and the self-collision model.

use panda_planner_core::collision::self_capsules::{
    SELF_CAPSULES, SELF_COLLISION_MARGIN, SELF_COLLISION_PAIRS,
};
use panda_planner_core::robot::link_frames::FRANKA_LINK_NAMES;
use panda_planner_core::robot::{
    CONTROL_POINT_NAMES, HANDOUT_POSE, JointVector, LINKS, RobotProfile, forward_kinematics,
};
use serde::Serialize;

#[derive(Debug, Clone, Serialize)]
pub struct JointLimitsReport {
    pub lower: [f64; 7],
    pub upper: [f64; 7],
    pub velocity: [f64; 7],
    pub acceleration: [f64; 7],
    pub jerk: [f64; 7],
}

#[derive(Debug, Clone, Serialize)]
pub struct ControlPointReport {
    pub name: &'static str,
    /// Position at the configuration of `reference_configuration`, metres, base frame.
    pub position: [f64; 3],
}

/// One robot profile's name and limits.
#[derive(Debug, Clone, Serialize)]
pub struct ProfileReport {
    pub name: &'static str,
    pub joint_limits: JointLimitsReport,
}

/// One self-collision capsule: its Franka link, its axis in that link's frame and its radius
/// before the margin.
#[derive(Debug, Clone, Serialize)]
pub struct CapsuleReport {
    pub link: &'static str,
    pub a: [f64; 3],
    pub b: [f64; 3],
    pub radius: f64,
}

/// Franka's self-collision capsules, the margin added to each radius, and the checked pairs.
#[derive(Debug, Clone, Serialize)]
pub struct SelfCollisionReport {
    pub margin: f64,
    pub capsules: Vec<CapsuleReport>,
    pub pairs: Vec<[&'static str; 2]>,
}

#[derive(Debug, Clone, Serialize)]
pub struct RobotReport {
    /// The profile these `joint_limits` belong to (`?profile=`, `panda` by default).
    pub name: &'static str,
    pub joint_limits: JointLimitsReport,
    /// Every profile a plan may ask for (`robot`), the default first.
    pub profiles: Vec<ProfileReport>,
    pub reference_configuration: [f64; 7],
    pub control_points: Vec<ControlPointReport>,
    /// Link segments checked for collision with boxes and the floor, as pairs of control
    /// point names.
    pub links: Vec<[&'static str; 2]>,
    pub self_collision: SelfCollisionReport,
}

fn limits_report(robot: &RobotProfile) -> JointLimitsReport {
    let l = &robot.limits;
    JointLimitsReport {
        lower: l.lower,
        upper: l.upper,
        velocity: l.velocity,
        acceleration: l.acceleration,
        jerk: l.jerk,
    }
}

fn self_collision_report() -> SelfCollisionReport {
    SelfCollisionReport {
        margin: SELF_COLLISION_MARGIN,
        capsules: SELF_CAPSULES
            .iter()
            .map(|c| CapsuleReport {
                link: FRANKA_LINK_NAMES[c.link],
                a: c.a.into(),
                b: c.b.into(),
                radius: c.radius,
            })
            .collect(),
        pairs: SELF_COLLISION_PAIRS
            .iter()
            .map(|&(a, b)| [FRANKA_LINK_NAMES[a], FRANKA_LINK_NAMES[b]])
            .collect(),
    }
}

/// The control points at `q`, named.
pub fn control_points(q: &JointVector) -> Vec<ControlPointReport> {
    let arm = forward_kinematics(q);
    CONTROL_POINT_NAMES
        .iter()
        .zip(arm.points.iter())
        .map(|(name, p)| ControlPointReport {
            name,
            position: [p.x, p.y, p.z],
        })
        .collect()
}

/// The report for one robot profile, with control points at the course's handout pose.
pub fn robot_report(robot: &RobotProfile) -> RobotReport {
    RobotReport {
        name: robot.name,
        joint_limits: limits_report(robot),
        profiles: RobotProfile::all()
            .iter()
            .map(|profile| ProfileReport {
                name: profile.name,
                joint_limits: limits_report(profile),
            })
            .collect(),
        reference_configuration: HANDOUT_POSE,
        control_points: control_points(&JointVector::from(HANDOUT_POSE)),
        links: LINKS
            .iter()
            .map(|l| [CONTROL_POINT_NAMES[l.from], CONTROL_POINT_NAMES[l.to]])
            .collect(),
        self_collision: self_collision_report(),
    }
}
