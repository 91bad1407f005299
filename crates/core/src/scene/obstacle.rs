//! One box obstacle and the scene that holds them, with the optional floor.

use super::floor::Floor;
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

/// The obstacles a plan must avoid: the boxes in the order they were given (errors name
/// boxes by their 0-based index in this order), and the floor when there is one.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scene {
    pub boxes: Vec<BoxObstacle>,
    pub floor: Option<Floor>,
}

impl Scene {
    /// The boxes, without a floor.
    pub fn new(boxes: Vec<BoxObstacle>) -> Self {
        Scene { boxes, floor: None }
    }

    /// The same scene with `floor` (or without one, for `None`).
    pub fn with_floor(self, floor: Option<Floor>) -> Self {
        Scene { floor, ..self }
    }
}
