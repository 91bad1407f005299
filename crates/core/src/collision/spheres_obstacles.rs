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
//! with a square root, a sphere 8 with one; the boxes share one square root per lane. Among
//! two or more boxes, oriented boxes and cylinders, each is measured against every group
//! only when its distance from the box around some lane's sphere centres is below that
//! lane's least so far (the first group is measured against every one of a kind before
//! that kind is passed over, axis-aligned boxes first, so that each lane starts from a near
//! value; a single one could never be passed over, and is measured directly). For an axis-aligned box that distance is to the box itself; for an
//! oriented box or a cylinder, to its bounding box widened by [`PASS_OVER_MARGIN`].
//! Passing over changes no lane's bits: a centre is never nearer a box than the box around
//! the centres is, in single precision too (the rounding is monotonic), and the margin
//! keeps the widened box nearer every centre than the kernel's rounded distance to the
//! solid inside it. On the planners bench's 5-box problems 54 % of the boxes are passed
//! over, and the kernel took 36.4 M instructions instead of 43.8 M (callgrind, the 30 quick
//! problems). The lab's table, shelf and cage scenes hold only oriented boxes and
//! cylinders: passing them over took the planner's instructions on the planners bench's
//! `lab` section from 74.6 M to 62.2 M (table), 148.6 M to 130.7 M (shelf) and 1,062 M to
//! 958 M (cage), with the same plans (callgrind, every RrtConnect call of a row summed).
//! The kernel is written once over [`Lanes`] and runs on one AVX register per group of eight
//! on x86-64 CPUs that have AVX (chosen at run time, so the service's build still runs on
//! any x86-64), on `wide`'s two SSE2 (x86-64) or NEON (aarch64) halves otherwise, with the
//! same bits either way ([`super::lanes`]).

use super::arm_spheres::{LANES, SphereGroup};
use super::lanes::Lanes;
use super::{Geometry, ObstacleShape, Obstacles};
use nalgebra::{Isometry3, Vector3};
use wide::f32x8;

/// The largest coordinate magnitude, metres, the lanes accept.
pub const MAX_COORDINATE: f64 = 64.0;

/// What the bound gives up to single-precision rounding, metres (well above the few
/// rounding errors of `MAX_COORDINATE`-sized values the arithmetic can accumulate).
pub const ROUNDING_ALLOWANCE: f64 = 1e-4;

/// How far outside its bounding box a turned box's or a cylinder's pass-over box lies,
/// metres: far more than the single-precision rounding of a sphere centre's distance to the
/// solid (a few units in the last place of [`MAX_COORDINATE`]-sized values, about 1e-5 m),
/// so that the distance to the pass-over box never exceeds the distance the kernel computes
/// to the solid, and passing over one changes no lane's bits.
pub const PASS_OVER_MARGIN: f64 = 1e-3;

#[derive(Debug, Clone, Copy)]
struct AxisBox32 {
    min: [f32; 3],
    max: [f32; 3],
}

#[derive(Debug, Clone, Copy)]
struct OrientedBox32 {
    /// The box the pass-over tests: the bounding box, [`PASS_OVER_MARGIN`] wider.
    around: AxisBox32,
    centre: [f32; 3],
    /// The box's axes in the base frame (rows of the base-to-box rotation).
    axes: [[f32; 3]; 3],
    half_extents: [f32; 3],
}

