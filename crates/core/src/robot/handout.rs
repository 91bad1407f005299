//! The course's handout pose: the configuration the lab handout draws the arm in and works
//! its examples at (notes §2c, §2d). It is the reference configuration of `GET /v1/robot`,
//! the start of a published course pair and a test vector of the kinematics, so it is
//! defined once here.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

/// [0, 0, 0, −π/2, 0, π/2, π/4] rad, joint 1 first.
pub const HANDOUT_POSE: [f64; 7] = [0.0, 0.0, 0.0, -FRAC_PI_2, 0.0, FRAC_PI_2, FRAC_PI_4];
