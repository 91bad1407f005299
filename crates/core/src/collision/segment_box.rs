//! One link segment against one axis-aligned box (a course box, or an oriented box in its own
//! frame, see [`super::segment_obb`]).
//!
//! # Behaviour
//! [`segment_touches_box`] is the course checker's slab test: the segment from `a` to `b`
//! meets the closed box, so touching a face, edge or corner counts.
//! [`segment_box_distance_closed_form`] is the Euclidean distance between the segment and the
//! box by direct minimisation, exact up to rounding: the value every clearance reports, 0
//! where the slab test finds contact ([`super::segment_obstacle::segment_distance`]). parry's
//! GJK, which the clearances reported before, agrees with it to within GJK's relative
//! tolerance (about 5e-8); a test holds them together, and another against a dense sampling
//! of the segment.
//!
//! # Cost
//! The slab test is a handful of comparisons per axis; the closed form a division for each
//! face plane the segment crosses (a sign and magnitude test passes over the others, whose
//! quotient would fall outside (0, 1)), a sort of at most eight numbers and at most seven
//! quadratic minimisations: 33 ns a call on the `primitive` table's segments (`cargo bench
//! --bench core`; parry's GJK took 370–390 ns). Dividing only where a plane is crossed took
//! one exact clearance query among 5 boxes from 716 to 610 ns (`cargo bench --bench planners
//! -- query`, medians of six rounds side by side, record
//! `2026-12-24-planners-side-by-side-crossings`).

use super::{AxisBox, from_parry, to_parry};
use nalgebra::Vector3;

/// Whether the segment `a`–`b` meets the closed box.
#[inline]
pub fn segment_touches_box(a: &Vector3<f64>, b: &Vector3<f64>, shape: &AxisBox) -> bool {
    let origin = to_parry(a);
    match shape
        .aabb
        .clip_line_parameters(origin, to_parry(b) - origin)
    {
        Some((t_enter, t_exit)) => t_enter <= 1.0 && t_exit >= 0.0,
        None => false,
    }
}

/// The distance between the segment `a`–`b` and the box, by minimising the squared distance
/// from the moving point `a + t (b − a)` to the box over `t ∈ [0, 1]`.
///
/// Per axis the excess `max(lo − p, p − hi, 0)` is linear in `t` between the parameters where
/// the point crosses a face plane, so the squared distance is a convex piecewise quadratic;
/// its minimum is the least of the per-piece minima.
pub fn segment_box_distance_closed_form(
    a: &Vector3<f64>,
    b: &Vector3<f64>,
    shape: &AxisBox,
) -> f64 {
    let (lo, hi) = (from_parry(shape.aabb.mins), from_parry(shape.aabb.maxs));
    let direction = b - a;
    let mut breaks = [0.0; 8];
    let mut count = 1;
    for axis in 0..3 {
        let along = direction[axis];
        for plane in [lo[axis], hi[axis]] {
            let ahead = plane - a[axis];
            // The quotient lies in (0, 1) only where `ahead` has `along`'s sign and less
            // magnitude (rounding keeps a quotient of smaller by larger below 1), so the
            // planes the segment does not cross, and every plane of an axis it does not
            // move along, take no division.
            if !crosses(ahead, along) {
                continue;
            }
            let t = ahead / along;
            if t > 0.0 && t < 1.0 {
                breaks[count] = t;
                count += 1;
            }
        }
    }
    breaks[count] = 1.0;
    count += 1;
    let breaks = &mut breaks[..count];
    for i in 1..breaks.len() {
        let mut j = i;
        while breaks[j - 1] > breaks[j] {
            breaks.swap(j - 1, j);
            j -= 1;
        }
    }
    let mut best = f64::INFINITY;
    for piece in breaks.windows(2) {
        let (t0, t1) = (piece[0], piece[1]);
        let middle = a + direction * (0.5 * (t0 + t1));
        // On this piece each axis contributes (u + v t)² or nothing.
        let (mut quadratic, mut linear) = (0.0, 0.0);
        for axis in 0..3 {
            let (u, v) = if middle[axis] < lo[axis] {
                (lo[axis] - a[axis], -direction[axis])
            } else if middle[axis] > hi[axis] {
                (a[axis] - hi[axis], direction[axis])
            } else {
                continue;
            };
            quadratic += v * v;
            linear += 2.0 * u * v;
        }
        let vertex = if quadratic > 0.0 {
            -linear / (2.0 * quadratic)
        } else {
            f64::NEG_INFINITY
        };
        // The squared distance at the piece's minimum, taken from the point itself: the
        // expanded quadratic cancels to an error of about 1e-16 m² whatever the distance,
        // which would be 1e-8 m at a distance of 1e-8 m; the point's excesses are exact to
        // a rounding of their own size.
        let t = vertex.clamp(t0, t1);
        best = best.min(squared_excess(&(a + direction * t), &lo, &hi));
        if vertex <= t0 {
            // Convex: the squared distance only grows from here on.
            break;
        }
    }
    best.sqrt()
}

