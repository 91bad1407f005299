//! One link (a segment, widened by a radius into a capsule) against one obstacle of any kind:
//! the dispatch from [`Geometry`] to the pair-named queries.
//!
//! # Behaviour
//! [`segment_touches`] is contact of the bare segment (touching counts), [`segment_distance`]
//! the distance reported in every clearance, [`segment_distance_bound`] the cheap value the
//! arm queries use to find the pairs that need the reported one: the closed form for boxes
//! (within 5e-8 relative of GJK), the exact value itself for spheres and cylinders. A capsule
//! of radius `r` around the segment touches an obstacle exactly when
//! `segment_distance − r ≤ 0` ([`capsule_clearance`]), so any capsule-based arm model can use
//! these queries.
//!
//! An axis-aligned course box takes exactly the code path it always had
//! ([`super::segment_box`]), so the course maps give the same answers bit for bit.
//!
//! # Cost
//! Per pair (`cargo bench --bench core`, `primitive` table, one run on a loaded 2-core
//! machine): a course box, 40–63 ns for the closed form and 370–390 ns for GJK, which only
//! the reported pair gets; an oriented box, 50–84 and 390 ns; a cylinder, its exact search
//! for both, 0.5 µs (see [`super::segment_cylinder`]); a sphere, 10 ns.

use super::segment_box::{
    segment_box_distance, segment_box_distance_closed_form, segment_touches_box,
};
use super::segment_cylinder::segment_cylinder_distance;
use super::segment_obb::{
    segment_obb_distance, segment_obb_distance_closed_form, segment_touches_obb,
};
use super::segment_sphere::segment_sphere_distance;
use super::{Geometry, ObstacleShape};
use nalgebra::Vector3;

/// Whether the segment `a`–`b` meets the (closed) obstacle.
#[inline]
pub fn segment_touches(a: &Vector3<f64>, b: &Vector3<f64>, shape: &ObstacleShape) -> bool {
    match &shape.geometry {
        Geometry::AxisAligned(aabb) => segment_touches_box(a, b, aabb),
        Geometry::Oriented { local, frame } => segment_touches_obb(a, b, local, frame),
        Geometry::Cylinder { cylinder, frame } => {
            segment_cylinder_distance(a, b, cylinder, frame) <= 0.0
        }
        Geometry::Sphere { center, radius } => {
            segment_sphere_distance(a, b, center, *radius) <= 0.0
        }
    }
}

/// The distance between the segment `a`–`b` and the obstacle, 0 when they meet: the value
/// clearances report.
#[inline]
pub fn segment_distance(a: &Vector3<f64>, b: &Vector3<f64>, shape: &ObstacleShape) -> f64 {
    match &shape.geometry {
        Geometry::AxisAligned(aabb) => segment_box_distance(a, b, aabb),
        Geometry::Oriented { local, frame } => segment_obb_distance(a, b, local, frame),
        Geometry::Cylinder { cylinder, frame } => segment_cylinder_distance(a, b, cylinder, frame),
        Geometry::Sphere { center, radius } => segment_sphere_distance(a, b, center, *radius),
    }
}

/// The cheap distance the arm queries rank pairs by: within 5e-8 relative of
/// [`segment_distance`] (equal to it for cylinders and spheres).
#[inline]
pub fn segment_distance_bound(a: &Vector3<f64>, b: &Vector3<f64>, shape: &ObstacleShape) -> f64 {
    match &shape.geometry {
        Geometry::AxisAligned(aabb) => segment_box_distance_closed_form(a, b, aabb),
        Geometry::Oriented { local, frame } => segment_obb_distance_closed_form(a, b, local, frame),
        Geometry::Cylinder { .. } | Geometry::Sphere { .. } => segment_distance(a, b, shape),
    }
}

/// The clearance of the capsule of `radius` around `a`–`b` from the obstacle; ≤ 0 is contact.
#[inline]
pub fn capsule_clearance(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    radius: f64,
    shape: &ObstacleShape,
) -> f64 {
    segment_distance(a, b, shape) - radius
}
