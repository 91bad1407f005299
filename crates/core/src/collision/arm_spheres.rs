//! The arm's link capsules covered by spheres, packed eight to a SIMD lane group: the shape
//! behind the cheap lower bound on the arm's clearance ([`super::spheres_obstacles`]).
//!
//! # Behaviour
//! Link `i`'s capsule (its segment `a`–`b` of length `L`, radius `r` from the
//! [`LinkModel`]) is covered by `n` spheres centred at `a + k/(n − 1)·(b − a)`,
//! `k = 0 … n − 1`, of radius `R = √(r² + (s/2)²)` where `s = L/(n − 1)` is their spacing.
//! Every capsule point lies in one of them: a point of an end cap is within `r` of the end
//! sphere's centre, and a point of the cylinder lies at `ρ ≤ r` from the axis and within
//! `s/2` along it of the nearest centre. So when every sphere keeps a distance `d > 0` from
//! an obstacle, so does every capsule point, and the capsule's clearance is at least `d`.
//! `n` is fixed per link from its length at the zero configuration so that `R − r` is at
//! most [`COVER_SLACK`] there; `R` is computed from the link's actual length at each
//! placement, so the cover stays a cover whatever the length.
//!
//! # Cost
//! Placing the spheres is three multiply-adds per lane group, after eight link ends and
//! radii: 35 spheres in 7 groups for Franka's capsules, 151 in 27 groups for the course's
//! zero-thickness segments (a radius of zero needs a spacing of twice the slack).

use super::link_model::{LINK_COUNT, LinkModel, LinkShape};
use crate::robot::{ArmState, JointVector, LINKS, forward_kinematics};
use nalgebra::Vector3;
use wide::f32x8;

/// How much larger than the capsule the cover may be at the zero configuration, metres: the
/// most the bound can lie below the capsule's true clearance there.
pub const COVER_SLACK: f64 = 0.005;

/// Spheres per SIMD lane group: one per link.
pub const LANES: usize = 8;
const _: () = assert!(LINK_COUNT == LANES, "one lane per link");

/// How many spheres cover each link, for one link model, and how they are laid out in lane
/// groups.
///
/// Lane `l` of every group holds a sphere of link `l` (eight links, eight lanes), so that
/// placing a group is three multiply-adds on whole lanes: group `g` holds each link's sphere
/// `g`, or its last one again where the link has fewer (a repeat cannot lower the least
/// distance).
#[derive(Debug, Clone, PartialEq)]
pub struct SphereCover {
    /// Spheres on each link in [`LINKS`] order (2 or more).
    per_link: [usize; LINK_COUNT],
    /// Each link's capsule radius, metres.
    radii: [f64; LINK_COUNT],
    /// Per group, each lane's position along its link (0 at `from`, 1 at `to`).
    fractions: Vec<f32x8>,
}

impl SphereCover {
    /// The cover of `model`'s capsules; `None` for the meshes, which are not capsules.
    pub fn new(model: LinkModel) -> Option<Self> {
        if model.shape() == LinkShape::Meshes {
            return None;
        }
        let zero = forward_kinematics(&JointVector::zeros());
        let radii: [f64; LINK_COUNT] = std::array::from_fn(|link| model.radius(link));
        let per_link: [usize; LINK_COUNT] = std::array::from_fn(|link| {
            let (a, b) = link_ends(&zero, link);
            let r = radii[link];
            // The largest spacing s with √(r² + (s/2)²) − r ≤ COVER_SLACK.
            let spacing = 2.0 * ((r + COVER_SLACK).powi(2) - r * r).sqrt();
            ((a - b).norm() / spacing).ceil() as usize + 1
        });
        let groups = per_link.iter().copied().max().unwrap_or(0);
        let fractions = (0..groups)
            .map(|group| {
                f32x8::new(std::array::from_fn(|link| {
                    let last = per_link[link] - 1;
                    (group.min(last) as f64 / last as f64) as f32
                }))
            })
            .collect();
        Some(SphereCover {
            per_link,
            radii,
            fractions,
        })
    }

    /// How many distinct spheres the cover places.
    pub fn spheres(&self) -> usize {
        self.per_link.iter().sum()
    }

