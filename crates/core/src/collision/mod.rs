//! Collision and clearance queries between the arm and the obstacles (the course's boxes and
//! posed primitives: oriented boxes, cylinders, spheres), itself and the floor, built on parry3d.
//!
//! Shapes (each obstacle's [`Geometry`] and bounding box, [`ObstacleShape`] in
//! [`Obstacles`]; Franka's self-collision capsules, [`self_capsules`]) are kept apart from
//! the queries, which live in pair-named files: [`segment_box`], [`segment_obb`],
//! [`segment_cylinder`] and [`segment_sphere`] for one link segment against one obstacle of
//! a kind, dispatched by [`segment_obstacle`] (which also gives a capsule's clearance, so
//! any capsule arm model can use them); [`point_box`] and [`point_obstacle`] for the
//! repulsive field; [`arm_boxes`] for the whole arm against every obstacle, [`arm_arm`] for
//! the arm against itself (through [`segment_segment`], with [`pair_sweep`] bounding how
//! fast its pairs close in along a motion) and [`link_floor`] for the links against the
//! floor. [`arm_spheres`] covers the capsules with spheres and [`spheres_obstacles`] bounds
//! their clearance from below, eight spheres per SIMD instruction, so that the checks can
//! skip an exact query wherever the cheap bound already proves enough. Scenes of
//! [`BROAD_PHASE_MIN_BOXES`] obstacles or more also get a [`broad_phase`] (parry's BVH over
//! the obstacles' bounding boxes), which the arm queries and the repulsive field use
//! instead of visiting every obstacle, with identical results.
//!
//! The arm's links are the segments of [`crate::robot::LINKS`], widened into capsules
//! by the [`LinkModel`]. The course's segment model (radius zero) reproduces the course
//! checker: zero-thickness segments, and touching a face, edge or corner counts as contact.
//!
//! nalgebra is the core's vector and pose type; the conversion to parry's glam types happens
//! only in [`to_parry`], [`from_parry`] and [`to_parry_pose`].

pub mod arm_arm;
pub mod arm_boxes;
pub mod arm_meshes;
pub mod arm_part;
pub mod arm_spheres;
pub mod broad_phase;
pub mod lanes;
pub mod link_box;
pub mod link_floor;
pub mod link_model;
pub mod pair_sweep;
pub mod point_box;
pub mod point_obstacle;
pub mod segment_box;
pub mod segment_cylinder;
pub mod segment_obb;
pub mod segment_obstacle;
pub mod segment_segment;
pub mod segment_sphere;
pub mod self_capsules;
pub mod shape_obstacle;
pub mod spheres_obstacles;
pub mod stl;

pub use arm_arm::{
    SelfClearance, SelfClearances, link_pair_clearance_in, self_clearance, self_clearance_in,
    self_clearances_in,
};
pub use arm_boxes::arm_clearance;
pub use arm_part::ArmPart;
pub use broad_phase::BroadPhase;
pub use link_box::Clearance;
pub use link_floor::{FloorClearance, floor_clearance};
pub use link_model::{LinkModel, LinkModelError, LinkShape};

use crate::scene::{Obstacle, Scene};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::{Pose, Rot3 as ParryRotation, Vector as ParryVector};
use parry3d_f64::shape::{Cuboid, Cylinder as ParryCylinder, Shape};

/// Converts a core vector into parry's vector type.
#[inline]
pub fn to_parry(v: &Vector3<f64>) -> ParryVector {
    ParryVector::new(v.x, v.y, v.z)
}

