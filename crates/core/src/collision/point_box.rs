//! A control point against one axis-aligned box (a course box, or an oriented box in its own
//! frame): the distance and the closest box point, which give the
//! repulsive field its magnitude and direction.

use super::{AxisBox, from_parry, to_parry};
use nalgebra::Vector3;
use parry3d_f64::query::PointQuery;

/// The closest point of the (solid) box to `point`, and the distance to it; both are the
/// point itself and 0 when the point is on or inside the box.
#[inline]
pub fn closest_point(point: &Vector3<f64>, shape: &AxisBox) -> (Vector3<f64>, f64) {
    let projection = shape.aabb.project_local_point(to_parry(point), true);
    let closest = from_parry(projection.point);
    (closest, (point - closest).norm())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::BoxObstacle;

    fn unit_box() -> AxisBox {
        let b = BoxObstacle::from_bounds([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]).unwrap();
        AxisBox::new(&b.min, &b.max)
    }

    #[test]
    fn outside_a_face_edge_and_corner() {
        let shape = unit_box();
        let (c, d) = closest_point(&Vector3::new(0.5, 0.5, 3.0), &shape);
        assert_eq!((c, d), (Vector3::new(0.5, 0.5, 1.0), 2.0));
        let (c, d) = closest_point(&Vector3::new(2.0, 0.5, 2.0), &shape);
        assert_eq!(c, Vector3::new(1.0, 0.5, 1.0));
        assert!((d - 2f64.sqrt()).abs() < 1e-12);
        let (c, d) = closest_point(&Vector3::new(-1.0, -2.0, -2.0), &shape);
        assert_eq!((c, d), (Vector3::zeros(), 3.0));
    }

    #[test]
    fn inside_or_on_the_box_is_distance_zero() {
        let shape = unit_box();
        assert_eq!(closest_point(&Vector3::new(0.5, 0.2, 0.7), &shape).1, 0.0);
        assert_eq!(closest_point(&Vector3::new(1.0, 0.2, 0.7), &shape).1, 0.0);
    }
}
