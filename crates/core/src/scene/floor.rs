//! The optional ground plane: a horizontal plane at a height above the robot's base, below
//! which no part of the arm may go (the course's safety rule keeps the hand 5 cm above the
//! table).
//!
//! It is off unless a request or the server's configuration turns it on, because the course
//! maps place boxes below z = 0 and the map2 course pair starts with the end effector at
//! 1.5 cm.

use thiserror::Error;

/// The course's floor height, metres: what `"floor": true` means.
pub const DEFAULT_FLOOR_HEIGHT: f64 = 0.05;

/// The highest floor accepted, metres: just below the lowest control point, the base
/// column's fixed `joint1` at 0.141 m, so that no control point is ever below an accepted
/// floor.
pub const MAX_FLOOR_HEIGHT: f64 = 0.14;

/// A floor height outside its range.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[error("floor height {height} m: must be a finite number >= 0 and <= {MAX_FLOOR_HEIGHT}")]
pub struct FloorError {
    pub height: f64,
}

/// The plane z = `height` in the base frame; the arm must stay strictly above it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Floor {
    height: f64,
}

impl Floor {
    /// The course's floor at [`DEFAULT_FLOOR_HEIGHT`].
    pub const COURSE: Floor = Floor {
        height: DEFAULT_FLOOR_HEIGHT,
    };

    /// A floor at `height` metres, refusing a negative, non-finite or too high one.
    pub fn new(height: f64) -> Result<Self, FloorError> {
        if (0.0..=MAX_FLOOR_HEIGHT).contains(&height) {
            Ok(Floor { height })
        } else {
            Err(FloorError { height })
        }
    }

    pub fn height(self) -> f64 {
        self.height
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heights_out_of_range_are_refused_naming_the_rule() {
        assert_eq!(Floor::new(0.05).unwrap(), Floor::COURSE);
        assert_eq!(Floor::new(0.0).unwrap().height(), 0.0);
        assert_eq!(Floor::new(MAX_FLOOR_HEIGHT).unwrap().height(), 0.14);
        for height in [-0.01, 0.15, 0.3, f64::NAN, f64::INFINITY] {
            let err = Floor::new(height).unwrap_err();
            assert!(
                err.to_string().contains("must be a finite number >= 0"),
                "{err}"
            );
        }
    }

    #[test]
    fn the_highest_floor_is_below_the_base_columns_fixed_control_point() {
        use crate::robot::{JointVector, forward_kinematics};
        for q in [JointVector::zeros(), JointVector::from_element(1.0)] {
            let base = forward_kinematics(&q).points[0];
            assert!(base.z > MAX_FLOOR_HEIGHT, "joint1 at {base:?}");
        }
    }
}