#[derive(Debug, Clone, Copy)]
struct Cylinder32 {
    /// The box the pass-over tests: the bounding box, [`PASS_OVER_MARGIN`] wider.
    around: AxisBox32,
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

/// The bounding box of `shape`, [`PASS_OVER_MARGIN`] wider on every side.
fn pass_over_box(shape: &ObstacleShape) -> AxisBox32 {
    let margin = Vector3::repeat(PASS_OVER_MARGIN);
    AxisBox32 {
        min: lanes3(&(shape.min - margin)),
        max: lanes3(&(shape.max + margin)),
    }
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
                        around: pass_over_box(shape),
                        centre,
                        axes,
                        half_extents: [h.x as f32, h.y as f32, h.z as f32],
                    });
                }
                Geometry::Cylinder { cylinder, frame } => {
                    let (centre, axes) = centre_and_axes(frame);
                    lanes.cylinders.push(Cylinder32 {
                        around: pass_over_box(shape),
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
    pub fn lower_bound(&self, spheres: impl Iterator<Item = SphereGroup> + Clone) -> f64 {
        self.lower_bounds(spheres)
            .into_iter()
            .fold(f64::INFINITY, f64::min)
    }

    /// [`ObstacleLanes::lower_bound`] per lane: with
    /// [`SphereCover`](super::arm_spheres::SphereCover)'s spheres, lane `i` bounds link `i`'s
    /// clearance. On x86-64 CPUs with AVX the kernel runs on AVX registers, elsewhere on
    /// `wide`'s portable lanes, with the same result to the bit ([`super::lanes`]).
    pub fn lower_bounds(&self, spheres: impl Iterator<Item = SphereGroup> + Clone) -> [f64; LANES] {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX.
            return unsafe { self.bounds_with_avx(spheres) };
        }
        allow_rounding(self.nearest::<f32x8>(spheres))
    }

    /// [`ObstacleLanes::nearest`] and [`allow_rounding`] compiled for AVX.
    ///
    /// # Safety
    /// The CPU must have AVX.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn bounds_with_avx(
        &self,
        spheres: impl Iterator<Item = SphereGroup> + Clone,
    ) -> [f64; LANES] {
        allow_rounding(self.nearest::<super::lanes::Avx>(spheres))
    }

    /// Per lane, the least over the groups of each sphere's distance to the nearest obstacle
    /// less its radius, in single precision, on the lanes `L`.
    ///
    /// A lane's spheres share one radius, so the boxes, oriented boxes and cylinders compare
    /// squared distances over all groups and take one square root at the end (the least of
    /// the square roots is the square root of the least, to the bit). With two or more of
    /// them, the first group is measured against each, and each is then measured against the
    /// other groups only when it could lower some lane's least: when its distance (for a
    /// turned box or a cylinder, its pass-over box's) from the box around that lane's
    /// centres is below that lane's least so far.
    #[inline(always)]
    fn nearest<L: Lanes>(
        &self,
        spheres: impl Iterator<Item = SphereGroup> + Clone,
    ) -> [f32; LANES] {
        let zero = L::splat(0.0);
        let Some(first) = spheres.clone().next() else {
            return [f32::INFINITY; LANES];
        };
        let radius = L::from_wide(first.radius);
        let mut nearest_squared = L::splat(f32::INFINITY);
        let solids = self.boxes.len() + self.oriented.len() + self.cylinders.len();
        if solids == 1 {
            // One obstacle can never be passed over: the lanes' least so far would be the
            // first group's distances from that same obstacle, which the box around each
            // lane's centres never exceeds.
            let groups = spheres.clone();
            nearest_squared = match (&*self.boxes, &*self.oriented, &*self.cylinders) {
                ([b], _, _) => every_group(b, groups, nearest_squared, zero),
                (_, [b], _) => every_group(b, groups, nearest_squared, zero),
                (_, _, [c]) => every_group(c, groups, nearest_squared, zero),
                _ => nearest_squared,
            };
        } else if solids > 1 {
            let around = CentreBox::around(spheres.clone());
            let rest = || spheres.clone().skip(1);
            nearest_squared = one_group(&self.boxes, first, nearest_squared, zero);
            nearest_squared = around.pass_over(&self.boxes, rest(), nearest_squared, zero);
            // Scenes of axis-aligned boxes alone skip the other kinds' loops altogether.
            if !(self.oriented.is_empty() && self.cylinders.is_empty()) {
                nearest_squared = one_group(&self.oriented, first, nearest_squared, zero);
                nearest_squared = one_group(&self.cylinders, first, nearest_squared, zero);
                nearest_squared = around.pass_over(&self.oriented, rest(), nearest_squared, zero);
                nearest_squared = around.pass_over(&self.cylinders, rest(), nearest_squared, zero);
            }
        }
        let mut nearest_sphere = L::splat(f32::INFINITY);
        if !self.spheres.is_empty() {
            for group in spheres {
                for s in &self.spheres {
                    let (wx, wy, wz) = relative::<L>(group, &s.centre);
                    nearest_sphere =
                        nearest_sphere.min(squared(wx, wy, wz).sqrt() - L::splat(s.radius));
                }
            }
        }
        (nearest_squared.sqrt().min(nearest_sphere) - radius).to_array()
    }
}

/// Per lane, the box around that lane's sphere centres over every group.
struct CentreBox<L> {
    low: [L; 3],
    high: [L; 3],
}

