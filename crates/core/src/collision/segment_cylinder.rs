//! One link segment against one cylinder.
//!
//! # Behaviour
//! The segment is carried into parry's frame of the cylinder (axis along y, centred at the
//! origin). There the distance of a point from the solid cylinder has a closed form (the
//! radial and axial excess, `√(max(ρ − r, 0)² + max(|y| − h, 0)²)`), and along the segment it
//! is a convex function of the segment parameter (the distance to a convex set, composed with
//! an affine map), so a golden-section search of [`SEARCH_STEPS`] steps finds its minimum to
//! a parameter width below 1e-13, i.e. within 1e-13 × the segment's length of the exact
//! distance. (GJK on the cylinder's support map, as parry measures it, was tried first: on
//! random segments it over-reported the distance by up to 1.3e-6 relative, more than the
//! boxes' 5e-8, so it is not used for cylinders.) The value is 0 when they meet, so touching
//! counts as contact up to that width.
//!
//! # Cost
//! Two point transforms and [`SEARCH_STEPS`] + 4 closed-form point distances (two square
//! roots each): 0.51 µs per pair (`cargo bench --bench core`, the `primitive` table, median
//! over 256 seeded segments; 1.5 µs with `hypot`), about 1.4 course-box GJK runs (0.37 µs in
//! the same run). The arm queries skip every pair whose bounding boxes are farther apart than
//! the best clearance so far, so only nearby cylinders pay it.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::shape::Cylinder;

/// Golden-section steps: each keeps 0.618 of the bracket, so 64 leave 4e-14 of it.
pub const SEARCH_STEPS: usize = 64;

/// The distance of the point `p` (parry's frame) from the solid cylinder.
#[inline]
fn point_distance(p: &Vector3<f64>, cylinder: &Cylinder) -> f64 {
    // Plain square roots: `hypot`'s overflow care costs several times as much, and every
    // value here is a few metres at most.
    let radial = ((p.x * p.x + p.z * p.z).sqrt() - cylinder.radius).max(0.0);
    let axial = (p.y.abs() - cylinder.half_height).max(0.0);
    (radial * radial + axial * axial).sqrt()
}

/// The distance between the segment `a`–`b` and `cylinder` placed by `frame` (0 when they
/// meet).
pub fn segment_cylinder_distance(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    cylinder: &Cylinder,
    frame: &Isometry3<f64>,
) -> f64 {
    let local = |p: &Vector3<f64>| frame.inverse_transform_point(&Point3::from(*p)).coords;
    let (a, b) = (local(a), local(b));
    let direction = b - a;
    let at = |t: f64| point_distance(&(a + direction * t), cylinder);
    const INVERSE_PHI: f64 = 0.618_033_988_749_894_8;
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut x1 = hi - INVERSE_PHI * (hi - lo);
    let mut x2 = lo + INVERSE_PHI * (hi - lo);
    let (mut f1, mut f2) = (at(x1), at(x2));
    for _ in 0..SEARCH_STEPS {
        if f1 == 0.0 || f2 == 0.0 {
            return 0.0;
        }
        if f1 <= f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - INVERSE_PHI * (hi - lo);
            f1 = at(x1);
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + INVERSE_PHI * (hi - lo);
            f2 = at(x2);
        }
    }
    f1.min(f2).min(at(0.0)).min(at(1.0))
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
        assert!((side - 0.05).abs() < 1e-12, "{side}");
        let cap =
            segment_cylinder_distance(&v(0.5, 0.0, 0.3), &v(0.5, 0.0, 0.5), &cylinder, &frame);
        assert!((cap - 0.1).abs() < 1e-12, "{cap}");
        let rim =
            segment_cylinder_distance(&v(0.65, 0.0, 0.3), &v(0.65, 0.0, 0.3), &cylinder, &frame);
        assert!(
            (rim - (0.1f64 * 0.1 + 0.1 * 0.1).sqrt()).abs() < 1e-12,
            "{rim}"
        );
    }

    #[test]
    fn crossing_or_touching_segments_are_at_zero() {
        let (cylinder, frame) = can();
        let through =
            segment_cylinder_distance(&v(0.3, 0.0, 0.1), &v(0.7, 0.0, 0.1), &cylinder, &frame);
        assert_eq!(through, 0.0);
        let grazing =
            segment_cylinder_distance(&v(0.55, -1.0, 0.1), &v(0.55, 1.0, 0.1), &cylinder, &frame);
        assert!(grazing < 1e-12, "{grazing}");
        let inside =
            segment_cylinder_distance(&v(0.5, 0.0, 0.1), &v(0.51, 0.0, 0.1), &cylinder, &frame);
        assert_eq!(inside, 0.0);
        let touching =
            segment_cylinder_distance(&v(0.55, -1.0, 0.1), &v(0.55, 1.0, 0.1), &cylinder, &frame);
        assert!(touching <= 1e-9, "{touching}");
    }
}
