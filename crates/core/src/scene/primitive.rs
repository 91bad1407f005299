//! Posed primitives: oriented boxes, cylinders and spheres, as MoveIt's `SolidPrimitive`
//! describes them, in metres in the robot base frame.
//!
//! Each is built by a validating constructor that refuses non-finite numbers, zero or
//! negative sizes and a quaternion that is zero, not finite or not within
//! [`UNIT_TOLERANCE`] of unit length; a near-unit quaternion is normalised. Errors name the
//! field (`size`, `height`, `radius`, `position`, `orientation`) and the rule, so that the wire
//! layer only has to say which object it was.

use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use thiserror::Error;

/// How far from 1 a quaternion's norm may be and still be normalised rather than refused.
pub const UNIT_TOLERANCE: f64 = 1e-3;

/// Why numbers do not make a primitive; the Display form is `field: rule`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PrimitiveError {
    #[error("{field}: {value} is not a finite number")]
    NotFinite { field: String, value: f64 },
    #[error("{field} = {value}: must be > 0")]
    NotPositive { field: String, value: f64 },
    #[error("orientation: quaternion norm {norm} is not within 1e-3 of 1")]
    NotUnit { norm: f64 },
    #[error("orientation: the zero quaternion is not a rotation")]
    ZeroQuaternion,
}

/// Where a primitive sits: its centre and orientation in the base frame.
pub type Pose = Isometry3<f64>;

/// A pose from a position and an `[x, y, z, w]` quaternion, refusing non-finite numbers and a
/// quaternion that is zero or farther than [`UNIT_TOLERANCE`] from unit length.
pub fn pose(position: [f64; 3], orientation: [f64; 4]) -> Result<Pose, PrimitiveError> {
    let position = finite_vector("position", &position)?;
    let rotation = unit_quaternion(orientation)?;
    Ok(Isometry3::from_parts(
        Translation3::from(position),
        rotation,
    ))
}

/// The rotation of an `[x, y, z, w]` quaternion, normalised; see [`pose`] for what is refused.
pub fn unit_quaternion(xyzw: [f64; 4]) -> Result<UnitQuaternion<f64>, PrimitiveError> {
    for (i, &value) in xyzw.iter().enumerate() {
        if !value.is_finite() {
            return Err(PrimitiveError::NotFinite {
                field: format!("orientation[{i}]"),
                value,
            });
        }
    }
    let [x, y, z, w] = xyzw;
    let q = Quaternion::new(w, x, y, z);
    let norm = q.norm();
    if norm == 0.0 {
        return Err(PrimitiveError::ZeroQuaternion);
    }
    if (norm - 1.0).abs() > UNIT_TOLERANCE {
        return Err(PrimitiveError::NotUnit { norm });
    }
    Ok(UnitQuaternion::from_quaternion(q))
}

fn finite_vector(field: &str, values: &[f64; 3]) -> Result<Vector3<f64>, PrimitiveError> {
    for (i, &value) in values.iter().enumerate() {
        if !value.is_finite() {
            return Err(PrimitiveError::NotFinite {
                field: format!("{field}[{i}]"),
                value,
            });
        }
    }
    Ok(Vector3::from(*values))
}

fn positive(field: String, value: f64) -> Result<f64, PrimitiveError> {
    if !value.is_finite() {
        return Err(PrimitiveError::NotFinite { field, value });
    }
    if value <= 0.0 {
        return Err(PrimitiveError::NotPositive { field, value });
    }
    Ok(value)
}

/// A box of edge lengths `size` centred at its pose, edges along the pose's axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrientedBox {
    pub half_extents: Vector3<f64>,
    pub pose: Pose,
}

impl OrientedBox {
    /// Refuses an edge length that is not a finite number > 0.
    pub fn new(size: [f64; 3], pose: Pose) -> Result<Self, PrimitiveError> {
        let mut half_extents = Vector3::zeros();
        for (i, &edge) in size.iter().enumerate() {
            half_extents[i] = positive(format!("size[{i}]"), edge)? / 2.0;
        }
        Ok(OrientedBox { half_extents, pose })
    }
}

/// A cylinder of `height` along its pose's z axis and `radius`, centred at its pose (as
/// MoveIt's `SolidPrimitive.CYLINDER`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    pub half_height: f64,
    pub radius: f64,
    pub pose: Pose,
}

impl Cylinder {
    /// Refuses a height or radius that is not a finite number > 0.
    pub fn new(height: f64, radius: f64, pose: Pose) -> Result<Self, PrimitiveError> {
        Ok(Cylinder {
            half_height: positive("height".into(), height)? / 2.0,
            radius: positive("radius".into(), radius)?,
            pose,
        })
    }
}

/// A sphere of `radius` about `center`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub center: Vector3<f64>,
    pub radius: f64,
}

impl Sphere {
    /// Refuses a radius that is not a finite number > 0 and a non-finite centre.
    pub fn new(radius: f64, center: [f64; 3]) -> Result<Self, PrimitiveError> {
        Ok(Sphere {
            center: finite_vector("position", &center)?,
            radius: positive("radius".into(), radius)?,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_unit_quaternions_are_normalised_and_others_refused() {
        let q = unit_quaternion([0.0, 0.0, 0.0, 1.0005]).unwrap();
        assert!((q.into_inner().norm() - 1.0).abs() < 1e-15);
        assert_eq!(
            unit_quaternion([0.0, 0.0, 0.0, 0.5])
                .unwrap_err()
                .to_string(),
            "orientation: quaternion norm 0.5 is not within 1e-3 of 1"
        );
        assert_eq!(
            unit_quaternion([0.0; 4]).unwrap_err(),
            PrimitiveError::ZeroQuaternion
        );
        assert_eq!(
            unit_quaternion([0.0, f64::NAN, 0.0, 1.0])
                .unwrap_err()
                .to_string(),
            "orientation[1]: NaN is not a finite number"
        );
    }

    #[test]
    fn sizes_must_be_positive_and_finite() {
        let identity = Pose::identity();
        assert_eq!(
            OrientedBox::new([0.1, 0.0, 0.2], identity)
                .unwrap_err()
                .to_string(),
            "size[1] = 0: must be > 0"
        );
        assert_eq!(
            Cylinder::new(0.2, -0.1, identity).unwrap_err().to_string(),
            "radius = -0.1: must be > 0"
        );
        assert_eq!(
            Sphere::new(f64::INFINITY, [0.0; 3])
                .unwrap_err()
                .to_string(),
            "radius: inf is not a finite number"
        );
        let b = OrientedBox::new([0.2, 0.4, 0.6], identity).unwrap();
        assert_eq!(b.half_extents, Vector3::new(0.1, 0.2, 0.3));
        let c = Cylinder::new(0.3, 0.05, identity).unwrap();
        assert_eq!((c.half_height, c.radius), (0.15, 0.05));
    }

    #[test]
    fn a_pose_refuses_a_non_finite_position() {
        assert_eq!(
            pose([0.0, f64::NAN, 0.0], [0.0, 0.0, 0.0, 1.0])
                .unwrap_err()
                .to_string(),
            "position[1]: NaN is not a finite number"
        );
    }
}
