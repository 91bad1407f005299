//! A control point against one obstacle of any kind: the closest point of the solid obstacle
//! and the distance to it, which give the repulsive field its direction and magnitude.
//!
//! # Behaviour
//! Both are the point itself and 0 when the point is on or inside the obstacle. A course box
//! takes exactly its old path ([`super::point_box`]); an oriented box is the same projection
//! in its own frame; a cylinder is parry's point projection in parry's frame of it; a sphere
//! is the closed form. All are exact up to rounding.
//!
//! # Cost
//! `cargo bench --bench core` (`primitive` table): 15 ns for a course box, 36 ns for an
//! oriented box (two point transforms more), 27 ns for a cylinder, 5 ns for a sphere.

use super::point_box::closest_point as closest_box_point;
use super::{Geometry, ObstacleShape, from_parry, to_parry};
use nalgebra::{Point3, Vector3};
use parry3d_f64::query::PointQuery;

/// The closest point of the solid obstacle to `point`, and the distance to it.
#[inline]
pub fn closest_point(point: &Vector3<f64>, shape: &ObstacleShape) -> (Vector3<f64>, f64) {
    match &shape.geometry {
        Geometry::AxisAligned(aabb) => closest_box_point(point, aabb),
        Geometry::Oriented { local, frame } => {
            let p = frame.inverse_transform_point(&Point3::from(*point)).coords;
            let (closest, distance) = closest_box_point(&p, local);
            (
                frame.transform_point(&Point3::from(closest)).coords,
                distance,
            )
        }
        Geometry::Cylinder { cylinder, frame } => {
            let p = frame.inverse_transform_point(&Point3::from(*point)).coords;
            let projection = cylinder.project_local_point(to_parry(&p), true);
            let closest = from_parry(projection.point);
            let distance = if projection.is_inside {
                0.0
            } else {
                (p - closest).norm()
            };
            let closest = if projection.is_inside {
                *point
            } else {
                frame.transform_point(&Point3::from(closest)).coords
            };
            (closest, distance)
        }
        Geometry::Sphere { center, radius } => {
            let offset = point - center;
            let norm = offset.norm();
            if norm <= *radius {
                (*point, 0.0)
            } else {
                (center + offset * (*radius / norm), norm - radius)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Cylinder, Obstacle, OrientedBox, Sphere, pose};

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    #[test]
    fn closest_points_on_a_turned_box_a_lying_cylinder_and_a_sphere() {
        // 45° about z.
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let turned = pose(
            [0.5, 0.0, 0.3],
            [
                0.0,
                0.0,
                (std::f64::consts::PI / 8.0).sin(),
                (std::f64::consts::PI / 8.0).cos(),
            ],
        )
        .unwrap();
        let obb = ObstacleShape::new(&Obstacle::OrientedBox(
            OrientedBox::new([0.2, 0.2, 0.2], turned).unwrap(),
        ));
        let (c, d) = closest_point(&v(0.5 + s, s, 0.3), &obb);
        assert!((d - 0.9).abs() < 1e-12, "{d}");
        assert!((c - v(0.5 + 0.1 * s, 0.1 * s, 0.3)).norm() < 1e-12, "{c}");
        // A can lying along x (its z axis turned onto x: 90° about y).
        let lying = pose([0.0, 0.0, 0.5], [0.0, s, 0.0, s]).unwrap();
        let can = ObstacleShape::new(&Obstacle::Cylinder(Cylinder::new(1.0, 0.1, lying).unwrap()));
        let (c, d) = closest_point(&v(0.3, 0.0, 1.0), &can);
        assert!((d - 0.4).abs() < 1e-12, "{d}");
        assert!((c - v(0.3, 0.0, 0.6)).norm() < 1e-12, "{c}");
        let (c, d) = closest_point(&v(0.8, 0.0, 0.5), &can);
        assert!(
            (d - 0.3).abs() < 1e-12 && (c - v(0.5, 0.0, 0.5)).norm() < 1e-12,
            "{c} {d}"
        );
        assert_eq!(
            closest_point(&v(0.2, 0.0, 0.55), &can),
            (v(0.2, 0.0, 0.55), 0.0)
        );
        let ball = ObstacleShape::new(&Obstacle::Sphere(
            Sphere::new(0.1, [0.0, 0.0, 1.0]).unwrap(),
        ));
        let (c, d) = closest_point(&v(0.0, 0.5, 1.0), &ball);
        assert!((d - 0.4).abs() < 1e-15 && (c - v(0.0, 0.1, 1.0)).norm() < 1e-15);
        assert_eq!(closest_point(&v(0.0, 0.05, 1.0), &ball).1, 0.0);
    }
}
