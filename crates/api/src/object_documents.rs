//! Core → wire for posed scenes: a scene's obstacles as `map.objects` entries, so a scene the
//! service offers by name (`GET /v1/maps/lab-shelf`) can be drawn, edited and posted back in
//! the `objects` form.
//!
//! # Behaviour
//! Each obstacle becomes one entry with its id: a box (axis-aligned or oriented) its edge
//! lengths, centre and orientation; a cylinder its height, radius, centre and orientation; a
//! sphere its radius and centre. An axis-aligned box carries no orientation (the identity).
//! Posted back, the entries give the same obstacles up to rounding in the last bit of a
//! normalised quaternion or of a box's recomputed corners.

use super::objects::ObjectSpec;
use panda_planner_core::scene::{Obstacle, Pose, Scene};

/// The scene's obstacles in the `objects` form, in order, with their ids.
pub fn object_specs(scene: &Scene) -> Vec<ObjectSpec> {
    scene
        .obstacles
        .iter()
        .enumerate()
        .map(|(i, obstacle)| object_spec(scene.id(i), obstacle))
        .collect()
}

fn object_spec(id: Option<&str>, obstacle: &Obstacle) -> ObjectSpec {
    let entry = ObjectSpec {
        id: id.map(str::to_string),
        kind: obstacle.kind().to_string(),
        size: None,
        height: None,
        radius: None,
        position: Vec::new(),
        orientation: None,
    };
    match obstacle {
        Obstacle::Box(b) => ObjectSpec {
            size: Some((b.max - b.min).iter().copied().collect()),
            position: ((b.min + b.max) / 2.0).iter().copied().collect(),
            ..entry
        },
        Obstacle::OrientedBox(b) => ObjectSpec {
            size: Some((b.half_extents * 2.0).iter().copied().collect()),
            ..posed(entry, &b.pose)
        },
        Obstacle::Cylinder(c) => ObjectSpec {
            height: Some(c.half_height * 2.0),
            radius: Some(c.radius),
            ..posed(entry, &c.pose)
        },
        Obstacle::Sphere(s) => ObjectSpec {
            radius: Some(s.radius),
            position: s.center.iter().copied().collect(),
            ..entry
        },
    }
}

/// `entry` at `pose`: its centre and its `[x, y, z, w]` orientation.
fn posed(entry: ObjectSpec, pose: &Pose) -> ObjectSpec {
    let q = pose.rotation.into_inner().coords;
    ObjectSpec {
        position: pose.translation.vector.iter().copied().collect(),
        orientation: Some(vec![q.x, q.y, q.z, q.w]),
        ..entry
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene_objects::objects_scene;
    use panda_planner_core::lab::SceneKind;

    #[test]
    fn every_generated_scene_posted_back_is_the_same_scene() {
        for kind in SceneKind::ALL {
            let scene = kind.generate(3);
            let entries = object_specs(&scene);
            assert_eq!(entries.len(), scene.obstacles.len());
            let back = objects_scene(&entries).expect("the entries are valid objects");
            assert_eq!(
                back.names,
                scene.names,
                "{}: the ids come back",
                kind.name()
            );
            for (a, b) in scene.obstacles.iter().zip(&back.obstacles) {
                assert_eq!(a.kind(), b.kind());
                assert!(close(a, b), "{}: {a:?} came back as {b:?}", kind.name());
            }
        }
    }

    /// The same primitive up to 1e-12 in every number.
    fn close(a: &Obstacle, b: &Obstacle) -> bool {
        let numbers = |o: &Obstacle| -> Vec<f64> {
            let pose = |p: &Pose| {
                let mut v: Vec<f64> = p.translation.vector.iter().copied().collect();
                v.extend(p.rotation.into_inner().coords.iter());
                v
            };
            match o {
                Obstacle::Box(b) => b.bounds().to_vec(),
                Obstacle::OrientedBox(b) => {
                    [b.half_extents.iter().copied().collect(), pose(&b.pose)].concat()
                }
                Obstacle::Cylinder(c) => [vec![c.half_height, c.radius], pose(&c.pose)].concat(),
                Obstacle::Sphere(s) => {
                    [vec![s.radius], s.center.iter().copied().collect()].concat()
                }
            }
        };
        let (x, y) = (numbers(a), numbers(b));
        x.len() == y.len() && x.iter().zip(&y).all(|(p, q)| (p - q).abs() < 1e-12)
    }
}
