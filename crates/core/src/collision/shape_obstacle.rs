//! Any parry shape (a convex mesh part of the arm, say) against one obstacle of any kind, by
//! parry's generic `query::distance`: the reference the mesh-exact arm model measures with.
//!
//! # Behaviour
//! The obstacle is handed to parry as itself: a course box as its cuboid at its centre, an
//! oriented box as its cuboid at its pose, a cylinder as parry's cylinder in parry's frame of
//! it (axis along y), a sphere as a ball. The distance is parry's (GJK/EPA for convex
//! shapes), 0 when they meet.
//!
//! # Cost
//! One parry distance query per pair: GJK on the two support maps, hundreds of nanoseconds to
//! microseconds depending on the shape's vertex count.

use super::{Geometry, ObstacleShape, to_parry, to_parry_pose};
use parry3d_f64::math::Pose;
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Shape};

/// The distance between `shape` at `pose` and the obstacle, or `None` when parry cannot
/// measure the pair (non-convex shapes it has no algorithm for).
pub fn shape_obstacle_distance(
    pose: &Pose,
    shape: &dyn Shape,
    obstacle: &ObstacleShape,
) -> Option<f64> {
    let distance = match &obstacle.geometry {
        Geometry::AxisAligned(aabb) => query::distance(
            pose,
            shape,
            &Pose::from_translation(aabb.center),
            &aabb.cuboid,
        ),
        Geometry::Oriented { local, frame } => {
            query::distance(pose, shape, &to_parry_pose(frame), &local.cuboid)
        }
        Geometry::Cylinder { cylinder, frame } => {
            query::distance(pose, shape, &to_parry_pose(frame), cylinder)
        }
        Geometry::Sphere { center, radius } => query::distance(
            pose,
            shape,
            &Pose::from_translation(to_parry(center)),
            &Ball::new(*radius),
        ),
    };
    distance.ok().map(|d| d.distance)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::segment_obstacle::segment_distance;
    use crate::scene::{Cylinder, Obstacle, OrientedBox, Sphere, pose};
    use nalgebra::Vector3;
    use parry3d_f64::shape::Segment;

    #[test]
    fn a_segment_measures_as_the_link_queries_do() {
        let turned = pose(
            [0.5, 0.0, 0.4],
            [0.0, 0.0, 0.258_819_045_102_520_8, 0.965_925_826_289_068_3],
        )
        .unwrap();
        let obstacles = [
            Obstacle::OrientedBox(OrientedBox::new([0.2, 0.1, 0.3], turned).unwrap()),
            Obstacle::Cylinder(Cylinder::new(0.2, 0.05, turned).unwrap()),
            Obstacle::Sphere(Sphere::new(0.1, [0.5, 0.0, 0.4]).unwrap()),
        ];
        let (a, b) = (Vector3::new(0.9, -0.3, 0.1), Vector3::new(0.8, 0.4, 0.9));
        let segment = Segment::new(to_parry(&a), to_parry(&b));
        for obstacle in &obstacles {
            let shape = ObstacleShape::new(obstacle);
            let generic = shape_obstacle_distance(&Pose::IDENTITY, &segment, &shape).unwrap();
            let link = segment_distance(&a, &b, &shape);
            assert!((generic - link).abs() < 1e-6, "{generic} vs {link}");
        }
    }
}
