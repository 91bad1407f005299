//! One segment against another: the distance between their closest points, for the
//! capsule-against-capsule queries of self-collision.
//!
//! # Behaviour
//! [`segment_segment_distance`] minimises `|(p1 + s d1) − (p2 + t d2)|` over `s, t ∈ [0, 1]`
//! in closed form (Ericson, *Real-Time Collision Detection*, §5.1.9): the unconstrained
//! minimum of the line pair, clamped to the first segment, the second parameter recomputed
//! for it and clamped, and the first recomputed once more. Degenerate (zero-length) segments
//! are points. Parallel segments take `s = 0` and still get the exact distance.
//!
//! # Cost
//! A few dot products and divisions; no allocation.

use nalgebra::Vector3;

/// Squared lengths below this count as a point.
const DEGENERATE: f64 = 1e-18;

/// The distance between the segments `p1`–`q1` and `p2`–`q2`.
pub fn segment_segment_distance(
    p1: &Vector3<f64>,
    q1: &Vector3<f64>,
    p2: &Vector3<f64>,
    q2: &Vector3<f64>,
) -> f64 {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.dot(&d1);
    let e = d2.dot(&d2);
    let f = d2.dot(&r);
    let (s, t) = if a <= DEGENERATE && e <= DEGENERATE {
        (0.0, 0.0)
    } else if a <= DEGENERATE {
        (0.0, (f / e).clamp(0.0, 1.0))
    } else {
        let c = d1.dot(&r);
        if e <= DEGENERATE {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else {
            let b = d1.dot(&d2);
            let denominator = a * e - b * b;
            let mut s = if denominator > DEGENERATE * a * e {
                ((b * f - c * e) / denominator).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let mut t = (b * s + f) / e;
            if t < 0.0 {
                t = 0.0;
                s = (-c / a).clamp(0.0, 1.0);
            } else if t > 1.0 {
                t = 1.0;
                s = ((b - c) / a).clamp(0.0, 1.0);
            }
            (s, t)
        }
    };
    ((p1 + d1 * s) - (p2 + d2 * t)).norm()
}

/// Four segments of the second argument of [`segment_to_four_distances`], coordinate by
/// coordinate: `[x, y, z]`, each with one lane per segment.
pub type FourPoints = [[f64; 4]; 3];

/// `u · v`, summed in the order nalgebra sums it.
#[inline(always)]
fn dot(u: [f64; 3], v: [f64; 3]) -> f64 {
    u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
}

/// The distances from the segment `p1`–`q1` to the four segments `p2`–`q2`, lane by lane,
/// each the bits of [`segment_segment_distance`]. Inlined into its caller, so that the
/// caller's target features (AVX, or none) decide the vector width.
#[inline(always)]
pub fn segment_to_four_distances(
    p1: [f64; 3],
    q1: [f64; 3],
    p2: &FourPoints,
    q2: &FourPoints,
) -> [f64; 4] {
    let d1 = [q1[0] - p1[0], q1[1] - p1[1], q1[2] - p1[2]];
    let a = dot(d1, d1);
    let mut distances = [0.0; 4];
    for (lane, distance) in distances.iter_mut().enumerate() {
        let start = [p2[0][lane], p2[1][lane], p2[2][lane]];
        let d2 = [
            q2[0][lane] - start[0],
            q2[1][lane] - start[1],
            q2[2][lane] - start[2],
        ];
        let r = [p1[0] - start[0], p1[1] - start[1], p1[2] - start[2]];
        let (e, f, c, b) = (dot(d2, d2), dot(d2, r), dot(d1, r), dot(d1, d2));
        let denominator = a * e - b * b;
        let general = if denominator > DEGENERATE * a * e {
            ((b * f - c * e) / denominator).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let along = (b * general + f) / e;
        let (general, along) = if along < 0.0 {
            ((-c / a).clamp(0.0, 1.0), 0.0)
        } else if along > 1.0 {
            (((b - c) / a).clamp(0.0, 1.0), 1.0)
        } else {
            (general, along)
        };
        let (s, t) = match (a <= DEGENERATE, e <= DEGENERATE) {
            (true, true) => (0.0, 0.0),
            (true, false) => (0.0, (f / e).clamp(0.0, 1.0)),
            (false, true) => ((-c / a).clamp(0.0, 1.0), 0.0),
            (false, false) => (general, along),
        };
        let gap = [
            (p1[0] + d1[0] * s) - (start[0] + d2[0] * t),
            (p1[1] + d1[1] * s) - (start[1] + d2[1] * t),
            (p1[2] + d1[2] * s) - (start[2] + d2[2] * t),
        ];
        *distance = dot(gap, gap).sqrt();
    }
    distances
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    /// A point drawn uniformly from the cube `[-1, 1)³`.
    fn random_point(rng: &mut rand_chacha::ChaCha8Rng) -> Vector3<f64> {
        Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0))
    }

    /// The distance by brute force over a fine grid of both parameters.
    fn sampled(p1: &Vector3<f64>, q1: &Vector3<f64>, p2: &Vector3<f64>, q2: &Vector3<f64>) -> f64 {
        let n = 400;
        let mut best = f64::INFINITY;
        for i in 0..=n {
            let a = p1 + (q1 - p1) * (i as f64 / n as f64);
            for k in 0..=n {
                let b = p2 + (q2 - p2) * (k as f64 / n as f64);
                best = best.min((a - b).norm());
            }
        }
        best
    }

    #[test]
    fn crossing_parallel_and_end_to_end_cases() {
        let d = segment_segment_distance(
            &v(-1.0, 0.0, 0.0),
            &v(1.0, 0.0, 0.0),
            &v(0.0, -1.0, 0.5),
            &v(0.0, 1.0, 0.5),
        );
        assert!((d - 0.5).abs() < 1e-15, "{d}");
        let parallel = segment_segment_distance(
            &v(0.0, 0.0, 0.0),
            &v(1.0, 0.0, 0.0),
            &v(0.5, 0.3, 0.0),
            &v(2.0, 0.3, 0.0),
        );
        assert!((parallel - 0.3).abs() < 1e-15, "{parallel}");
        let apart = segment_segment_distance(
            &v(0.0, 0.0, 0.0),
            &v(1.0, 0.0, 0.0),
            &v(2.0, 0.0, 0.0),
            &v(3.0, 0.0, 0.0),
        );
        assert!((apart - 1.0).abs() < 1e-15, "{apart}");
        let point = segment_segment_distance(
            &v(0.0, 0.0, 0.0),
            &v(0.0, 0.0, 0.0),
            &v(-1.0, 2.0, 0.0),
            &v(1.0, 2.0, 0.0),
        );
        assert!((point - 2.0).abs() < 1e-15, "{point}");
    }

    /// The four-lane form against the scalar one, bit for bit, on random segments with
    /// parallel, point-like and touching ones mixed in.
    #[test]
    fn four_lanes_give_the_bits_of_the_scalar_form() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
        let mut point = || random_point(&mut rng);
        let lanes = |points: [Vector3<f64>; 4]| -> FourPoints {
            std::array::from_fn(|axis| points.map(|p| p[axis]))
        };
        for case in 0..20_000 {
            let (p1, mut q1) = (point(), point());
            let mut starts = [point(), point(), point(), point()];
            let mut ends = [point(), point(), point(), point()];
            match case % 5 {
                0 => q1 = p1,
                1 => ends[1] = starts[1],
                2 => ends[2] = starts[2] + (q1 - p1) * 0.7,
                3 => starts[3] = q1,
                _ => {}
            }
            if case % 17 == 0 {
                (starts[0], ends[0]) = (p1, p1);
            }
            let four =
                segment_to_four_distances(p1.into(), q1.into(), &lanes(starts), &lanes(ends));
            for lane in 0..4 {
                let scalar = segment_segment_distance(&p1, &q1, &starts[lane], &ends[lane]);
                assert_eq!(
                    four[lane].to_bits(),
                    scalar.to_bits(),
                    "case {case}, lane {lane}"
                );
            }
        }
    }

    #[test]
    fn agrees_with_brute_force_on_random_segments() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut point = || random_point(&mut rng);
        for _ in 0..200 {
            let (p1, q1, p2, q2) = (point(), point(), point(), point());
            let exact = segment_segment_distance(&p1, &q1, &p2, &q2);
            let brute = sampled(&p1, &q1, &p2, &q2);
            // The grid can only overestimate, by at most half a grid step per segment.
            assert!(exact <= brute + 1e-12, "{exact} > {brute}");
            assert!(brute - exact < 0.01, "{exact} vs {brute}");
        }
    }
}
