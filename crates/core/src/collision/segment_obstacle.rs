//! One link (a segment, widened by a radius into a capsule) against one obstacle of any kind:
//! the dispatch from [`Geometry`] to the pair-named queries.
//!
//! # Behaviour
//! [`segment_touches`] is contact of the bare segment (touching counts), [`segment_distance`]
//! the distance reported in every clearance, [`segment_distance_bound`] the value the arm
//! queries rank pairs by: the closed form for boxes, the search for cylinders and the closed
//! form for spheres, each exact up to rounding. The reported distance is that value itself,
//! except that a box the bare segment touches (the slab test, as in contact) reports 0
//! however the closed form rounds ([`touches_box`]), so the arm queries report the
//! value they ranked by and measure nothing twice. A capsule of radius `r` around the segment
//! touches an obstacle exactly when `segment_distance − r ≤ 0` ([`capsule_clearance`]), so
//! any capsule-based arm model can use these queries.
//!
//! An axis-aligned course box takes its own path ([`super::segment_box`]), not an oriented
//! box's with an identity frame, so the course maps' contacts are the course checker's slab
//! test bit for bit.
//!
//! # Cost
//! Per pair (`cargo bench --bench core`, `primitive` table, medians of six runs, record
//! `2026-12-24-planners-side-by-side-crossings`): a course box, 33 ns for the closed form
//! (parry's GJK, which the reported pair got before, 370–390 ns); an oriented box, 42 ns; a
//! cylinder, its search, 0.25 µs (see [`super::segment_cylinder`]); a sphere, 4 ns. The
//! slab test a reported box pair adds is a handful of comparisons per axis.

use super::segment_box::{segment_box_distance_closed_form, segment_touches_box};
use super::segment_cylinder::segment_cylinder_distance;
use super::segment_obb::{segment_obb_distance_closed_form, segment_touches_obb};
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
    if touches_box(a, b, shape) {
        0.0
    } else {
        segment_distance_bound(a, b, shape)
    }
}

/// The distance the arm queries rank pairs by, exact up to rounding: [`segment_distance`]
/// itself, except for a box the bare segment touches ([`touches_box`]), where it is at most a
/// rounding above that 0.
#[inline]
pub fn segment_distance_bound(a: &Vector3<f64>, b: &Vector3<f64>, shape: &ObstacleShape) -> f64 {
    match &shape.geometry {
        Geometry::AxisAligned(aabb) => segment_box_distance_closed_form(a, b, aabb),
        Geometry::Oriented { local, frame } => segment_obb_distance_closed_form(a, b, local, frame),
        Geometry::Cylinder { cylinder, frame } => segment_cylinder_distance(a, b, cylinder, frame),
        Geometry::Sphere { center, radius } => segment_sphere_distance(a, b, center, *radius),
    }
}

/// Whether the obstacle is a box (course or oriented) that the bare segment touches, by the
/// slab test: where a box's reported distance is 0 whatever its closed form rounds to.
#[inline]
pub fn touches_box(a: &Vector3<f64>, b: &Vector3<f64>, shape: &ObstacleShape) -> bool {
    match &shape.geometry {
        Geometry::AxisAligned(aabb) => segment_touches_box(a, b, aabb),
        Geometry::Oriented { local, frame } => segment_touches_obb(a, b, local, frame),
        Geometry::Cylinder { .. } | Geometry::Sphere { .. } => false,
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