impl<L: Lanes> CentreBox<L> {
    #[inline(always)]
    fn around(spheres: impl Iterator<Item = SphereGroup>) -> Self {
        let mut around = CentreBox {
            low: [L::splat(f32::INFINITY); 3],
            high: [L::splat(f32::NEG_INFINITY); 3],
        };
        for group in spheres {
            let centre = [group.x, group.y, group.z].map(L::from_wide);
            for (axis, &c) in centre.iter().enumerate() {
                around.low[axis] = around.low[axis].min(c);
                around.high[axis] = around.high[axis].max(c);
            }
        }
        around
    }

    /// `nearest_squared` lowered by each of `solids` that may lower some lane, measured
    /// against `groups`: one whose pass-over box lies no nearer any lane's centres than that
    /// lane's least so far is passed over. A centre is never nearer a box than the box
    /// around the centres is, in single precision too (the rounding is monotonic), so a
    /// solid passed over could not have lowered any lane.
    #[inline(always)]
    fn pass_over<S: Solid>(
        &self,
        solids: &[S],
        groups: impl Iterator<Item = SphereGroup> + Clone,
        mut nearest_squared: L,
        zero: L,
    ) -> L {
        for solid in solids {
            let b = solid.pass_over_box();
            let gap = |axis: usize| {
                (L::splat(b.min[axis]) - self.high[axis])
                    .max(self.low[axis] - L::splat(b.max[axis]))
                    .max(zero)
            };
            if squared(gap(0), gap(1), gap(2)).any_below(nearest_squared) {
                nearest_squared = every_group(solid, groups.clone(), nearest_squared, zero);
            }
        }
        nearest_squared
    }
}

/// The lanes in double precision less the worst rounding of the single-precision arithmetic
/// (see the module doc); infinite lanes stay infinite.
#[inline(always)]
fn allow_rounding(lanes: [f32; LANES]) -> [f64; LANES] {
    let mut bounds = [0.0; LANES];
    for (bound, &lane) in bounds.iter_mut().zip(&lanes) {
        let lane = f64::from(lane);
        let allowed = lane - 1e-5 * lane.abs() - ROUNDING_ALLOWANCE;
        *bound = if lane.is_infinite() { lane } else { allowed };
    }
    bounds
}

/// An obstacle the kernel measures by squared distance: an axis-aligned box, a turned box or
/// a cylinder.
trait Solid {
    /// Each lane's squared distance from its sphere's centre to the solid.
    fn squared<L: Lanes>(&self, group: SphereGroup, zero: L) -> L;
    /// The box the pass-over tests: a box itself, a turned box's or a cylinder's `around`.
    fn pass_over_box(&self) -> &AxisBox32;
}

impl Solid for AxisBox32 {
    #[inline(always)]
    fn squared<L: Lanes>(&self, group: SphereGroup, zero: L) -> L {
        let dx = outside(L::from_wide(group.x), self.min[0], self.max[0], zero);
        let dy = outside(L::from_wide(group.y), self.min[1], self.max[1], zero);
        let dz = outside(L::from_wide(group.z), self.min[2], self.max[2], zero);
        squared(dx, dy, dz)
    }

    fn pass_over_box(&self) -> &AxisBox32 {
        self
    }
}

impl Solid for OrientedBox32 {
    #[inline(always)]
    fn squared<L: Lanes>(&self, group: SphereGroup, zero: L) -> L {
        let (wx, wy, wz) = relative::<L>(group, &self.centre);
        let local = |axis: &[f32; 3]| dot(wx, wy, wz, axis);
        let dx = beyond(local(&self.axes[0]), self.half_extents[0], zero);
        let dy = beyond(local(&self.axes[1]), self.half_extents[1], zero);
        let dz = beyond(local(&self.axes[2]), self.half_extents[2], zero);
        squared(dx, dy, dz)
    }

    fn pass_over_box(&self) -> &AxisBox32 {
        &self.around
    }
}

impl Solid for Cylinder32 {
    #[inline(always)]
    fn squared<L: Lanes>(&self, group: SphereGroup, zero: L) -> L {
        let (wx, wy, wz) = relative::<L>(group, &self.centre);
        let along = dot(wx, wy, wz, &self.axis);
        let rx = wx - along * L::splat(self.axis[0]);
        let ry = wy - along * L::splat(self.axis[1]);
        let rz = wz - along * L::splat(self.axis[2]);
        let radial = (squared(rx, ry, rz).sqrt() - L::splat(self.radius)).max(zero);
        let axial = beyond(along, self.half_height, zero);
        radial * radial + axial * axial
    }