    /// The spheres at the arm's pose `arm`, one lane group at a time, in single precision
    /// (centres within a few `f32` roundings, radii rounded up). Every group carries the same
    /// radii, one a link, which [`super::spheres_obstacles`] relies on.
    pub fn place<'a>(&'a self, arm: &ArmState) -> impl Iterator<Item = SphereGroup> + Clone + 'a {
        let ends: [(Vector3<f64>, Vector3<f64>); LINK_COUNT] = std::array::from_fn(|link| {
            let (a, b) = link_ends(arm, link);
            (a, b - a)
        });
        let start = [0, 1, 2].map(|axis| link_lanes(|link| ends[link].0[axis]));
        let along = [0, 1, 2].map(|axis| link_lanes(|link| ends[link].1[axis]));
        let radius = f32x8::new(std::array::from_fn(|link| {
            let spacing = ends[link].1.norm() / (self.per_link[link] - 1) as f64;
            round_up((self.radii[link].powi(2) + (spacing / 2.0).powi(2)).sqrt())
        }));
        self.fractions.iter().map(move |&t| SphereGroup {
            x: t.mul_add(along[0], start[0]),
            y: t.mul_add(along[1], start[1]),
            z: t.mul_add(along[2], start[2]),
            radius,
        })
    }
}

/// One value per link, in single precision, a lane each. Generic over `value`, so that the
/// per-link values are read directly wherever `place` is compiled: taken as a `&dyn Fn`,
/// they could cost a call each (1.7 M more instructions on the planners bench's quick
/// pipeline, callgrind, in a build where `place` was not inlined).
fn link_lanes(value: impl Fn(usize) -> f64) -> f32x8 {
    f32x8::new(std::array::from_fn(|link| value(link) as f32))
}

fn link_ends(arm: &ArmState, link: usize) -> (Vector3<f64>, Vector3<f64>) {
    (arm.points[LINKS[link].from], arm.points[LINKS[link].to])
}

/// The nearest `f32` at or above `value`.
fn round_up(value: f64) -> f32 {
    let rounded = value as f32;
    if (rounded as f64) < value {
        rounded.next_up()
    } else {
        rounded
    }
}

/// Eight of a cover's spheres at one pose.
#[derive(Debug, Clone, Copy)]
pub struct SphereGroup {
    pub x: f32x8,
    pub y: f32x8,
    pub z: f32x8,
    pub radius: f32x8,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::LinkShape;
    use rand::{RngExt, SeedableRng};

    #[test]
    fn capsules_need_a_few_dozen_spheres_and_thin_segments_more() {
        let capsules = SphereCover::new(LinkModel::CAPSULES).unwrap();
        assert!(
            (20..=48).contains(&capsules.spheres()),
            "{}",
            capsules.spheres()
        );
        let segments = SphereCover::new(LinkModel::SEGMENTS).unwrap();
        assert!(segments.spheres() > capsules.spheres());
        let padded = LinkModel::new(LinkShape::Capsules, 0.05).unwrap();
        assert!(SphereCover::new(padded).unwrap().spheres() <= capsules.spheres());
    }

    /// Every point of every capsule, sampled on its surface, lies in some sphere of the cover.
    #[test]
    fn the_spheres_cover_every_capsule_surface_point() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for model in [LinkModel::CAPSULES, LinkModel::SEGMENTS] {
            let cover = SphereCover::new(model).unwrap();
            for _ in 0..50 {
                let q = JointVector::from_fn(|_, _| rng.random_range(-2.5..=2.5));
                let arm = forward_kinematics(&q);
                let placed: Vec<([f64; 3], f32)> = cover
                    .place(&arm)
                    .flat_map(|g| {
                        let (x, y, z, r) = (
                            g.x.to_array(),
                            g.y.to_array(),
                            g.z.to_array(),
                            g.radius.to_array(),
                        );
                        (0..LANES).map(move |l| ([x[l] as f64, y[l] as f64, z[l] as f64], r[l]))
                    })
                    .collect();
                for link in 0..LINK_COUNT {
                    let (a, b) = link_ends(&arm, link);
                    let r = model.radius(link);
                    for _ in 0..200 {
                        let along = a + (b - a) * rng.random_range(0.0..=1.0);
                        let direction =
                            Vector3::from_fn(|_, _| rng.random_range(-1.0..=1.0)).normalize();
                        let point = along + direction * r;
                        let covered = placed.iter().any(|&(c, radius)| {
                            (point - Vector3::from(c)).norm() <= radius as f64 + 1e-6
                        });
                        assert!(covered, "{point:?} of link {link} at {q:?}");
                    }
                }
            }
        }
    }
}
