//! The scene as the dense re-check sees it: every obstacle as a parry shape of its own making,
//! at its pose, named as the service names it, and the floor as a half-space.
//!
//! # Behaviour
//! A course box is a `Cuboid` of its half extents at its centre; an oriented box the same at
//! its pose; a cylinder parry's `Cylinder` (axis along its y) turned so that y is the
//! object's z axis, as MoveIt stands cylinders; a sphere a `Ball`. The floor at height `h` is
//! the `HalfSpace` z ≤ h. None of the service's prepared shapes or queries is used.

use super::{CURVED_TOLERANCE, TOLERANCE};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use panda_planner::core::scene::{Obstacle, Scene};
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::shape::{Ball, Cuboid, Cylinder, HalfSpace, Shape};

/// A core vector as parry's.
pub fn vector(v: &Vector3<f64>) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// A core pose as parry's.
pub fn pose(isometry: &Isometry3<f64>) -> Pose {
    let q = isometry.rotation.into_inner();
    Pose::from_parts(
        vector(&isometry.translation.vector),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w),
    )
}

/// One obstacle, ready for parry's queries.
pub struct Solid {
    pub label: String,
    /// Whether its surface is curved (a cylinder), where GJK's distances are looser.
    pub curved: bool,
    pub pose: Pose,
    pub shape: Box<dyn Shape>,
    /// Its bounding box's corners in the base frame.
    pub aabb: (Vector, Vector),
}

impl Solid {
    /// A lower bound on the distance from a ball (centre, radius) to the solid.
    pub fn ball_distance_bound(&self, centre: Vector, radius: f64) -> f64 {
        let (mins, maxs) = self.aabb;
        centre.distance(centre.clamp(mins, maxs)) - radius
    }
}

/// Every obstacle of a scene and its floor.
pub struct World {
    pub solids: Vec<Solid>,
    /// The floor's height and the half-space below it.
    pub floor: Option<(f64, HalfSpace)>,
}

impl World {
    /// The obstacles of `scene` and a floor at `floor` metres (when the plan had one).
    pub fn new(scene: &Scene, floor: Option<f64>) -> Self {
        let solids = scene
            .obstacles
            .iter()
            .enumerate()
            .map(|(index, obstacle)| {
                let (pose, shape) = solid(obstacle);
                let aabb = shape.compute_aabb(&pose);
                Solid {
                    aabb: (aabb.mins, aabb.maxs),
                    label: scene.label(index),
                    curved: matches!(obstacle, Obstacle::Cylinder(_)),
                    pose,
                    shape,
                }
            })
            .collect();
        let floor = floor.map(|height| (height, HalfSpace::new(Vector::Z)));
        World { solids, floor }
    }

    /// How closely two measures of obstacle `index`'s distance must agree.
    pub fn tolerance(&self, index: usize) -> f64 {
        if self.solids[index].curved {
            CURVED_TOLERANCE
        } else {
            TOLERANCE
        }
    }

    /// How closely two measures of the nearest obstacle must agree when it is not known which.
    pub fn any_tolerance(&self) -> f64 {
        (0..self.solids.len())
            .map(|i| self.tolerance(i))
            .fold(TOLERANCE, f64::max)
    }

    /// The floor's pose (its plane through z = height).
    pub fn floor_pose(height: f64) -> Pose {
        Pose::from_translation(Vector::new(0.0, 0.0, height))
    }
}

fn solid(obstacle: &Obstacle) -> (Pose, Box<dyn Shape>) {
    match obstacle {
        Obstacle::Box(b) => (
            Pose::from_translation(vector(&((b.min + b.max) / 2.0))),
            Box::new(Cuboid::new(vector(&((b.max - b.min) / 2.0)))),
        ),
        Obstacle::OrientedBox(b) => (
            pose(&b.pose),
            Box::new(Cuboid::new(vector(&b.half_extents))),
        ),
        Obstacle::Cylinder(c) => {
            // parry's cylinder stands along its y axis: a quarter turn about x puts y on z.
            let y_onto_z =
                UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
            (
                pose(&(c.pose * y_onto_z)),
                Box::new(Cylinder::new(c.half_height, c.radius)),
            )
        }
        Obstacle::Sphere(s) => (
            Pose::from_translation(vector(&s.center)),
            Box::new(Ball::new(s.radius)),
        ),
    }
}