    fn pass_over_box(&self) -> &AxisBox32 {
        &self.around
    }
}

/// `nearest_squared` lowered by each of `solids` against one `group`.
#[inline(always)]
fn one_group<L: Lanes, S: Solid>(
    solids: &[S],
    group: SphereGroup,
    mut nearest_squared: L,
    zero: L,
) -> L {
    for solid in solids {
        nearest_squared = nearest_squared.min(solid.squared(group, zero));
    }
    nearest_squared
}

/// `nearest_squared` lowered by `solid` against every one of `groups`.
#[inline(always)]
fn every_group<L: Lanes, S: Solid>(
    solid: &S,
    groups: impl Iterator<Item = SphereGroup>,
    mut nearest_squared: L,
    zero: L,
) -> L {
    for group in groups {
        nearest_squared = nearest_squared.min(solid.squared(group, zero));
    }
    nearest_squared
}

/// How far each lane lies outside `[min, max]`, 0 inside.
#[inline(always)]
fn outside<L: Lanes>(v: L, min: f32, max: f32, zero: L) -> L {
    (L::splat(min) - v).max(v - L::splat(max)).max(zero)
}

/// How far each lane lies beyond `±half`, 0 within.
#[inline(always)]
fn beyond<L: Lanes>(v: L, half: f32, zero: L) -> L {
    (v.abs() - L::splat(half)).max(zero)
}

/// Each lane's sphere centre less `centre`.
#[inline(always)]
fn relative<L: Lanes>(group: SphereGroup, centre: &[f32; 3]) -> (L, L, L) {
    (
        L::from_wide(group.x) - L::splat(centre[0]),
        L::from_wide(group.y) - L::splat(centre[1]),
        L::from_wide(group.z) - L::splat(centre[2]),
    )
}

/// `x·a₀ + (y·a₁ + z·a₂)`, each product and sum rounded on its own.
#[inline(always)]
fn dot<L: Lanes>(x: L, y: L, z: L, axis: &[f32; 3]) -> L {
    x * L::splat(axis[0]) + (y * L::splat(axis[1]) + z * L::splat(axis[2]))
}

