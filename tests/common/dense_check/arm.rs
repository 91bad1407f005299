//! The arm as the dense re-check sees it: parry solids it builds itself from the link model's
//! data, placed by the core's forward kinematics, and a bound on how far any of their points
//! moves per radian of each joint.
//!
//! # Behaviour
//! - Segments and capsules: link `i` of `LINKS` is a `Capsule` between its two control
//!   points with the model's radius for it (0 for the course's segments, Franka's capsule
//!   radius for the capsules) plus the request's `link_radius`.
//! - Meshes: each part is the `ConvexPolyhedron` of the core's loaded vertices of that part
//!   (nine link meshes, eight finger boxes), in its Franka link's frame; its clearance is
//!   parry's distance less the margin.
//! - Self-collision: Franka's capsules (their data: link, axis ends, radius) widened by the
//!   self-collision margin, for each checked pair of links.
//! - The floor exempts what no joint moves: the base column (link 0) of the capsule models,
//!   `link0` and `link1` of the meshes, as the product's rule does.
//!
//! [`Arm::sweep_radii`] bounds, for each joint, the distance from its axis to any point of
//! the volumes it moves: the chain of Franka link-origin spacings from the joint's link to
//! the point's link plus the point's offset in its link (constant: the frames are rigid).
//! A straight joint-space motion `Δq` then moves no point farther than
//! `Σ_j |Δq_j| · radius_j`.

use super::world::vector;
use nalgebra::Vector3;
use panda_planner::core::collision::arm_meshes::ArmMeshes;
use panda_planner::core::collision::link_model::{LinkShape, PANDA_CAPSULE_RADII};
use panda_planner::core::collision::self_capsules::{
    SELF_CAPSULES, SELF_COLLISION_MARGIN, SELF_COLLISION_PAIRS,
};
use panda_planner::core::robot::link_frames::{FRANKA_LINK_COUNT, FRANKA_LINK_NAMES, LinkFrames};
use panda_planner::core::robot::panda::MOUNTS;
use panda_planner::core::robot::{ArmState, DOF, JointVector, LINKS, forward_kinematics};
use parry3d_f64::math::{Matrix, Pose, Rotation, Vector};
use parry3d_f64::shape::{ConvexPolyhedron, Segment, Shape};

/// The link volumes of one model.
pub enum Volumes {
    /// One capsule radius per link of `LINKS` (margin included).
    Capsules([f64; LINKS.len()]),
    /// The mesh parts (each with its Franka link and name) and the margin kept from them.
    Meshes { parts: Vec<MeshSolid>, margin: f64 },
}

/// One mesh part as a convex solid in its Franka link's frame, with a sphere around it.
pub struct MeshSolid {
    pub link: usize,
    pub name: &'static str,
    pub solid: ConvexPolyhedron,
    centre: Vector,
    radius: f64,
}

/// A capsule as its axis and its radius. parry's distance from a `Capsule` runs GJK on a
/// curved support map, which stops within a relative tolerance (micrometres here); its
/// axis is a `Segment`, whose distances parry computes in closed form (against another
/// segment, a ball, the floor) or by GJK between polytopes (against a box), which ends
/// exactly. The capsule's distance is the axis's less the radius.
#[derive(Debug, Clone, Copy)]
pub struct RoundSegment {
    pub axis: Segment,
    pub radius: f64,
}

impl RoundSegment {
    fn new(a: &Vector3<f64>, b: &Vector3<f64>, radius: f64) -> Self {
        RoundSegment {
            axis: Segment::new(vector(a), vector(b)),
            radius,
        }
    }
}

/// One volume of the arm placed at a configuration: a capsule in base coordinates, or a
/// mesh part's solid at its link's pose.
pub enum Placed<'a> {
    Capsule(RoundSegment),
    Mesh(Pose, &'a MeshSolid),
}

