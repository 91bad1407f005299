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
//! zero-thickness segments (a radius of zero needs a spacing of twice the slack). The link
//! ends and radii are taken on lanes (AVX where the CPU has it): 162 instructions a
//! placement instead of 481 one link at a time (callgrind, the planners bench's 30 quick
//! 5-box problems).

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
    /// Each link's count of spacings between its spheres (one less than its spheres).
    gaps: [f64; LINK_COUNT],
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
            gaps: per_link.map(|spheres| (spheres - 1) as f64),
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
        let links = self.links_at(arm);
        self.fractions.iter().map(move |&t| SphereGroup {
            x: t.mul_add(links.along[0], links.start[0]),
            y: t.mul_add(links.along[1], links.start[1]),
            z: t.mul_add(links.along[2], links.start[2]),
            radius: links.radius,
        })
    }

    /// Every link's start, its extent to its end and its spheres' radius, a lane each. On
    /// x86-64 CPUs with AVX the lanes run compiled for AVX, elsewhere for the build's target,
    /// with the same bits.
    fn links_at(&self, arm: &ArmState) -> LinkLanes {
        #[cfg(target_arch = "x86_64")]
        if std::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU has AVX.
            return unsafe { self.links_with_avx(arm) };
        }
        self.links_on_lanes(arm)
    }

    /// [`SphereCover::links_on_lanes`] compiled for AVX.
    ///
    /// # Safety
    /// The CPU must have AVX.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn links_with_avx(&self, arm: &ArmState) -> LinkLanes {
        self.links_on_lanes(arm)
    }

    /// [`SphereCover::links_at`] as plain loops over lane arrays, which the compiler turns
    /// into vector instructions: each link's length with the arithmetic of nalgebra's `norm`
    /// in its order, the spacing of its spheres, their radius `√(r² + (s/2)²)` rounded up to
    /// single precision.
    #[inline(always)]
    fn links_on_lanes(&self, arm: &ArmState) -> LinkLanes {
        let (mut start, mut along) = ([[0.0; LINK_COUNT]; 3], [[0.0; LINK_COUNT]; 3]);
        for (link, ends) in LINKS.iter().enumerate() {
            let (a, b) = (arm.points[ends.from], arm.points[ends.to]);
            for k in 0..3 {
                start[k][link] = a[k];
                along[k][link] = b[k] - a[k];
            }
        }
        let mut radius = [0.0; LINK_COUNT];
        for link in 0..LINK_COUNT {
            let (x, y, z) = (along[0][link], along[1][link], along[2][link]);
            let spacing = (x * x + y * y + z * z).sqrt() / self.gaps[link];
            radius[link] = round_up((self.radii[link].powi(2) + (spacing / 2.0).powi(2)).sqrt());
        }
        let single = |lanes: [f64; LINK_COUNT]| f32x8::new(lanes.map(|value| value as f32));
        LinkLanes {
            start: start.map(single),
            along: along.map(single),
            radius: f32x8::new(radius),
        }
    }
}

/// Each link's start and extent to its end, per coordinate, and its spheres' radius, a lane
/// a link, in single precision.
#[derive(Debug, Clone, Copy)]
struct LinkLanes {
    start: [f32x8; 3],
    along: [f32x8; 3],
    radius: f32x8,
}

fn link_ends(arm: &ArmState, link: usize) -> (Vector3<f64>, Vector3<f64>) {
    (arm.points[LINKS[link].from], arm.points[LINKS[link].to])
}

/// The nearest `f32` at or above `value`, which is at least zero or NaN (one unit in the
/// last place up where the nearest `f32` lies below: for a non-negative `f32` that is its
/// bits plus one, a form that takes vector instructions).
#[inline(always)]
fn round_up(value: f64) -> f32 {
    let rounded = value as f32;
    f32::from_bits(rounded.to_bits() + u32::from(f64::from(rounded) < value))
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

    /// The links' lanes on both backends have the bits of nalgebra's `norm` link by link and
    /// of `f32::next_up` for the rounding up.
    #[test]
    fn the_links_lanes_have_the_bits_of_one_link_at_a_time_on_both_backends() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let padded = LinkModel::new(LinkShape::Capsules, 0.02).unwrap();
        for model in [LinkModel::CAPSULES, LinkModel::SEGMENTS, padded] {
            let cover = SphereCover::new(model).unwrap();
            for _ in 0..2_000 {
                let q = JointVector::from_fn(|_, _| rng.random_range(-2.9..=2.9));
                let arm = forward_kinematics(&q);
                let lanes = cover.links_at(&arm);
                let portable = cover.links_on_lanes(&arm);
                for link in 0..LINK_COUNT {
                    let (a, b) = link_ends(&arm, link);
                    let spacing = (b - a).norm() / (cover.per_link[link] - 1) as f64;
                    let radius = (model.radius(link).powi(2) + (spacing / 2.0).powi(2)).sqrt();
                    let rounded = radius as f32;
                    let up = if (rounded as f64) < radius {
                        rounded.next_up()
                    } else {
                        rounded
                    };
                    for found in [lanes, portable] {
                        assert_eq!(found.radius.to_array()[link].to_bits(), up.to_bits());
                        for k in 0..3 {
                            assert_eq!(found.start[k].to_array()[link], a[k] as f32);
                            assert_eq!(found.along[k].to_array()[link], (b[k] - a[k]) as f32);
                        }
                    }
                }
            }
        }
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
