//! A cover's spheres against every obstacle, eight spheres per SIMD instruction: a lower
//! bound on the arm's clearance that is cheap enough to take at every step of a motion check
//! and at every millisecond of the final check.
//!
//! # Behaviour
//! [`ObstacleLanes`] holds the scene's obstacles in single precision, relative to the robot's
//! base: course and axis-aligned boxes by their corners, oriented boxes by centre, rotation
//! and half extents, cylinders by centre, axis, radius and half height, spheres by centre
//! and radius. [`ObstacleLanes::lower_bound`] takes each placed sphere's exact distance to
//! each obstacle's solid (the point's distance to the box, cylinder or sphere, less the
//! sphere's radius), the least over all of them, and subtracts the worst rounding of the
//! single-precision arithmetic ([`ROUNDING_ALLOWANCE`] plus 1e-5 of the value). When the
//! result is above zero the spheres are clear of every obstacle by at least that much, and
//! since they cover the capsules ([`super::arm_spheres`]), so are the capsules. At or below
//! zero it proves nothing and the exact query must decide.
//!
//! Scenes with a coordinate farther than [`MAX_COORDINATE`] from the base get no lanes
//! ([`ObstacleLanes::new`] returns `None`): there single precision could not keep the
//! allowance, and the exact queries answer alone.
//!
//! # Cost
//! Per lane group and obstacle: a box is 11 operations, an oriented box 20, a cylinder 25
//! with a square root, a sphere 8 with one; the boxes share one square root per group. `wide` compiles a group of eight to one AVX instruction
//! per operation where the build enables AVX, and to two SSE2 (x86-64) or NEON (aarch64)
//! instructions otherwise, so the same code runs on every target.

use super::arm_spheres::{LANES, SphereGroup};
use super::{Geometry, Obstacles};
use nalgebra::{Isometry3, Vector3};
use wide::f32x8;

/// The largest coordinate magnitude, metres, the lanes accept.
pub const MAX_COORDINATE: f64 = 64.0;

/// What the bound gives up to single-precision rounding, metres (well above the few
/// rounding errors of `MAX_COORDINATE`-sized values the arithmetic can accumulate).
pub const ROUNDING_ALLOWANCE: f64 = 1e-4;

#[derive(Debug, Clone, Copy)]
struct AxisBox32 {
    min: [f32; 3],
    max: [f32; 3],
}

#[derive(Debug, Clone, Copy)]
struct OrientedBox32 {
    centre: [f32; 3],
    /// The box's axes in the base frame (rows of the base-to-box rotation).
    axes: [[f32; 3]; 3],
    half_extents: [f32; 3],
}

#[derive(Debug, Clone, Copy)]
struct Cylinder32 {
    centre: [f32; 3],
    axis: [f32; 3],
    radius: f32,
    half_height: f32,
}

#[derive(Debug, Clone, Copy)]
struct Sphere32 {
    centre: [f32; 3],
    radius: f32,
}

/// The scene's obstacles in the single-precision form the bound takes.
#[derive(Debug, Clone, Default)]
pub struct ObstacleLanes {
    boxes: Vec<AxisBox32>,
    oriented: Vec<OrientedBox32>,
    cylinders: Vec<Cylinder32>,
    spheres: Vec<Sphere32>,
}

fn lanes3(v: &Vector3<f64>) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn centre_and_axes(frame: &Isometry3<f64>) -> ([f32; 3], [[f32; 3]; 3]) {
    let rotation = frame.rotation.to_rotation_matrix();
    let m = rotation.matrix();
    let axes = std::array::from_fn(|k| lanes3(&m.column(k).into_owned()));
    (lanes3(&frame.translation.vector), axes)
}

