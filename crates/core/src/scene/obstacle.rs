//! The obstacles of a scene (the course's axis-aligned boxes and the posed primitives of
//! [`super::primitive`]) and the scene that holds them, with the optional floor and the
//! names messages give the obstacles.

use super::floor::Floor;
use super::primitive::{Cylinder, OrientedBox, Pose, PrimitiveError, Sphere};
use nalgebra::Vector3;
use thiserror::Error;

const AXES: [&str; 3] = ["x", "y", "z"];

/// Why six numbers do not make a box.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BoxError {
    #[error("{axis}_{bound} = {value} is not a finite number")]
    NotFinite {
        axis: &'static str,
        bound: &'static str,
        value: f64,
    },
    #[error("{axis}_min = {min} is greater than {axis}_max = {max}")]
    MinAboveMax {
        axis: &'static str,
        min: f64,
        max: f64,
    },
}

/// An axis-aligned box `[x_min, y_min, z_min, x_max, y_max, z_max]`, metres, base frame.
///
/// A box may be flat (min = max on an axis); it still counts as an obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxObstacle {
    pub min: Vector3<f64>,
    pub max: Vector3<f64>,
}

impl BoxObstacle {
    /// Builds a box from the course's six numbers, refusing non-finite values and min > max.
    pub fn from_bounds(bounds: [f64; 6]) -> Result<Self, BoxError> {
        for (i, &value) in bounds.iter().enumerate() {
            if !value.is_finite() {
                let bound = if i < 3 { "min" } else { "max" };
                return Err(BoxError::NotFinite {
                    axis: AXES[i % 3],
                    bound,
                    value,
                });
            }
        }
        for (axis, name) in AXES.iter().enumerate() {
            let (min, max) = (bounds[axis], bounds[axis + 3]);
            if min > max {
                return Err(BoxError::MinAboveMax {
                    axis: name,
                    min,
                    max,
                });
            }
        }
        Ok(BoxObstacle {
            min: Vector3::new(bounds[0], bounds[1], bounds[2]),
            max: Vector3::new(bounds[3], bounds[4], bounds[5]),
        })
    }

    /// The six numbers in course order.
    pub fn bounds(&self) -> [f64; 6] {
        [
            self.min.x, self.min.y, self.min.z, self.max.x, self.max.y, self.max.z,
        ]
    }
}

/// One obstacle. An axis-aligned [`BoxObstacle`] keeps the course's exact queries; the posed
/// primitives get their own (see [`crate::collision`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Obstacle {
    Box(BoxObstacle),
    OrientedBox(OrientedBox),
    Cylinder(Cylinder),
    Sphere(Sphere),
}

impl Obstacle {
    /// The primitive's name as the wire says it: `box`, `cylinder` or `sphere`.
    pub fn kind(&self) -> &'static str {
        match self {
            Obstacle::Box(_) | Obstacle::OrientedBox(_) => "box",
            Obstacle::Cylinder(_) => "cylinder",
            Obstacle::Sphere(_) => "sphere",
        }
    }

    /// A box of edge lengths `size` at `pose`: an axis-aligned [`Obstacle::Box`] when the
    /// pose does not turn it (so it gets the course's exact queries), else an oriented one.
    pub fn posed_box(size: [f64; 3], pose: Pose) -> Result<Self, PrimitiveError> {
        let oriented = OrientedBox::new(size, pose)?;
        if pose.rotation.into_inner().coords != nalgebra::Vector4::new(0.0, 0.0, 0.0, 1.0) {
            return Ok(Obstacle::OrientedBox(oriented));
        }
        let centre = pose.translation.vector;
        Ok(Obstacle::Box(BoxObstacle {
            min: centre - oriented.half_extents,
            max: centre + oriented.half_extents,
        }))
    }

    /// The axis-aligned box, when this is one.
    pub fn as_box(&self) -> Option<&BoxObstacle> {
        match self {
            Obstacle::Box(b) => Some(b),
            _ => None,
        }
    }
}

