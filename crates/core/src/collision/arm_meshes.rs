//! The Panda's collision meshes as exact solids: the reference every coarser link model is
//! measured against.
//!
//! # Behaviour
//! [`ArmMeshes::new`] takes the triangles of the nine collision meshes of Franka's links
//! (`link0` … `link7` and `hand`, in [`FRANKA_LINK_NAMES`] order, in each link's own frame,
//! as `example-robot-data`'s `panda_description/meshes/collision/*.stl` give them) and the
//! fingers' opening. Each mesh becomes the solid its vertices span (parry's
//! `ConvexPolyhedron::from_convex_hull`): the Panda's collision meshes are convex hulls, so
//! this is the mesh's own solid, and an obstacle wholly inside a link counts as contact,
//! which a bare surface (`TriMesh`) would miss. The fingers are the four boxes each of the
//! URDF's `panda_leftfinger` / `panda_rightfinger` collision elements, on the hand's
//! prismatic joints at 0.0584 m along its z axis, each finger `opening` metres out (0 to
//! 0.04). [`ArmMeshes::clearance`] places every solid by Franka's link frames and returns
//! the smallest GJK distance to any box (≤ 0 is contact), naming the part and the box.
//! [`ArmMeshes::lowest`] is the lowest hull vertex of the parts a joint lifts or lowers (the
//! floor's query), and [`ArmMeshes::sweep_radii`] bounds how far any hull point moves per
//! radian of each joint (the motion check's step bound). [`LoadedMeshes`] is the meshes as a
//! [`LinkModel`](super::LinkModel) carries them: loaded once per process and shared.
//!
//! # Cost
//! Up to 17 parts × obstacles GJK queries a configuration, each pair first bounded by the
//! distance from the part's bounding sphere to the obstacle's bounding box, and skipped when
//! that bound is no nearer than the nearest pair so far.

use super::shape_obstacle::shape_obstacle_distance;
use super::stl::Triangle;
use super::{Obstacles, from_parry, to_parry};
use crate::robot::DOF;
use crate::robot::link_frames::{
    FRANKA_LINK_COUNT, FRANKA_LINK_NAMES, HAND, LinkFrames, sweep_radii_of,
};
use nalgebra::{Matrix3, Vector3};
use parry3d_f64::math::{Matrix, Pose, Rotation, Vector};
use parry3d_f64::shape::{ConvexPolyhedron, Cuboid, Shape};
use std::f64::consts::FRAC_PI_6;
use thiserror::Error;

/// How far each finger may open, metres (the URDF's `panda_finger_joint1` limits).
pub const FINGER_TRAVEL: f64 = 0.04;

/// Where the fingers' joint sits along the hand's z axis, metres.
const FINGER_JOINT_Z: f64 = 0.0584;

/// The left finger's collision boxes as the URDF gives them: centre, roll about x, size.
const FINGER_BOXES: [([f64; 3], f64, [f64; 3]); 4] = [
    ([0.0, 18.5e-3, 11e-3], 0.0, [22e-3, 15e-3, 20e-3]),
    ([0.0, 6.8e-3, 2.2e-3], 0.0, [22e-3, 8.8e-3, 3.8e-3]),
    (
        [0.0, 15.9e-3, 28.35e-3],
        FRAC_PI_6,
        [17.5e-3, 7e-3, 23.5e-3],
    ),
    ([0.0, 7.58e-3, 45.25e-3], 0.0, [17.5e-3, 15.2e-3, 18.5e-3]),
];

/// Every part's name, in [`ArmMeshes::parts`] order: the nine link meshes, then the left
/// and the right finger's four boxes.
pub const MESH_PART_NAMES: [&str; MESH_PART_COUNT] = [
    "link0",
    "link1",
    "link2",
    "link3",
    "link4",
    "link5",
    "link6",
    "link7",
    "hand",
    "leftfinger0",
    "leftfinger1",
    "leftfinger2",
    "leftfinger3",
    "rightfinger0",
    "rightfinger1",
    "rightfinger2",
    "rightfinger3",
];

/// How many rigid parts the meshes make: nine links and eight finger boxes.
pub const MESH_PART_COUNT: usize = FRANKA_LINK_COUNT + 2 * FINGER_BOXES.len();

/// The first Franka link a joint lifts or lowers: joint 1 turns `link1` about the vertical
/// axis, so `link0` and `link1` keep their height and stand on the robot's mounting plane.
const FIRST_LIFTED_LINK: usize = 2;

/// Why meshes cannot make the arm.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ArmMeshError {
    #[error("the {0} mesh spans no solid")]
    Degenerate(&'static str),
    #[error("finger opening {0} m: must be within 0 and {FINGER_TRAVEL}")]
    Opening(f64),
}

