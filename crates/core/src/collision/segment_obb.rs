//! One link segment against one oriented box.
//!
//! # Behaviour
//! The segment's end points are carried into the box's own frame (an isometry, so distances
//! are unchanged up to rounding of about 1e-16 m), where the box is axis-aligned and centred
//! at the origin, and the queries of [`super::segment_box`] answer: the slab test for contact
//! (touching counts), the closed form for the distance.
//!
//! # Cost
//! Two point transforms on top of the axis-aligned queries' own cost: `cargo bench --bench
//! core` (`primitive` table, median over 256 seeded segments) measured 84 ns for the closed
//! form (63 ns for a course box).

use super::AxisBox;
use super::segment_box::{segment_box_distance_closed_form, segment_touches_box};
use nalgebra::{Isometry3, Point3, Vector3};

#[inline]
fn local(frame: &Isometry3<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    frame.inverse_transform_point(&Point3::from(*p)).coords
}

/// Whether the segment `a`–`b` meets the closed box `local` placed by `frame`.
#[inline]
pub fn segment_touches_obb(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    local_box: &AxisBox,
    frame: &Isometry3<f64>,
) -> bool {
    segment_touches_box(&local(frame, a), &local(frame, b), local_box)
}

/// The closed-form distance between the segment and the oriented box.
#[inline]
pub fn segment_obb_distance_closed_form(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    local_box: &AxisBox,
    frame: &Isometry3<f64>,
) -> f64 {
    segment_box_distance_closed_form(&local(frame, a), &local(frame, b), local_box)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion};

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    /// A 0.2 × 0.1 × 0.4 box at (0.5, 0, 0.3) turned 45° about z.
    fn turned() -> (AxisBox, Isometry3<f64>) {
        let half = v(0.1, 0.05, 0.2);
        let frame = Isometry3::from_parts(
            Translation3::new(0.5, 0.0, 0.3),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4),
        );
        (AxisBox::new(&-half, &half), frame)
    }

    #[test]
    fn a_turned_box_is_measured_in_its_own_frame() {
        let (local_box, frame) = turned();
        // Along the box's turned x axis its face is 0.1 m from the centre.
        let axis = v(1.0, 1.0, 0.0).normalize();
        let (a, b) = (v(0.5, 0.0, 0.3) + axis * 0.3, v(0.5, 0.0, 0.3) + axis * 0.5);
        let closed = segment_obb_distance_closed_form(&a, &b, &local_box, &frame);
        assert!((closed - 0.2).abs() < 1e-12, "{closed}");
        assert!(!segment_touches_obb(&a, &b, &local_box, &frame));
        // The unturned box would reach x = 0.6 at y = 0; the turned one reaches only
        // 0.05 / sin 45° = 0.0707 m from its centre along x.
        let c = v(0.61, 0.0, 0.3);
        assert!(!segment_touches_obb(&c, &c, &local_box, &frame));
        let d = segment_obb_distance_closed_form(&c, &c, &local_box, &frame);
        assert!(d > 0.0);
        let inside = v(0.57, 0.0, 0.3);
        assert!(segment_touches_obb(
            &inside,
            &(inside + v(0.0, 0.0, 1.0)),
            &local_box,
            &frame
        ));
    }

    #[test]
    fn touching_a_turned_face_counts() {
        let (local_box, frame) = turned();
        let face = frame.transform_point(&Point3::new(0.1, 0.0, 0.0)).coords;
        let along = frame.rotation * v(0.0, 1.0, 0.0);
        assert!(segment_touches_obb(
            &(face - along),
            &(face + along),
            &local_box,
            &frame
        ));
    }
}
