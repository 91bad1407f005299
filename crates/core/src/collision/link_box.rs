//! One arm volume against one obstacle (a course box or a posed primitive): the volume (a
//! segment widened by a radius: a course link's capsule, or one of the sphere model's spheres
//! as a segment of zero length), the clearance between them, and the record of the
//! volume–box pairs whose closed-form clearance came near the smallest one ([`NearPairs`]).
//! The whole-arm queries ([`super::arm_boxes`]) and the broad phase ([`super::broad_phase`])
//! are both built on these.
//!
//! # Behaviour
//! [`ArmVolumes`] places a model's volumes at one arm state: the course's link segments for
//! [`LinkShape::Segments`] and [`LinkShape::Capsules`], the spheres of
//! [`super::link_spheres`] in Franka's link frames for [`LinkShape::Spheres`]. A sphere's
//! distance from an obstacle is its centre's (exact point projection, [`closest_point`]).

use super::link_model::{LINK_NAMES, LinkShape};
use super::link_spheres::{SPHERE_COUNT, sphere_centre, sphere_part, sphere_radius};
use super::point_obstacle::closest_point;
use super::segment_obstacle::{segment_distance, segment_distance_bound};
use super::{LinkModel, ObstacleShape, Obstacles};
use crate::robot::link_frames::LinkFrames;
use crate::robot::{ArmState, LINKS};
use nalgebra::Vector3;

/// The smallest distance between the arm's link surfaces and a box, and where it occurs.
/// `distance` is ≤ 0 when a link touches or overlaps the box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    pub distance: f64,
    /// The volume's index in its model: a [`LINKS`] index, or a sphere's.
    pub link: usize,
    /// The part of the arm the volume covers, as messages name it: a course link
    /// (`joint4-joint5`) or a Franka link (`link4`).
    pub part: &'static str,
    pub obstacle: usize,
}

impl Clearance {
    /// Whether `self` is a better answer than `other`: smaller, or as small at a lower link
    /// and box.
    #[inline]
    pub(super) fn beats(&self, other: &Clearance) -> bool {
        (self.distance, self.link, self.obstacle) < (other.distance, other.link, other.obstacle)
    }
}

/// How far above the smallest closed-form clearance `bound` a pair's closed form may lie and
/// still need its GJK value: well above GJK's relative tolerance at any scale.
#[inline]
pub fn gjk_margin(bound: f64) -> f64 {
    1e-6 * (1.0 + bound.abs())
}

/// One volume as its segment (`a` = `b` for a sphere), its bounding box and its radius.
#[derive(Debug, Clone, Copy)]
pub struct LinkVolume {
    pub index: usize,
    pub part: &'static str,
    pub a: Vector3<f64>,
    pub b: Vector3<f64>,
    pub min: Vector3<f64>,
    pub max: Vector3<f64>,
    pub radius: f64,
}

impl LinkVolume {
    /// Course link `index` of a segment or capsule model.
    pub fn segment(arm: &ArmState, index: usize, model: LinkModel) -> Self {
        let (a, b) = (arm.points[LINKS[index].from], arm.points[LINKS[index].to]);
        LinkVolume {
            index,
            part: LINK_NAMES[index],
            a,
            b,
            min: a.inf(&b),
            max: a.sup(&b),
            radius: model.radius(index),
        }
    }

    /// Sphere `index` of the sphere model at the link frames `frames`, widened by `margin`.
    pub fn sphere(frames: &LinkFrames, index: usize, margin: f64) -> Self {
        let centre = sphere_centre(frames, index);
        LinkVolume {
            index,
            part: sphere_part(index),
            a: centre,
            b: centre,
            min: centre,
            max: centre,
            radius: sphere_radius(index) + margin,
        }
    }

    /// Volume `index` of `model` at `arm` (computing the link frames for a sphere).
    pub fn of(arm: &ArmState, index: usize, model: LinkModel) -> Self {
        match model.shape() {
            LinkShape::Spheres => Self::sphere(&arm.franka_frames(), index, model.margin()),
            _ => Self::segment(arm, index, model),
        }
    }

    fn is_sphere(&self) -> bool {
        self.a == self.b && self.radius > 0.0
    }

    /// Whether the gap between the link's and the box's bounding boxes, less the radius (a
    /// lower bound on their clearance), is at most `reach`.
    #[inline]
    pub fn may_reach(&self, shape: &ObstacleShape, reach: f64) -> bool {
        let limit = reach + self.radius;
        if limit < 0.0 {
            return false;
        }
        // Plain comparisons: every value is finite, so no NaN handling is needed.
        let gap = |box_min: f64, box_max: f64, min: f64, max: f64| {
            let below = box_min - max;
            let above = min - box_max;
            let gap = if below > above { below } else { above };
            if gap > 0.0 { gap } else { 0.0 }
        };
        let x = gap(shape.min.x, shape.max.x, self.min.x, self.max.x);
        let y = gap(shape.min.y, shape.max.y, self.min.y, self.max.y);
        let z = gap(shape.min.z, shape.max.z, self.min.z, self.max.z);
        x * x + y * y + z * z <= limit * limit
    }