/// How messages name a scene's obstacles.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum Names {
    /// The course's forms: `box 3`.
    #[default]
    Boxes,
    /// Objects, one entry per obstacle: `object "shelf"` when it has an id, else `object 3`.
    Objects(Vec<Option<String>>),
}

/// The obstacles a plan must avoid, in the order they were given (errors name them by their
/// 0-based index in this order, or by their id), and the floor when there is one.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    pub obstacles: Vec<Obstacle>,
    pub names: Names,
    pub floor: Option<Floor>,
}

impl Scene {
    /// The course's axis-aligned boxes, without a floor.
    pub fn new(boxes: Vec<BoxObstacle>) -> Self {
        Scene {
            obstacles: boxes.into_iter().map(Obstacle::Box).collect(),
            names: Names::Boxes,
            floor: None,
        }
    }

    /// Objects with their optional ids, without a floor.
    pub fn objects(objects: Vec<(Option<String>, Obstacle)>) -> Self {
        let (ids, obstacles) = objects.into_iter().unzip();
        Scene {
            obstacles,
            names: Names::Objects(ids),
            floor: None,
        }
    }

    /// The same scene with `floor` (or without one, for `None`).
    pub fn with_floor(self, floor: Option<Floor>) -> Self {
        Scene { floor, ..self }
    }

    /// The id of obstacle `index`, when it was given one.
    pub fn id(&self, index: usize) -> Option<&str> {
        match &self.names {
            Names::Boxes => None,
            Names::Objects(ids) => ids.get(index).and_then(|id| id.as_deref()),
        }
    }

    /// Obstacle `index` as messages name it: `box 3`, `object "shelf"` or `object 3`.
    pub fn label(&self, index: usize) -> String {
        match (&self.names, self.id(index)) {
            (Names::Boxes, _) => format!("box {index}"),
            (Names::Objects(_), Some(id)) => format!("object {id:?}"),
            (Names::Objects(_), None) => format!("object {index}"),
        }
    }

    /// The axis-aligned boxes, in order (every obstacle of a course scene).
    pub fn boxes(&self) -> impl Iterator<Item = &BoxObstacle> {
        self.obstacles.iter().filter_map(Obstacle::as_box)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::primitive::Pose;

    #[test]
    fn obstacles_are_named_by_index_or_id() {
        let b = BoxObstacle::from_bounds([0.0, 0.0, 0.0, 1.0, 1.0, 1.0]).unwrap();
        assert_eq!(Scene::new(vec![b, b]).label(1), "box 1");
        let sphere = Obstacle::Sphere(Sphere::new(0.1, [0.5, 0.0, 0.5]).unwrap());
        let can = Obstacle::Cylinder(Cylinder::new(0.2, 0.05, Pose::identity()).unwrap());
        let scene = Scene::objects(vec![(None, sphere), (Some("can".into()), can)]);
        assert_eq!(scene.label(0), "object 0");
        assert_eq!(scene.label(1), "object \"can\"");
        assert_eq!(scene.id(1), Some("can"));
        assert_eq!(scene.obstacles[1].kind(), "cylinder");
    }

    #[test]
    fn an_unturned_box_is_axis_aligned_and_a_turned_one_oriented() {
        let at = crate::scene::pose([0.5, 0.0, 0.25], [0.0, 0.0, 0.0, 1.0]).unwrap();
        let b = Obstacle::posed_box([0.2, 0.4, 0.5], at).unwrap();
        let expected = BoxObstacle::from_bounds([0.4, -0.2, 0.0, 0.6, 0.2, 0.5]).unwrap();
        assert_eq!(b, Obstacle::Box(expected));
        let turned = crate::scene::pose([0.5, 0.0, 0.25], [0.0, 0.0, 0.6, 0.8]).unwrap();
        assert!(matches!(
            Obstacle::posed_box([0.2, 0.4, 0.5], turned).unwrap(),
            Obstacle::OrientedBox(_)
        ));
    }
}