/// Converts a parry vector into the core's vector type.
#[inline]
pub fn from_parry(v: ParryVector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// An axis-aligned box in the forms parry's queries take: the course's boxes in the base
/// frame, and an oriented box in its own frame (centred at the origin).
#[derive(Debug, Clone)]
pub struct AxisBox {
    pub aabb: Aabb,
    pub cuboid: Cuboid,
    pub center: ParryVector,
}

impl AxisBox {
    pub fn new(min: &Vector3<f64>, max: &Vector3<f64>) -> Self {
        let aabb = Aabb::new(to_parry(min), to_parry(max));
        AxisBox {
            cuboid: Cuboid::new(aabb.half_extents()),
            center: aabb.center(),
            aabb,
        }
    }
}

/// The geometry of one obstacle, as its queries take it.
#[derive(Debug, Clone)]
pub enum Geometry {
    /// A course box: the exact queries of [`segment_box`] and [`point_box`] in the base frame.
    AxisAligned(AxisBox),
    /// An oriented box: the same queries on the box in its own frame, `frame` mapping that
    /// frame to the base frame.
    Oriented {
        local: AxisBox,
        frame: Isometry3<f64>,
    },
    /// A cylinder as parry's (axis along its local y), `frame` mapping parry's frame to the
    /// base frame (the object's pose turned so that the object's z axis is parry's y).
    Cylinder {
        cylinder: ParryCylinder,
        frame: Isometry3<f64>,
    },
    /// A sphere: closed forms.
    Sphere { center: Vector3<f64>, radius: f64 },
}

/// One obstacle prepared for the queries: its geometry and its bounding box in the base frame
/// (for the broad phase and the cheap bounds of the arm queries).
#[derive(Debug, Clone)]
pub struct ObstacleShape {
    pub geometry: Geometry,
    pub aabb: Aabb,
    /// The bounding box's corners in the core's vector type.
    pub min: Vector3<f64>,
    pub max: Vector3<f64>,
}

impl ObstacleShape {
    pub fn new(obstacle: &Obstacle) -> Self {
        let (geometry, aabb) = match obstacle {
            Obstacle::Box(b) => {
                let shape = AxisBox::new(&b.min, &b.max);
                let aabb = shape.aabb;
                (Geometry::AxisAligned(shape), aabb)
            }
            Obstacle::OrientedBox(b) => {
                let local = AxisBox::new(&-b.half_extents, &b.half_extents);
                let aabb = local.cuboid.compute_aabb(&to_parry_pose(&b.pose));
                let frame = b.pose;
                (Geometry::Oriented { local, frame }, aabb)
            }
            Obstacle::Cylinder(c) => {
                let cylinder = ParryCylinder::new(c.half_height, c.radius);
                // parry's cylinders stand along y; MoveIt's along z: turn y onto z.
                let frame = c.pose
                    * UnitQuaternion::from_axis_angle(
                        &Vector3::x_axis(),
                        std::f64::consts::FRAC_PI_2,
                    );
                let aabb = cylinder.compute_aabb(&to_parry_pose(&frame));
                (Geometry::Cylinder { cylinder, frame }, aabb)
            }
            Obstacle::Sphere(s) => {
                let r = Vector3::repeat(s.radius);
                let aabb = Aabb::new(to_parry(&(s.center - r)), to_parry(&(s.center + r)));
                let geometry = Geometry::Sphere {
                    center: s.center,
                    radius: s.radius,
                };
                (geometry, aabb)
            }
        };
        ObstacleShape {
            geometry,
            min: from_parry(aabb.mins),
            max: from_parry(aabb.maxs),
            aabb,
        }
    }
}

/// Converts a core pose into parry's pose type.
pub fn to_parry_pose(pose: &Isometry3<f64>) -> Pose {
    let q = pose.rotation.into_inner();
    let rotation = ParryRotation::from_xyzw(q.i, q.j, q.k, q.w);
    Pose::from_parts(to_parry(&pose.translation.vector), rotation)
}

/// The box count from which [`Obstacles::new`] builds a broad phase. Below it, visiting every
/// box is cheaper than descending a tree: at random configurations the broad-phase query is
/// 0.9× as fast as the exhaustive one at 30 boxes and 1.4× as fast at 100 (`cargo bench
/// --bench planners`, wall clock; callgrind instruction counts cross at about 15 boxes).
pub const BROAD_PHASE_MIN_BOXES: usize = 50;

/// The scene's obstacles prepared once per plan for the queries, with their names.
#[derive(Debug, Clone)]
pub struct Obstacles {
    pub shapes: Vec<ObstacleShape>,
    /// How messages name each obstacle ([`Scene::label`]).
    labels: Vec<String>,
    broad_phase: Option<BroadPhase>,
}

impl Obstacles {
    /// The scene's shapes, with a broad phase when it has [`BROAD_PHASE_MIN_BOXES`] or more.
    pub fn new(scene: &Scene) -> Self {
        Self::with_broad_phase(scene, scene.obstacles.len() >= BROAD_PHASE_MIN_BOXES)
    }

    /// The scene's shapes, with or without a broad phase whatever the box count (to compare
    /// the two).
    pub fn with_broad_phase(scene: &Scene, broad_phase: bool) -> Self {
        let shapes: Vec<ObstacleShape> = scene.obstacles.iter().map(ObstacleShape::new).collect();
        let broad_phase = broad_phase.then(|| BroadPhase::new(&shapes));
        let labels = (0..shapes.len()).map(|i| scene.label(i)).collect();
        Obstacles {
            shapes,
            labels,
            broad_phase,
        }
    }

    /// Obstacle `index` as messages name it: `box 3`, `object "shelf"` or `object 3`.
    pub fn label(&self, index: usize) -> &str {
        &self.labels[index]
    }

    pub fn is_empty(&self) -> bool {
        self.shapes.is_empty()
    }

    /// The broad phase, when the scene has one.
    pub fn broad_phase(&self) -> Option<&BroadPhase> {
        self.broad_phase.as_ref()
    }

    /// Calls `visit` on every box that may lie closer than `distance` to `point`, in index
    /// order: the broad phase's candidates, or every box without one. The caller still
    /// measures the distance; the boxes left out are all at `distance` or farther.
    #[inline]
    pub fn for_each_near_point(
        &self,
        point: &Vector3<f64>,
        distance: f64,
        mut visit: impl FnMut(&ObstacleShape),
    ) {
        let visited = self.broad_phase.as_ref().and_then(|broad_phase| {
            broad_phase.for_each_near_point(point, distance, |i| visit(&self.shapes[i]))
        });
        if visited.is_none() {
            self.shapes.iter().for_each(visit);
        }
    }
}