impl Placed<'_> {
    pub fn pose(&self) -> Pose {
        match self {
            Placed::Capsule(_) => Pose::IDENTITY,
            Placed::Mesh(pose, _) => *pose,
        }
    }

    /// The solid parry measures: a capsule's axis, or the mesh part.
    pub fn shape(&self) -> &dyn Shape {
        match self {
            Placed::Capsule(capsule) => &capsule.axis,
            Placed::Mesh(_, part) => &part.solid,
        }
    }

    /// A ball around the solid parry measures: its centre and radius.
    pub fn bounding_ball(&self) -> (Vector, f64) {
        match self {
            Placed::Capsule(capsule) => {
                let (a, b) = (capsule.axis.a, capsule.axis.b);
                ((a + b) / 2.0, a.distance(b) / 2.0)
            }
            Placed::Mesh(pose, part) => (pose * part.centre, part.radius),
        }
    }

    /// What is subtracted from parry's distance to the solid: a capsule's radius, or the
    /// meshes' margin.
    pub fn inflation(&self, mesh_margin: f64) -> f64 {
        match self {
            Placed::Capsule(capsule) => capsule.radius,
            Placed::Mesh(..) => mesh_margin,
        }
    }
}

/// The arm's volumes at one configuration, and its self-collision capsules.
pub struct Posed<'a> {
    pub volumes: Vec<Placed<'a>>,
    /// Franka's self-collision capsules with the margin, in `SELF_CAPSULES` order.
    pub self_capsules: Vec<RoundSegment>,
}

/// The arm of one link model.
pub struct Arm {
    pub volumes: Volumes,
    names: Vec<String>,
    sweep_radii: [f64; DOF],
}

/// Franka's first link a joint lifts (the floor rule's exemptions).
const FIRST_LIFTED_FRANKA_LINK: usize = 2;

impl Arm {
    /// The segments or capsules of `shape` widened by `margin`.
    pub fn capsules(shape: LinkShape, margin: f64) -> Self {
        let radii = std::array::from_fn(|link| match shape {
            LinkShape::Capsules => PANDA_CAPSULE_RADII[link] + margin,
            _ => margin,
        });
        let names = LINKS.iter().map(|link| link.name()).collect();
        let points = control_points_in_links();
        Arm::with_points(Volumes::Capsules(radii), names, points)
    }

    /// The meshes' parts kept `margin` from everything.
    pub fn meshes(meshes: &ArmMeshes, margin: f64) -> Self {
        let parts: Vec<MeshSolid> = meshes
            .parts
            .iter()
            .map(|part| {
                let points: Vec<Vector> = part.vertices.iter().map(vector).collect();
                let centre = points.iter().copied().sum::<Vector>() / points.len() as f64;
                let radius = points
                    .iter()
                    .map(|p| p.distance(centre))
                    .fold(0.0, f64::max);
                MeshSolid {
                    link: part.link,
                    name: part.name,
                    solid: ConvexPolyhedron::from_convex_hull(&points)
                        .expect("every mesh part spans a solid"),
                    centre,
                    radius,
                }
            })
            .collect();
        let names = parts.iter().map(|part| part.name.to_string()).collect();
        let points = meshes
            .parts
            .iter()
            .flat_map(|part| part.vertices.iter().map(|v| (part.link, *v)))
            .collect();
        Arm::with_points(Volumes::Meshes { parts, margin }, names, points)
    }

    fn with_points(
        volumes: Volumes,
        names: Vec<String>,
        mut points: Vec<(usize, Vector3<f64>)>,
    ) -> Self {
        points.extend(
            SELF_CAPSULES
                .iter()
                .flat_map(|c| [(c.link, c.a), (c.link, c.b)]),
        );
        Arm {
            volumes,
            names,
            sweep_radii: sweep_radii(&points),
        }
    }

    /// For each joint, the most any point of the volumes moves per radian of it, metres.
    pub fn sweep_radii(&self) -> [f64; DOF] {
        self.sweep_radii
    }

    /// Volume `index` as the service names it: a link (`joint3-joint4`) or a mesh part.
    pub fn name(&self, index: usize) -> &str {
        &self.names[index]
    }

    /// The margin kept from the meshes (the capsules carry theirs in their radius).
    pub fn mesh_margin(&self) -> f64 {
        match &self.volumes {
            Volumes::Capsules(_) => 0.0,
            Volumes::Meshes { margin, .. } => *margin,
        }
    }

    /// Whether the floor rule applies to volume `index` (a joint lifts or lowers it).
    pub fn above_floor(&self, index: usize) -> bool {
        match &self.volumes {
            Volumes::Capsules(_) => index > 0,
            Volumes::Meshes { parts, .. } => parts[index].link >= FIRST_LIFTED_FRANKA_LINK,
        }
    }

