//! Cluttered test scenes for the core's own tests: one of each kind of obstacle (a course
//! box, an oriented box, a cylinder, a sphere) placed at random around the arm, sometimes
//! with a floor, so that checks meet every query and both sides of contact.

use super::{BoxObstacle, Cylinder, Floor, Obstacle, Scene, Sphere};
use nalgebra::{Isometry3, Vector3};
use rand::RngExt;

/// One scene of every obstacle kind within the arm's reach; a floor half the time.
pub fn cluttered(rng: &mut impl rand::Rng) -> Scene {
    let mut at = || {
        let (radius, angle) = (rng.random_range(0.3..0.75), rng.random_range(-3.1..3.1));
        let z = rng.random_range(0.0..0.9);
        [radius * f64::cos(angle), radius * f64::sin(angle), z]
    };
    let (a, b, c, d) = (at(), at(), at(), at());
    let turned = |p: [f64; 3]| Isometry3::new(Vector3::from(p), Vector3::new(0.4, 0.7, -0.2));
    let course_box = [a[0], a[1], a[2], a[0] + 0.08, a[1] + 0.1, a[2] + 0.06];
    let mut scene = Scene::new(vec![BoxObstacle::from_bounds(course_box).unwrap()]);
    scene.obstacles.extend([
        Obstacle::posed_box([0.1, 0.05, 0.2], turned(b)).unwrap(),
        Obstacle::Cylinder(Cylinder::new(0.2, 0.04, turned(c)).unwrap()),
        Obstacle::Sphere(Sphere::new(0.05, d).unwrap()),
    ]);
    let floor = rng.random_bool(0.5).then(|| Floor::new(0.1).unwrap());
    scene.with_floor(floor)
}