/// `x² + (y² + z²)`, each product and sum rounded on its own.
#[inline(always)]
fn squared<L: Lanes>(x: L, y: L, z: L) -> L {
    x * x + (y * y + z * z)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::arm_spheres::{SphereCover, SphereGroup};
    use crate::collision::link_box::exact_link_clearance;
    use crate::collision::{LinkModel, LinkShape, arm_clearance};
    use crate::lab::SceneKind;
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

    /// Each sphere against each obstacle one at a time, in the kernel's single-precision
    /// operations and order, the least taken per group and then over the groups: what the
    /// kernel computed before it took squared distances over all groups and passed over the
    /// boxes that could not lower a lane.
    fn one_sphere_at_a_time(lanes: &ObstacleLanes, groups: &[SphereGroup]) -> [f32; LANES] {
        let outside = |v: f32, min: f32, max: f32| (min - v).max(v - max).max(0.0);
        let beyond = |v: f32, half: f32| (v.abs() - half).max(0.0);
        let squared = |x: f32, y: f32, z: f32| x * x + (y * y + z * z);
        let dot = |w: [f32; 3], a: &[f32; 3]| w[0] * a[0] + (w[1] * a[1] + w[2] * a[2]);
        std::array::from_fn(|lane| {
            let mut least = f32::INFINITY;
            for group in groups {
                let p = [group.x, group.y, group.z].map(|v| v.to_array()[lane]);
                let relative = |c: &[f32; 3]| [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
                let mut nearest_squared = f32::INFINITY;
                for b in &lanes.boxes {
                    let d = [0, 1, 2].map(|k| outside(p[k], b.min[k], b.max[k]));
                    nearest_squared = nearest_squared.min(squared(d[0], d[1], d[2]));
                }
                for b in &lanes.oriented {
                    let w = relative(&b.centre);
                    let d = [0, 1, 2].map(|k| beyond(dot(w, &b.axes[k]), b.half_extents[k]));
                    nearest_squared = nearest_squared.min(squared(d[0], d[1], d[2]));
                }
                for c in &lanes.cylinders {
                    let w = relative(&c.centre);
                    let along = dot(w, &c.axis);
                    let r = [0, 1, 2].map(|k| w[k] - along * c.axis[k]);
                    let radial = (squared(r[0], r[1], r[2]).sqrt() - c.radius).max(0.0);
                    let axial = beyond(along, c.half_height);
                    nearest_squared = nearest_squared.min(radial * radial + axial * axial);
                }
                let mut nearest = nearest_squared.sqrt();
                for s in &lanes.spheres {
                    let w = relative(&s.centre);
                    nearest = nearest.min(squared(w[0], w[1], w[2]).sqrt() - s.radius);
                }
                least = least.min(nearest - group.radius.to_array()[lane]);
            }
            least
        })
    }

    /// The kernel gives every lane the bits of measuring each sphere against each obstacle,
    /// in cluttered scenes (one obstacle of each kind), in scenes of ten axis-aligned boxes,
    /// where the pass-over has the most boxes to skip, and in the lab's table, shelf and cage
    /// scenes, whose turned boxes and cylinders it passes over by their pass-over boxes:
    /// passing over an obstacle never changes a lane.
    #[test]
    fn the_kernel_gives_the_bits_of_one_sphere_at_a_time() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(23);
        let padded = LinkModel::new(LinkShape::Capsules, 0.02).unwrap();
        for model in [LinkModel::CAPSULES, LinkModel::SEGMENTS, padded] {
            let cover = SphereCover::new(model).unwrap();
            for round in 0..60 {
                let scene = if round % 3 == 0 {
                    cluttered(&mut rng)
                } else if round % 3 == 2 {
                    SceneKind::ALL[round / 3 % 3].generate(round as u64)
                } else {
                    let mut corner = || {
                        [
                            rng.random_range(-0.8..0.7),
                            rng.random_range(-0.8..0.7),
                            rng.random_range(0.0..1.0),
                        ]
                    };
                    Scene::new(
                        (0..10)
                            .map(|_| {
                                let c = corner();
                                BoxObstacle::from_bounds([
                                    c[0],
                                    c[1],
                                    c[2],
                                    c[0] + 0.1,
                                    c[1] + 0.15,
                                    c[2] + 0.1,
                                ])
                                .unwrap()
                            })
                            .collect(),
                    )
                };
                let lanes = ObstacleLanes::new(&Obstacles::new(&scene)).unwrap();
                for _ in 0..50 {
                    let q = JointVector::from_fn(|_, _| rng.random_range(-2.5..=2.5));
                    let arm = forward_kinematics(&q);
                    let groups: Vec<SphereGroup> = cover.place(&arm).collect();
                    let expected = one_sphere_at_a_time(&lanes, &groups).map(f32::to_bits);
                    let portable = lanes.nearest::<wide::f32x8>(cover.place(&arm));
                    assert_eq!(portable.map(f32::to_bits), expected, "{q:?}");
                }
            }
        }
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

    /// The AVX kernel against the portable one (x86-64 only).
    #[cfg(target_arch = "x86_64")]
    mod avx_kernel {
        use super::*;

        /// The AVX kernel and the portable one give the same lanes to the bit, on every kind
        /// of obstacle (the cluttered scenes have one of each) and for every link model's
        /// cover, so a plan is the same on CPUs with AVX and without.
        #[test]
        fn the_avx_kernel_gives_the_portable_kernels_bits() {
            if !std::is_x86_feature_detected!("avx") {
                eprintln!("this CPU has no AVX: the portable kernel is the only one");
                return;
            }
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(17);
            let padded = LinkModel::new(LinkShape::Capsules, 0.02).unwrap();
            let mut compared = 0;
            for model in [LinkModel::CAPSULES, LinkModel::SEGMENTS, padded] {
                let cover = SphereCover::new(model).unwrap();
                for _ in 0..20 {
                    let scene = cluttered(&mut rng);
                    let lanes = ObstacleLanes::new(&Obstacles::new(&scene)).unwrap();
                    for _ in 0..50 {
                        let q = JointVector::from_fn(|_, _| rng.random_range(-2.5..=2.5));
                        let arm = forward_kinematics(&q);
                        let portable =
                            allow_rounding(lanes.nearest::<wide::f32x8>(cover.place(&arm)));
                        // SAFETY: the CPU has AVX (checked above).
                        let avx = unsafe { lanes.bounds_with_avx(cover.place(&arm)) };
                        assert_eq!(avx.map(f64::to_bits), portable.map(f64::to_bits), "{q:?}");
                        compared += usize::from(portable.iter().all(|lane| lane.is_finite()));
                    }
                }
            }
            assert_eq!(compared, 3000);
        }
    }
}