    /// Every volume placed at `q`.
    pub fn posed(&self, q: &JointVector) -> Posed<'_> {
        let arm = forward_kinematics(q);
        let frames = arm.franka_frames();
        let volumes = match &self.volumes {
            Volumes::Capsules(radii) => capsules_at(&arm, radii),
            Volumes::Meshes { parts, .. } => parts
                .iter()
                .map(|part| Placed::Mesh(link_pose(&frames, part.link), part))
                .collect(),
        };
        let self_capsules = SELF_CAPSULES
            .iter()
            .map(|c| {
                let (a, b) = (frames.to_base(c.link, &c.a), frames.to_base(c.link, &c.b));
                RoundSegment::new(&a, &b, c.radius + SELF_COLLISION_MARGIN)
            })
            .collect();
        Posed {
            volumes,
            self_capsules,
        }
    }
}

/// The checked self-collision pairs of capsules (`SELF_CAPSULES` indices) with their
/// Franka link names: every capsule of one link of a checked link pair against every capsule
/// of the other.
pub fn self_capsule_pairs() -> Vec<(usize, usize, &'static str, &'static str)> {
    let mut pairs = Vec::new();
    for &(first, second) in &SELF_COLLISION_PAIRS {
        for (a, ca) in SELF_CAPSULES.iter().enumerate() {
            for (b, cb) in SELF_CAPSULES.iter().enumerate() {
                if ca.link == first && cb.link == second {
                    pairs.push((a, b, FRANKA_LINK_NAMES[first], FRANKA_LINK_NAMES[second]));
                }
            }
        }
    }
    pairs
}

fn capsules_at(arm: &ArmState, radii: &[f64; LINKS.len()]) -> Vec<Placed<'static>> {
    LINKS
        .iter()
        .zip(radii)
        .map(|(link, &radius)| {
            let (a, b) = (&arm.points[link.from], &arm.points[link.to]);
            Placed::Capsule(RoundSegment::new(a, b, radius))
        })
        .collect()
}

fn link_pose(frames: &LinkFrames, link: usize) -> Pose {
    let r = &frames.rotations[link];
    let column = |i: usize| Vector::new(r[(0, i)], r[(1, i)], r[(2, i)]);
    let rotation = Rotation::from_mat3(&Matrix::from_cols(column(0), column(1), column(2)));
    Pose::from_parts(vector(&frames.origins[link]), rotation.normalize())
}

/// The control points in the Franka link that carries them: a point mounted in the
/// course's DH frame `m` turns with joints 1 to `m`, as Franka's link `m` does.
fn control_points_in_links() -> Vec<(usize, Vector3<f64>)> {
    let arm = forward_kinematics(&JointVector::zeros());
    let frames = arm.franka_frames();
    MOUNTS
        .iter()
        .zip(arm.points)
        .map(|(mount, point)| {
            let link = mount.frame;
            let local = frames.rotations[link].transpose() * (point - frames.origins[link]);
            (link, local)
        })
        .collect()
}

/// Per joint, the largest distance from its axis to any of `points` (each fixed in a Franka
/// link at an offset) that it moves: joint `j + 1` turns links `j + 1` onwards about the
/// axis through link `j + 1`'s origin.
fn sweep_radii(points: &[(usize, Vector3<f64>)]) -> [f64; DOF] {
    let frames = forward_kinematics(&JointVector::zeros()).franka_frames();
    let spacing: [f64; FRANKA_LINK_COUNT] = std::array::from_fn(|link| match link {
        0 => 0.0,
        // The hand hangs off link 7's flange.
        8 => (frames.origins[8] - frames.origins[7]).norm(),
        _ => (frames.origins[link] - frames.origins[link - 1]).norm(),
    });
    std::array::from_fn(|j| {
        let axis_link = j + 1;
        points
            .iter()
            .filter(|(link, _)| *link >= axis_link)
            .map(|(link, offset)| {
                spacing[axis_link + 1..=*link].iter().sum::<f64>() + offset.norm()
            })
            .fold(0.0, f64::max)
    })
}
