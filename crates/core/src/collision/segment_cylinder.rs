//! One link segment against one cylinder.
//!
//! # Behaviour
//! The segment is carried into parry's frame of the cylinder (axis along y, centred at the
//! origin) and measured there by GJK between the segment and the cylinder's support map:
//! exact to GJK's relative tolerance (about 5e-8, as for the boxes), 0 when they meet, so
//! touching counts as contact. No closed form is kept: the same GJK value serves as the
//! cheap bound of the arm queries, so a cylinder pair always costs one GJK run.
//!
//! # Cost
//! Two point transforms and one GJK run: about 0.3–0.6 µs per pair (`cargo bench --bench
//! core -- primitive`).

use super::to_parry;
use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::math::Pose;
use parry3d_f64::query::details::distance_support_map_support_map;
use parry3d_f64::shape::{Cylinder, Segment};

/// The distance between the segment `a`–`b` and `cylinder` placed by `frame` (0 when they
/// meet).
#[inline]
pub fn segment_cylinder_distance(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    cylinder: &Cylinder,
    frame: &Isometry3<f64>,
) -> f64 {
    let local =
        |p: &Vector3<f64>| to_parry(&frame.inverse_transform_point(&Point3::from(*p)).coords);
    let segment = Segment::new(local(a), local(b));
    distance_support_map_support_map(&Pose::IDENTITY, &segment, cylinder)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    /// A can 0.2 m tall, 0.05 m in radius, standing at (0.5, 0, 0.1) (MoveIt's z axis up).
    fn can() -> (Cylinder, Isometry3<f64>) {
        let frame = Isometry3::from_parts(
            Translation3::new(0.5, 0.0, 0.1),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2),
        );
        (Cylinder::new(0.1, 0.05), frame)
    }

    #[test]
    fn distances_to_the_side_the_cap_and_the_rim() {
        let (cylinder, frame) = can();
        let side =
            segment_cylinder_distance(&v(0.6, -1.0, 0.1), &v(0.6, 1.0, 0.1), &cylinder, &frame);
        assert!((side - 0.05).abs() < 1e-7, "{side}");
        let cap =
            segment_cylinder_distance(&v(0.5, 0.0, 0.3), &v(0.5, 0.0, 0.5), &cylinder, &frame);
        assert!((cap - 0.1).abs() < 1e-7, "{cap}");
        let rim =
            segment_cylinder_distance(&v(0.65, 0.0, 0.3), &v(0.65, 0.0, 0.3), &cylinder, &frame);
        assert!(
            (rim - (0.1f64 * 0.1 + 0.1 * 0.1).sqrt()).abs() < 1e-7,
            "{rim}"
        );
    }

    #[test]
    fn crossing_or_touching_segments_are_at_zero() {
        let (cylinder, frame) = can();
        let through =
            segment_cylinder_distance(&v(0.3, 0.0, 0.1), &v(0.7, 0.0, 0.1), &cylinder, &frame);
        assert_eq!(through, 0.0);
        let inside =
            segment_cylinder_distance(&v(0.5, 0.0, 0.1), &v(0.51, 0.0, 0.1), &cylinder, &frame);
        assert_eq!(inside, 0.0);
        let touching =
            segment_cylinder_distance(&v(0.55, -1.0, 0.1), &v(0.55, 1.0, 0.1), &cylinder, &frame);
        assert!(touching <= 1e-9, "{touching}");
    }
}
