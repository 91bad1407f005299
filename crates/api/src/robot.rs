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
use utoipa::ToSchema;

/// One profile's joint limits, joint 1 first.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct JointLimitsReport {
    /// rad
    #[schema(min_items = 7, max_items = 7)]
    pub lower: [f64; 7],
    /// rad
    #[schema(min_items = 7, max_items = 7)]
    pub upper: [f64; 7],
    /// rad/s
    #[schema(min_items = 7, max_items = 7)]
    pub velocity: [f64; 7],
    /// rad/s²
    #[schema(min_items = 7, max_items = 7)]
    pub acceleration: [f64; 7],
    /// rad/s³
    #[schema(min_items = 7, max_items = 7)]
    pub jerk: [f64; 7],
}

/// A point the potential field acts on.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ControlPointReport {
    pub name: &'static str,
    /// Position at the configuration of `reference_configuration`, metres, base frame.
    #[schema(min_items = 3, max_items = 3)]
    pub position: [f64; 3],
}

/// One robot profile's name and limits.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct ProfileReport {
    #[schema(value_type = crate::schema::ProfileName, inline)]
    pub name: &'static str,
    #[schema(inline)]
    pub joint_limits: JointLimitsReport,
}

/// One self-collision capsule: its Franka link, its axis in that link's frame and its radius
/// before the margin.
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct CapsuleReport {
    /// Franka link: `link0` … `link7`, `hand`.
    pub link: &'static str,
    /// Axis end in the link's frame, m.
    #[schema(min_items = 3, max_items = 3)]
    pub a: [f64; 3],
    /// The other axis end, m.
    #[schema(min_items = 3, max_items = 3)]
    pub b: [f64; 3],
    /// Radius before the margin, m.
    #[schema(minimum = 0)]
    pub radius: f64,
}

/// Franka's self-collision model (franka_description's coarse capsules of the robot's
/// internal self-collision, and the pairs Franka's MoveIt configuration checks plus link5
/// against the hand).
#[derive(Debug, Clone, Serialize, ToSchema)]
pub struct SelfCollisionReport {
    /// Metres added to every capsule's radius (franka_description's `safety_distance`).
    pub margin: f64,
    #[schema(inline)]
    pub capsules: Vec<CapsuleReport>,
    /// The checked link pairs. Every other pair is adjacent, kept apart by the kinematics,
    /// or link1 against link3, whose capsules both wrap the joint-2 housing.
    #[schema(value_type = Vec<crate::schema::NamePair>, inline)]
    pub pairs: Vec<[&'static str; 2]>,
}

/// The robot model: one profile's limits, every profile, the control points, the collision
/// links and the self-collision model.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[schema(as = Robot)]
pub struct RobotReport {
    /// The profile `joint_limits` belong to: `?profile=`, `panda` by default.
    #[schema(value_type = crate::schema::ProfileName)]
    pub name: &'static str,
    #[schema(inline)]
    pub joint_limits: JointLimitsReport,
    /// Every robot profile a plan may ask for (`robot`), the default first, with its
    /// limits.
    #[schema(inline)]
    pub profiles: Vec<ProfileReport>,
    #[schema(min_items = 7, max_items = 7)]
    pub reference_configuration: [f64; 7],
    /// The 10 points the potential field acts on, at `reference_configuration`.
    #[schema(inline)]
    pub control_points: Vec<ControlPointReport>,
    /// Link segments checked for collision with the boxes and the floor, as pairs of
    /// control point names.
    #[schema(value_type = Vec<crate::schema::NamePair>, inline)]
    pub links: Vec<[&'static str; 2]>,
    #[schema(inline)]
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
