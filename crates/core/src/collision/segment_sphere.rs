//! One link segment against one sphere.
//!
//! # Behaviour
//! The distance is the segment's distance from the centre less the radius, by the closed
//! form of the nearest point on the segment (clamped projection), 0 when they meet. It is
//! exact up to rounding, so it is both the reported value and the cheap bound.
//!
//! # Cost
//! A dot product, a clamp and a norm: 10 ns (`cargo bench --bench core`, `primitive` table).

use nalgebra::Vector3;

/// The distance between the segment `a`–`b` and the sphere (0 when they meet).
#[inline]
pub fn segment_sphere_distance(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    center: &Vector3<f64>,
    radius: f64,
) -> f64 {
    let direction = b - a;
    let length_squared = direction.norm_squared();
    let t = if length_squared > 0.0 {
        ((center - a).dot(&direction) / length_squared).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((a + direction * t - center).norm() - radius).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    #[test]
    fn beside_beyond_an_end_and_through() {
        let c = v(0.0, 0.0, 0.0);
        assert_eq!(
            segment_sphere_distance(&v(-1.0, 0.3, 0.0), &v(1.0, 0.3, 0.0), &c, 0.1),
            0.19999999999999998
        );
        let d = segment_sphere_distance(&v(0.5, 0.0, 0.0), &v(1.0, 0.0, 0.0), &c, 0.1);
        assert!((d - 0.4).abs() < 1e-15);
        assert_eq!(
            segment_sphere_distance(&v(-1.0, 0.0, 0.0), &v(1.0, 0.0, 0.0), &c, 0.1),
            0.0
        );
        assert_eq!(
            segment_sphere_distance(&v(0.1, 0.0, 0.0), &v(0.1, 0.0, 0.0), &c, 0.1),
            0.0
        );
        let d = segment_sphere_distance(&v(0.0, 0.5, 0.0), &v(0.0, 0.5, 0.0), &c, 0.1);
        assert!((d - 0.4).abs() < 1e-15);
    }
}