impl ObstacleLanes {
    /// The lanes of `obstacles`; `None` when a bounding box reaches farther than
    /// [`MAX_COORDINATE`] from the base.
    pub fn new(obstacles: &Obstacles) -> Option<Self> {
        let far = |v: &Vector3<f64>| v.iter().any(|c| c.is_nan() || c.abs() > MAX_COORDINATE);
        if obstacles
            .shapes
            .iter()
            .any(|shape| far(&shape.min) || far(&shape.max))
        {
            return None;
        }
        let mut lanes = ObstacleLanes::default();
        for shape in &obstacles.shapes {
            match &shape.geometry {
                Geometry::AxisAligned(_) => lanes.boxes.push(AxisBox32 {
                    min: lanes3(&shape.min),
                    max: lanes3(&shape.max),
                }),
                Geometry::Oriented { local, frame } => {
                    let (centre, axes) = centre_and_axes(frame);
                    let h = local.cuboid.half_extents;
                    lanes.oriented.push(OrientedBox32 {
                        centre,
                        axes,
                        half_extents: [h.x as f32, h.y as f32, h.z as f32],
                    });
                }
                Geometry::Cylinder { cylinder, frame } => {
                    let (centre, axes) = centre_and_axes(frame);
                    lanes.cylinders.push(Cylinder32 {
                        centre,
                        // parry's cylinders stand along their local y.
                        axis: axes[1],
                        radius: cylinder.radius as f32,
                        half_height: cylinder.half_height as f32,
                    });
                }
                Geometry::Sphere { center, radius } => lanes.spheres.push(Sphere32 {
                    centre: lanes3(center),
                    radius: *radius as f32,
                }),
            }
        }
        Some(lanes)
    }

    /// A lower bound on the clearance of the solid covered by `spheres` from every obstacle,
    /// metres, valid when above zero (see the module doc); infinite without obstacles.
    pub fn lower_bound(&self, spheres: impl Iterator<Item = SphereGroup>) -> f64 {
        self.lower_bounds(spheres)
            .into_iter()
            .fold(f64::INFINITY, f64::min)
    }

    /// [`ObstacleLanes::lower_bound`] per lane: with [`SphereCover`](super::arm_spheres::SphereCover)'s
    /// spheres, lane `i` bounds link `i`'s clearance.
    pub fn lower_bounds(&self, spheres: impl Iterator<Item = SphereGroup>) -> [f64; LANES] {
        let mut least = f32x8::splat(f32::INFINITY);
        for group in spheres {
            let (x, y, z) = (group.x, group.y, group.z);
            // A lane's radius is the same against every obstacle, so the boxes compare squared
            // distances and take one square root at the end.
            let mut nearest_squared = f32x8::splat(f32::INFINITY);
            for b in &self.boxes {
                let dx = outside(x, b.min[0], b.max[0]);
                let dy = outside(y, b.min[1], b.max[1]);
                let dz = outside(z, b.min[2], b.max[2]);
                nearest_squared = nearest_squared.fast_min(squared(dx, dy, dz));
            }
            for b in &self.oriented {
                let (wx, wy, wz) = relative(x, y, z, &b.centre);
                let local = |axis: &[f32; 3]| dot(wx, wy, wz, axis);
                let dx = beyond(local(&b.axes[0]), b.half_extents[0]);
                let dy = beyond(local(&b.axes[1]), b.half_extents[1]);
                let dz = beyond(local(&b.axes[2]), b.half_extents[2]);
                nearest_squared = nearest_squared.fast_min(squared(dx, dy, dz));
            }
            for c in &self.cylinders {
                let (wx, wy, wz) = relative(x, y, z, &c.centre);
                let along = dot(wx, wy, wz, &c.axis);
                let rx = along.mul_neg_add(f32x8::splat(c.axis[0]), wx);
                let ry = along.mul_neg_add(f32x8::splat(c.axis[1]), wy);
                let rz = along.mul_neg_add(f32x8::splat(c.axis[2]), wz);
                let radial =
                    (squared(rx, ry, rz).sqrt() - f32x8::splat(c.radius)).fast_max(f32x8::ZERO);
                let axial = beyond(along, c.half_height);
                nearest_squared = nearest_squared.fast_min(radial.mul_add(radial, axial * axial));
            }
            let mut nearest = nearest_squared.sqrt();
            for s in &self.spheres {
                let (wx, wy, wz) = relative(x, y, z, &s.centre);
                nearest = nearest.fast_min(squared(wx, wy, wz).sqrt() - f32x8::splat(s.radius));
            }
            least = least.fast_min(nearest - group.radius);
        }
        least.to_array().map(|lane| {
            let lane = f64::from(lane);
            if lane.is_infinite() {
                lane
            } else {
                lane - 1e-5 * lane.abs() - ROUNDING_ALLOWANCE
            }
        })
    }
}