    /// The cheap clearance from `shape` (the closed form of a box; see
    /// [`segment_distance_bound`]; a sphere's exact one).
    #[inline]
    pub fn closed_form(&self, shape: &ObstacleShape) -> f64 {
        if self.is_sphere() {
            return closest_point(&self.a, shape).1 - self.radius;
        }
        segment_distance_bound(&self.a, &self.b, shape) - self.radius
    }

    /// The clearance from `shape`, the value reported (GJK for a segment against boxes and
    /// cylinders, the point projection for a sphere).
    #[inline]
    pub fn clearance(&self, shape: &ObstacleShape, obstacle: usize) -> Clearance {
        let distance = if self.is_sphere() {
            closest_point(&self.a, shape).1
        } else {
            segment_distance(&self.a, &self.b, shape)
        } - self.radius;
        Clearance {
            distance,
            link: self.index,
            part: self.part,
            obstacle,
        }
    }
}

/// The links from the hand back to the base: the hand is most often nearest a box, and an
/// early small bound lets the search skip more pairs (the answer does not depend on order).
const SEARCH_ORDER: [usize; LINKS.len()] = [6, 7, 5, 4, 3, 2, 1, 0];

/// A model's volumes at one arm state, hand first (the sphere table lists the hand last).
pub struct ArmVolumes<'a> {
    arm: &'a ArmState,
    model: LinkModel,
    frames: Option<LinkFrames>,
    next: usize,
}

impl<'a> ArmVolumes<'a> {
    pub fn new(arm: &'a ArmState, model: LinkModel) -> Self {
        let frames = (model.shape() == LinkShape::Spheres).then(|| arm.franka_frames());
        ArmVolumes {
            arm,
            model,
            frames,
            next: 0,
        }
    }
}

impl Iterator for ArmVolumes<'_> {
    type Item = LinkVolume;

    #[inline]
    fn next(&mut self) -> Option<LinkVolume> {
        let k = self.next;
        self.next += 1;
        match &self.frames {
            None => SEARCH_ORDER
                .get(k)
                .map(|&index| LinkVolume::segment(self.arm, index, self.model)),
            Some(frames) => (k < SPHERE_COUNT)
                .then(|| LinkVolume::sphere(frames, SPHERE_COUNT - 1 - k, self.model.margin())),
        }
    }
}

/// How many near pairs the first pass remembers before the second pass has to look again.
const NEAR_PAIR_CAPACITY: usize = 8;

/// The first pass's result: the smallest closed-form clearance `bound`, and the pairs whose
/// closed form came within [`gjk_margin`] of the smallest one seen so far.
#[derive(Debug, Clone, Copy)]
pub struct NearPairs {
    bound: f64,
    pairs: [(usize, usize, f64); NEAR_PAIR_CAPACITY],
    len: usize,
    overflowed: bool,
}

impl NearPairs {
    pub(super) fn new() -> Self {
        NearPairs {
            bound: f64::INFINITY,
            pairs: [(0, 0, 0.0); NEAR_PAIR_CAPACITY],
            len: 0,
            overflowed: false,
        }
    }

    /// The largest closed-form clearance a pair may have and still need its GJK value.
    #[inline]
    pub fn reach(&self) -> f64 {
        self.bound + gjk_margin(self.bound)
    }

    /// Records the closed-form clearance of link `link` from box `obstacle`.
    #[inline]
    pub fn offer(&mut self, link: usize, obstacle: usize, closed_form: f64) {
        self.bound = self.bound.min(closed_form);
        if closed_form <= self.reach() {
            if self.len == NEAR_PAIR_CAPACITY {
                self.overflowed = true;
            } else {
                self.pairs[self.len] = (link, obstacle, closed_form);
                self.len += 1;
            }
        }
    }

    /// The smallest GJK clearance over the near pairs, or `None` when the pairs did not fit
    /// (or there are none).
    pub(super) fn best(
        &self,
        arm: &ArmState,
        obstacles: &Obstacles,
        model: LinkModel,
    ) -> Option<Clearance> {
        if self.overflowed {
            return None;
        }
        let reach = self.reach();
        let mut best: Option<Clearance> = None;
        for &(link, obstacle, closed_form) in &self.pairs[..self.len] {
            if closed_form <= reach {
                let candidate = LinkVolume::of(arm, link, model)
                    .clearance(&obstacles.shapes[obstacle], obstacle);
                if best.is_none_or(|b| candidate.beats(&b)) {
                    best = Some(candidate);
                }
            }
        }
        best
    }
}