/// One rigid part: a solid fixed in one of Franka's links, with its pose in that link.
#[derive(Debug, Clone)]
pub struct MeshPart {
    /// The Franka link that carries it ([`FRANKA_LINK_NAMES`] index).
    pub link: usize,
    pub name: &'static str,
    rotation: Matrix3<f64>,
    offset: Vector3<f64>,
    shape: MeshSolid,
    /// The part's vertices in its link's frame, for bounds and sampling.
    pub vertices: Vec<Vector3<f64>>,
    /// The vertices of the part's solid (its convex hull), in its link's frame like
    /// `vertices`: where the solid's lowest point and its farthest point from any axis lie.
    hull: Vec<Vector3<f64>>,
    bounding_radius: f64,
    bounding_centre: Vector3<f64>,
}

#[derive(Debug, Clone)]
enum MeshSolid {
    Hull(ConvexPolyhedron),
    Box(Cuboid),
}

impl MeshSolid {
    fn shape(&self) -> &dyn Shape {
        match self {
            MeshSolid::Hull(hull) => hull,
            MeshSolid::Box(cuboid) => cuboid,
        }
    }
}

/// A part of the arm nearest a box, and how near.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshClearance {
    pub distance: f64,
    /// Index into [`ArmMeshes::parts`].
    pub part: usize,
    pub obstacle: usize,
}

/// The arm's collision meshes, ready for queries.
#[derive(Debug, Clone)]
pub struct ArmMeshes {
    pub parts: Vec<MeshPart>,
}

fn pose(rotation: &Matrix3<f64>, origin: &Vector3<f64>) -> Pose {
    let c = |i: usize| Vector::new(rotation[(0, i)], rotation[(1, i)], rotation[(2, i)]);
    let matrix = Matrix::from_cols(c(0), c(1), c(2));
    Pose::from_parts(to_parry(origin), Rotation::from_mat3(&matrix).normalize())
}

impl MeshPart {
    fn new(
        link: usize,
        name: &'static str,
        rotation: Matrix3<f64>,
        offset: Vector3<f64>,
        shape: MeshSolid,
        vertices: Vec<Vector3<f64>>,
    ) -> Self {
        let hull = match &shape {
            MeshSolid::Hull(hull) => hull.points().iter().map(|p| from_parry(*p)).collect(),
            MeshSolid::Box(_) => vertices.clone(),
        };
        let (lo, hi) = vertices.iter().fold(
            (
                Vector3::repeat(f64::INFINITY),
                Vector3::repeat(f64::NEG_INFINITY),
            ),
            |(lo, hi), v| (lo.inf(v), hi.sup(v)),
        );
        let bounding_centre = (lo + hi) / 2.0;
        let bounding_radius = vertices
            .iter()
            .map(|v| (v - bounding_centre).norm())
            .fold(0.0, f64::max);
        MeshPart {
            link,
            name,
            rotation,
            offset,
            shape,
            vertices,
            hull,
            bounding_radius,
            bounding_centre,
        }
    }

    /// A point given in this part's link frame, in the base frame.
    pub fn to_base(&self, frames: &LinkFrames, local: &Vector3<f64>) -> Vector3<f64> {
        frames.to_base(self.link, local)
    }

    fn world_pose(&self, frames: &LinkFrames) -> Pose {
        let rotation = frames.rotations[self.link] * self.rotation;
        let origin = frames.to_base(self.link, &self.offset);
        pose(&rotation, &origin)
    }
}

