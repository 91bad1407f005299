//! The forces of report §2.1–2.3 on one control point.
//!
//! # Behaviour
//! Attraction toward the point's goal position is parabolic, `−ζ (o − o_f)`, within the
//! conic threshold `d`, and conic beyond it, `−d ζ (o − o_f)/‖o − o_f‖`: the report's
//! unit conic force (eq. 3) scaled by `d ζ` so that the two agree at the threshold, as in the
//! textbook the report cites. Repulsion from a box at distance `ρ < ρ0` is
//! `η (1/ρ − 1/ρ0) (1/ρ²) (o − b)/‖o − b‖`, with `b` the closest box point (eq. 10–11), and
//! zero beyond `ρ0`; a point on or inside a box gets none (its link is in contact and the
//! collision check stops the arm). The floor, when the scene has one, repels the same way:
//! `ρ` is the point's height above it and the force points straight up (the report's field
//! comes from the boxes; the floor is this service's addition, so that the field avoids it
//! as it avoids a box instead of only stopping on it).

use crate::collision::ObstacleShape;
use crate::collision::point_obstacle::closest_point;
use nalgebra::Vector3;

/// Attractive force on a point at `current` whose goal position is `target`.
#[inline]
pub fn attractive_force(
    current: &Vector3<f64>,
    target: &Vector3<f64>,
    gain: f64,
    conic_threshold: f64,
) -> Vector3<f64> {
    let offset = current - target;
    let distance = offset.norm();
    if distance > conic_threshold {
        offset * (-conic_threshold * gain / distance)
    } else {
        offset * -gain
    }
}

/// Repulsive force on a point at `current` from one box.
#[inline]
pub fn repulsive_force(
    current: &Vector3<f64>,
    shape: &ObstacleShape,
    gain: f64,
    influence_distance: f64,
) -> Vector3<f64> {
    let (closest, rho) = closest_point(current, shape);
    match repulsion(rho, gain, influence_distance) {
        Some(magnitude) => (current - closest) * (magnitude / rho),
        None => Vector3::zeros(),
    }
}

/// The magnitude of eq. 10 at distance `rho` from an obstacle: `η (1/ρ − 1/ρ0) (1/ρ²)`
/// inside the influence distance, `None` beyond it and on or inside the obstacle.
#[inline]
fn repulsion(rho: f64, gain: f64, influence_distance: f64) -> Option<f64> {
    if rho <= 0.0 || rho >= influence_distance {
        return None;
    }
    Some(gain * (1.0 / rho - 1.0 / influence_distance) / (rho * rho))
}

/// Repulsive force on a point at `current` from the floor at `floor_height`.
#[inline]
pub fn floor_repulsive_force(
    current: &Vector3<f64>,
    floor_height: f64,
    gain: f64,
    influence_distance: f64,
) -> Vector3<f64> {
    let rho = current.z - floor_height;
    Vector3::new(
        0.0,
        0.0,
        repulsion(rho, gain, influence_distance).unwrap_or(0.0),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::Obstacles;
    use crate::scene::{BoxObstacle, Scene};

    #[test]
    fn attraction_is_parabolic_inside_and_conic_outside_and_continuous() {
        let target = Vector3::zeros();
        let near = attractive_force(&Vector3::new(0.1, 0.0, 0.0), &target, 2.0, 0.5);
        assert!((near - Vector3::new(-0.2, 0.0, 0.0)).norm() < 1e-15);
        let far = attractive_force(&Vector3::new(0.0, 3.0, 4.0), &target, 2.0, 0.5);
        assert!((far.norm() - 1.0).abs() < 1e-12);
        assert!((far - Vector3::new(0.0, -0.6, -0.8)).norm() < 1e-12);
        let inside = attractive_force(&Vector3::new(0.5, 0.0, 0.0), &target, 2.0, 0.5);
        let outside = attractive_force(&Vector3::new(0.5 + 1e-9, 0.0, 0.0), &target, 2.0, 0.5);
        assert!((inside - outside).norm() < 1e-8);
    }

    #[test]
    fn repulsion_follows_eq_10_and_vanishes_beyond_the_influence_distance() {
        let b = BoxObstacle::from_bounds([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]).unwrap();
        let shape = Obstacles::new(&Scene::new(vec![b])).shapes.remove(0);
        let f = repulsive_force(&Vector3::new(0.5, 0.5, 1.05), &shape, 0.01, 0.1);
        let expected = 0.01 * (1.0 / 0.05 - 1.0 / 0.1) / (0.05 * 0.05);
        assert!((f - Vector3::new(0.0, 0.0, expected)).norm() < 1e-9, "{f}");
        assert_eq!(
            repulsive_force(&Vector3::new(0.5, 0.5, 1.2), &shape, 0.01, 0.1),
            Vector3::zeros()
        );
        assert_eq!(
            repulsive_force(&Vector3::new(0.5, 0.5, 0.5), &shape, 0.01, 0.1),
            Vector3::zeros()
        );
    }

    #[test]
    fn the_floor_repels_upward_like_a_box_top_and_only_within_the_influence_distance() {
        let b = BoxObstacle::from_bounds([-1.0, -1.0, -1.0, 1.0, 1.0, 0.05]).unwrap();
        let top = Obstacles::new(&Scene::new(vec![b])).shapes.remove(0);
        let above = Vector3::new(0.2, -0.1, 0.11);
        let floor = floor_repulsive_force(&above, 0.05, 0.01, 0.1);
        assert!((floor - repulsive_force(&above, &top, 0.01, 0.1)).norm() < 1e-9);
        assert!(floor.z > 0.0 && floor.x == 0.0 && floor.y == 0.0);
        for height in [0.05, 0.0, 0.15, 0.5] {
            let point = Vector3::new(0.2, -0.1, height);
            assert_eq!(
                floor_repulsive_force(&point, 0.05, 0.01, 0.1),
                Vector3::zeros()
            );
        }
    }
}