/// Whether `ahead / along` can lie strictly between 0 and 1: both of one sign, `ahead` the
/// smaller in magnitude. For floats `0 < x < y` the rounded `x / y` is at most the float
/// just below 1, and a quotient of `x ≥ y` is at least 1, so this passes every pair whose
/// quotient lies in (0, 1) and only those (but for a quotient small enough to round to 0);
/// an `along` of zero passes nothing.
#[inline]
fn crosses(ahead: f64, along: f64) -> bool {
    if along > 0.0 {
        ahead > 0.0 && ahead < along
    } else {
        ahead < 0.0 && ahead > along
    }
}

/// The squared distance from the point `p` to the box `[lo, hi]`: the sum over the axes of
/// how far `p` lies outside the box's slab.
#[inline]
fn squared_excess(p: &Vector3<f64>, lo: &Vector3<f64>, hi: &Vector3<f64>) -> f64 {
    let mut sum = 0.0;
    for axis in 0..3 {
        let excess = (lo[axis] - p[axis]).max(p[axis] - hi[axis]).max(0.0);
        sum += excess * excess;
    }
    sum
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::BoxObstacle;
    use parry3d_f64::math::Pose;
    use parry3d_f64::query::details::distance_support_map_support_map;
    use parry3d_f64::shape::Segment;
    use rand::{RngExt, SeedableRng};

    /// parry's GJK distance between the segment and the box, the reference the closed form
    /// is held to.
    fn gjk_distance(a: &Vector3<f64>, b: &Vector3<f64>, shape: &AxisBox) -> f64 {
        let segment = Segment::new(to_parry(a) - shape.center, to_parry(b) - shape.center);
        distance_support_map_support_map(&Pose::IDENTITY, &segment, &shape.cuboid)
    }

    fn shape(bounds: [f64; 6]) -> AxisBox {
        let b = BoxObstacle::from_bounds(bounds).unwrap();
        AxisBox::new(&b.min, &b.max)
    }

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    /// The pre-test before a face plane's division passes every pair whose quotient lies in
    /// (0, 1), the breakpoints the closed form keeps, including a numerator one float below
    /// the denominator at either end of a binade and either sign; a denominator of zero (an
    /// axis the segment does not move along) passes nothing.
    #[test]
    fn the_crossing_test_passes_every_quotient_between_zero_and_one() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(19);
        let in_open_unit = |t: f64| t > 0.0 && t < 1.0;
        let mut pairs = Vec::new();
        for along in [1.0, 2.0f64.next_down(), 0.75, 1e-300, 3.0e5, 0.0, -0.0] {
            for ahead in [along.next_down(), along.next_up(), along, along * 0.5, 0.0] {
                pairs.push((ahead, along));
                pairs.push((-ahead, -along));
                pairs.push((ahead, -along));
            }
        }
        for _ in 0..100_000 {
            let along: f64 = rng.random_range(-2.0..=2.0);
            let ahead = match rng.random_range(0..3) {
                0 => rng.random_range(-2.0..=2.0),
                1 => along.next_down(),
                _ => along.next_up(),
            };
            pairs.push((ahead, along));
        }
        let mut crossed = 0;
        for (ahead, along) in pairs {
            let t = ahead / along;
            if in_open_unit(t) {
                assert!(crosses(ahead, along), "{ahead} / {along} = {t}");
                crossed += 1;
            } else {
                assert!(
                    !crosses(ahead, along) || t == 0.0,
                    "{ahead} / {along} = {t}"
                );
            }
        }
        assert!(crossed > 10_000);
    }

    #[test]
    fn crossing_and_inside_segments_touch() {
        let unit = shape([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        assert!(segment_touches_box(
            &v(-1.0, 0.5, 0.5),
            &v(2.0, 0.5, 0.5),
            &unit
        ));
        assert!(segment_touches_box(
            &v(0.2, 0.2, 0.2),
            &v(0.3, 0.3, 0.3),
            &unit
        ));
        assert!(segment_touches_box(
            &v(0.5, 0.5, 0.5),
            &v(5.0, 5.0, 5.0),
            &unit
        ));
    }

    #[test]
    fn touching_a_face_an_edge_or_a_corner_counts_as_contact() {
        let unit = shape([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        assert!(segment_touches_box(
            &v(1.0, -1.0, 0.5),
            &v(1.0, 2.0, 0.5),
            &unit
        ));
        assert!(segment_touches_box(
            &v(2.0, 0.5, 0.5),
            &v(1.0, 0.5, 0.5),
            &unit
        ));
        assert!(segment_touches_box(
            &v(1.0, 1.0, -1.0),
            &v(1.0, 1.0, 2.0),
            &unit
        ));
        assert!(segment_touches_box(
            &v(2.0, 0.0, 1.0),
            &v(1.0, 1.0, 1.0),
            &unit
        ));
        assert_eq!(
            segment_box_distance_closed_form(&v(1.0, -1.0, 0.5), &v(1.0, 2.0, 0.5), &unit),
            0.0
        );
    }

    #[test]
    fn segments_that_stop_short_or_pass_by_do_not_touch() {
        let unit = shape([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        assert!(!segment_touches_box(
            &v(-2.0, 0.5, 0.5),
            &v(-0.1, 0.5, 0.5),
            &unit
        ));
        assert!(!segment_touches_box(
            &v(-1.0, 1.1, 0.5),
            &v(2.0, 1.1, 0.5),
            &unit
        ));
        let d = segment_box_distance_closed_form(&v(-2.0, 0.5, 0.5), &v(-0.1, 0.5, 0.5), &unit);
        assert!((d - 0.1).abs() < 1e-15, "{d}");
        let d = segment_box_distance_closed_form(&v(2.0, 2.0, 0.5), &v(3.0, 2.0, 0.5), &unit);
        assert!((d - 2f64.sqrt()).abs() < 1e-15, "{d}");
    }

    #[test]
    fn the_closed_form_agrees_with_gjk_on_random_segments() {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let boxes = [
            shape([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]),
            shape([0.2, -0.3, 0.49, 0.4, 0.3, 0.5]),
        ];
        for _ in 0..20_000 {
            let mut point = || {
                v(
                    rng.random_range(-1.5..2.5),
                    rng.random_range(-1.5..2.5),
                    rng.random_range(-1.5..2.5),
                )
            };
            let (a, b) = (point(), point());
            for unit in &boxes {
                let (gjk, closed) = (
                    gjk_distance(&a, &b, unit),
                    segment_box_distance_closed_form(&a, &b, unit),
                );
                assert!(
                    (gjk - closed).abs() <= 1e-7 * (1.0 + gjk),
                    "{a} {b}: gjk {gjk}, closed form {closed}"
                );
            }
        }
    }

    /// The closed form against the least distance over 2001 points of the segment, each
    /// measured to the box by parry's point projection ([`closest_point`]): never above it,
    /// and below it by no more than the sampling's half step.
    #[test]
    fn the_closed_form_is_the_least_distance_along_the_segment() {
        use crate::collision::point_box::closest_point;
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
        let unit = shape([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        let point_distance = |p: Vector3<f64>| closest_point(&p, &unit).1;
        for _ in 0..2000 {
            let mut point = || Vector3::from_fn(|_, _| rng.random_range(-1.5..2.5));
            let (a, b) = (point(), point());
            let closed = segment_box_distance_closed_form(&a, &b, &unit);
            let n = 2000;
            let sampled = (0..=n)
                .map(|i| point_distance(a + (b - a) * (i as f64 / n as f64)))
                .fold(f64::INFINITY, f64::min);
            let half_step = 0.5 * (b - a).norm() / n as f64;
            assert!(closed <= sampled + 1e-15, "{a} {b}: {closed} > {sampled}");
            assert!(
                sampled - closed <= half_step + 1e-15,
                "{a} {b}: {closed} vs {sampled}"
            );
        }
    }

    #[test]
    fn the_closed_form_handles_axis_parallel_and_degenerate_segments() {
        let unit = shape([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        let d = segment_box_distance_closed_form(&v(2.0, 0.5, 0.5), &v(2.0, 0.5, 0.5), &unit);
        assert_eq!(d, 1.0);
        let d = segment_box_distance_closed_form(&v(-1.0, 2.0, 0.5), &v(2.0, 2.0, 0.5), &unit);
        assert_eq!(d, 1.0);
        let d = segment_box_distance_closed_form(&v(1.0, -1.0, 0.5), &v(1.0, 2.0, 0.5), &unit);
        assert_eq!(d, 0.0);
    }

    #[test]
    fn a_six_millimetre_plate_is_hit_by_a_segment_through_it() {
        let plate = shape([0.15, -0.3, 0.496825, 0.45, 0.3, 0.503175]);
        assert!(segment_touches_box(
            &v(0.3, 0.0, 0.4),
            &v(0.3, 0.0, 0.6),
            &plate
        ));
        assert!(!segment_touches_box(
            &v(0.3, 0.0, 0.4),
            &v(0.3, 0.0, 0.49),
            &plate
        ));
    }
}