impl ArmMeshes {
    /// The arm from its nine link meshes (in [`FRANKA_LINK_NAMES`] order) and the fingers
    /// each `opening` metres out.
    pub fn new(
        meshes: &[Vec<Triangle>; FRANKA_LINK_COUNT],
        opening: f64,
    ) -> Result<Self, ArmMeshError> {
        if !(0.0..=FINGER_TRAVEL).contains(&opening) {
            return Err(ArmMeshError::Opening(opening));
        }
        let mut parts = Vec::new();
        for (link, triangles) in meshes.iter().enumerate() {
            let vertices: Vec<Vector3<f64>> = triangles.iter().flatten().copied().collect();
            let points: Vec<Vector> = vertices.iter().map(to_parry).collect();
            let hull = ConvexPolyhedron::from_convex_hull(&points)
                .ok_or(ArmMeshError::Degenerate(FRANKA_LINK_NAMES[link]))?;
            parts.push(MeshPart::new(
                link,
                MESH_PART_NAMES[link],
                Matrix3::identity(),
                Vector3::zeros(),
                MeshSolid::Hull(hull),
                vertices,
            ));
        }
        for (finger, sign) in [1.0, -1.0].into_iter().enumerate() {
            for (i, (centre, roll, size)) in FINGER_BOXES.iter().enumerate() {
                let half = Vector3::from(*size) / 2.0;
                let (s, c) = (roll * sign).sin_cos();
                let rotation = Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c);
                let offset = Vector3::new(
                    centre[0],
                    sign * (centre[1] + opening),
                    centre[2] + FINGER_JOINT_Z,
                );
                let corners = (0..8)
                    .map(|k| {
                        let corner = Vector3::new(
                            if k & 1 == 0 { -half.x } else { half.x },
                            if k & 2 == 0 { -half.y } else { half.y },
                            if k & 4 == 0 { -half.z } else { half.z },
                        );
                        offset + rotation * corner
                    })
                    .collect();
                parts.push(MeshPart::new(
                    HAND,
                    MESH_PART_NAMES[FRANKA_LINK_COUNT + finger * FINGER_BOXES.len() + i],
                    rotation,
                    offset,
                    MeshSolid::Box(Cuboid::new(to_parry(&half))),
                    corners,
                ));
            }
        }
        Ok(ArmMeshes { parts })
    }

    /// The smallest distance from any part to any box at the link frames `frames`, or
    /// `None` without boxes.
    pub fn clearance(&self, frames: &LinkFrames, obstacles: &Obstacles) -> Option<MeshClearance> {
        let all: Vec<usize> = (0..self.parts.len()).collect();
        self.part_clearance(frames, obstacles, &all)
    }

    /// [`ArmMeshes::clearance`] over the parts `parts` (indices into [`ArmMeshes::parts`]).
    pub fn part_clearance(
        &self,
        frames: &LinkFrames,
        obstacles: &Obstacles,
        parts: &[usize],
    ) -> Option<MeshClearance> {
        let mut best: Option<MeshClearance> = None;
        for &index in parts {
            let part = &self.parts[index];
            let centre = part.to_base(frames, &part.bounding_centre);
            let mut part_pose = None;
            for (obstacle, shape) in obstacles.shapes.iter().enumerate() {
                let outside = centre - centre.sup(&shape.min).inf(&shape.max);
                let lower = outside.norm() - part.bounding_radius;
                if best.is_some_and(|b| lower >= b.distance) {
                    continue;
                }
                let pose1 = *part_pose.get_or_insert_with(|| part.world_pose(frames));
                let distance = shape_obstacle_distance(&pose1, part.shape.shape(), shape)
                    .expect("parry measures convex polyhedra against every primitive");
                if best.is_none_or(|b| distance < b.distance) {
                    best = Some(MeshClearance {
                        distance,
                        part: index,
                        obstacle,
                    });
                }
            }
        }
        best
    }

    /// The lowest point of the parts a joint lifts or lowers (every part of `link2` onwards)
    /// at the link frames `frames`: its height, metres, and the part ([`ArmMeshes::parts`]
    /// index). A solid's lowest point is one of its hull's vertices.
    pub fn lowest(&self, frames: &LinkFrames) -> (f64, usize) {
        let mut lowest = (f64::INFINITY, 0);
        for (index, part) in self.parts.iter().enumerate() {
            if part.link < FIRST_LIFTED_LINK {
                continue;
            }
            let rotation = frames.rotations[part.link];
            let height = frames.origins[part.link].z
                + part
                    .hull
                    .iter()
                    .map(|v| (rotation * v).z)
                    .fold(f64::INFINITY, f64::min);
            if height < lowest.0 {
                lowest = (height, index);
            }
        }
        lowest
    }

    /// For each joint, an upper bound on the distance from its axis to any point of the
    /// solids it moves: a joint-space motion `Δq` moves no point of any part farther than
    /// `Σ_j |Δq_j| · sweep_radii()[j]`. The distance from an axis is convex, so over a
    /// convex solid it is largest at a hull vertex, which [`sweep_radii_of`] bounds.
    pub fn sweep_radii(&self) -> [f64; DOF] {
        let points: Vec<(usize, Vector3<f64>)> = self
            .parts
            .iter()
            .flat_map(|part| part.hull.iter().map(|v| (part.link, *v)))
            .collect();
        sweep_radii_of(&points)
    }
}

/// The arm's meshes as a link model carries them: loaded once (the service at start, from the
/// installed assets) and shared by every plan for the rest of the process. Two values are
/// equal when they are the same meshes.
#[derive(Clone, Copy)]
pub struct LoadedMeshes(&'static ArmMeshes);

impl LoadedMeshes {
    /// Keeps `meshes` for the rest of the process.
    pub fn keep(meshes: ArmMeshes) -> Self {
        LoadedMeshes(Box::leak(Box::new(meshes)))
    }

    pub fn meshes(self) -> &'static ArmMeshes {
        self.0
    }
}

impl PartialEq for LoadedMeshes {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.0, other.0)
    }
}

impl std::fmt::Debug for LoadedMeshes {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "LoadedMeshes({} parts)", self.0.parts.len())
    }
}