/// How far each lane lies outside `[min, max]`, 0 inside.
#[inline(always)]
fn outside(v: f32x8, min: f32, max: f32) -> f32x8 {
    (f32x8::splat(min) - v)
        .fast_max(v - f32x8::splat(max))
        .fast_max(f32x8::ZERO)
}

/// How far each lane lies beyond `±half`, 0 within.
#[inline(always)]
fn beyond(v: f32x8, half: f32) -> f32x8 {
    (v.abs() - f32x8::splat(half)).fast_max(f32x8::ZERO)
}

#[inline(always)]
fn relative(x: f32x8, y: f32x8, z: f32x8, centre: &[f32; 3]) -> (f32x8, f32x8, f32x8) {
    (
        x - f32x8::splat(centre[0]),
        y - f32x8::splat(centre[1]),
        z - f32x8::splat(centre[2]),
    )
}

#[inline(always)]
fn dot(x: f32x8, y: f32x8, z: f32x8, axis: &[f32; 3]) -> f32x8 {
    x.mul_add(
        f32x8::splat(axis[0]),
        y.mul_add(f32x8::splat(axis[1]), z * f32x8::splat(axis[2])),
    )
}

#[inline(always)]
fn squared(x: f32x8, y: f32x8, z: f32x8) -> f32x8 {
    x.mul_add(x, y.mul_add(y, z * z))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::arm_spheres::SphereCover;
    use crate::collision::link_box::exact_link_clearance;
    use crate::collision::{LinkModel, LinkShape, arm_clearance};
    use crate::robot::{JointVector, forward_kinematics};
    use crate::scene::cluttered::cluttered;
    use crate::scene::{BoxObstacle, Obstacle, Scene};
    use rand::{RngExt, SeedableRng};

    /// The bound never exceeds the exact clearance when it claims anything, and lies within
    /// the cover's slack and rounding of it far from contact; nor does any lane's bound exceed
    /// its link's exact clearance.
    #[test]
    fn the_bound_is_below_the_exact_clearance_and_close_to_it() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let padded = LinkModel::new(LinkShape::Capsules, 0.02).unwrap();
        let mut claimed = 0;
        for model in [LinkModel::CAPSULES, LinkModel::SEGMENTS, padded] {
            let cover = SphereCover::new(model).unwrap();
            for _ in 0..40 {
                let scene = cluttered(&mut rng);
                let obstacles = Obstacles::new(&scene);
                let lanes = ObstacleLanes::new(&obstacles).unwrap();
                for _ in 0..50 {
                    let q = JointVector::from_fn(|_, _| rng.random_range(-2.5..=2.5));
                    let arm = forward_kinematics(&q);
                    let bound = lanes.lower_bound(cover.place(&arm));
                    let exact = arm_clearance(&arm, &obstacles, model).unwrap().distance;
                    for (link, lane) in lanes
                        .lower_bounds(cover.place(&arm))
                        .into_iter()
                        .enumerate()
                    {
                        let link_exact = exact_link_clearance(&arm, &obstacles, model, link);
                        assert!(
                            lane <= 0.0 || lane <= link_exact,
                            "link {link}: {lane} > {link_exact} at {q:?}"
                        );
                    }
                    if bound > 0.0 {
                        claimed += 1;
                        assert!(bound <= exact, "{bound} > {exact} at {q:?}");
                        assert!(
                            exact - bound <= 0.02 + 0.01 * exact,
                            "{bound} far below {exact}"
                        );
                    }
                }
            }
        }
        assert!(claimed > 3000, "{claimed} bounds above zero");
    }

    #[test]
    fn far_scenes_get_no_lanes_and_empty_ones_an_infinite_bound() {
        let mut scene = Scene::default();
        let arm = forward_kinematics(&JointVector::zeros());
        let cover = SphereCover::new(LinkModel::CAPSULES).unwrap();
        let empty = ObstacleLanes::new(&Obstacles::new(&scene)).unwrap();
        assert_eq!(empty.lower_bound(cover.place(&arm)), f64::INFINITY);
        scene.obstacles.push(Obstacle::Box(
            BoxObstacle::from_bounds([100.0, 0.0, 0.0, 101.0, 1.0, 1.0]).unwrap(),
        ));
        assert!(ObstacleLanes::new(&Obstacles::new(&scene)).is_none());
    }
}
