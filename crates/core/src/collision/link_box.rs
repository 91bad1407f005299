//! One link against one obstacle (a course box or a posed primitive): the link's volume (its segment, bounding box and radius), the
//! clearance between them, and the record of the link–box pairs whose closed-form clearance
//! came near the smallest one ([`NearPairs`]). The whole-arm queries ([`super::arm_boxes`])
//! and the broad phase ([`super::broad_phase`]) are both built on these.

use super::segment_obstacle::{segment_distance_bound, touches_box};
use super::{ArmPart, LinkModel, ObstacleShape, Obstacles};
use crate::robot::{ArmState, LINKS};
use nalgebra::Vector3;

/// The smallest distance between the arm's surfaces and an obstacle, and where it occurs:
/// the link (or mesh part) and the obstacle. `distance` is ≤ 0 when they touch or overlap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    pub distance: f64,
    pub part: ArmPart,
    pub obstacle: usize,
}

impl Clearance {
    /// Whether `self` is a better answer than `other`: smaller, or as small at a lower part
    /// and obstacle.
    #[inline]
    pub(super) fn beats(&self, other: &Clearance) -> bool {
        (self.distance, self.part, self.obstacle) < (other.distance, other.part, other.obstacle)
    }
}

/// How far above the smallest ranked clearance `bound` a pair's may lie and still hold the
/// smallest reported clearance: a reported distance lies below its rank only where a box is
/// touched (0 against a closed form a rounding above it), so this is far above any rounding
/// at any scale. It also keeps the per-link lower bounds below the reported clearances.
#[inline]
pub fn near_margin(bound: f64) -> f64 {
    1e-6 * (1.0 + bound.abs())
}

/// One link as its segment, its bounding box and its radius.
#[derive(Debug, Clone, Copy)]
pub struct LinkVolume<'a> {
    pub index: usize,
    pub a: &'a Vector3<f64>,
    pub b: &'a Vector3<f64>,
    pub min: Vector3<f64>,
    pub max: Vector3<f64>,
    pub radius: f64,
}

impl<'a> LinkVolume<'a> {
    pub fn new(arm: &'a ArmState, index: usize, model: LinkModel) -> Self {
        let (a, b) = (&arm.points[LINKS[index].from], &arm.points[LINKS[index].to]);
        LinkVolume {
            index,
            a,
            b,
            min: a.inf(b),
            max: a.sup(b),
            radius: model.radius(index),
        }
    }

    /// Whether the gap between the link's and the box's bounding boxes, less the radius (a
    /// lower bound on their clearance), is at most `reach`.
    #[inline]
    pub fn may_reach(&self, shape: &ObstacleShape, reach: f64) -> bool {
        let limit = reach + self.radius;
        limit >= 0.0 && self.squared_gap(shape) <= limit * limit
    }

    /// The squared gap between the link's and the obstacle's bounding boxes.
    #[inline]
    fn squared_gap(&self, shape: &ObstacleShape) -> f64 {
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
        x * x + y * y + z * z
    }

    /// Offers `near` the link's closed-form clearance from each obstacle it
    /// [may reach](LinkVolume::may_reach) within `near`'s reach, in index order.
    #[inline(always)]
    pub fn offer_pairs(&self, shapes: &[ObstacleShape], near: &mut NearPairs) {
        for (obstacle, shape) in shapes.iter().enumerate() {
            self.offer_pair(obstacle, shape, near);
        }
    }

    /// Offers `near` the link's closed-form clearance from `shape` (obstacle `obstacle`) when
    /// the link [may reach](LinkVolume::may_reach) it within `near`'s reach.
    #[inline(always)]
    fn offer_pair(&self, obstacle: usize, shape: &ObstacleShape, near: &mut NearPairs) {
        if self.may_reach(shape, near.reach()) {
            near.offer(self.index, obstacle, self.closed_form(shape));
        }
    }

    /// [`LinkVolume::offer_pairs`], the obstacle whose bounding box is nearest first: its
    /// clearance is nearly always the link's least, so where `near` has no reach yet the one
    /// it sets passes over the other obstacles' closed forms, which index order measured.
    /// With one obstacle there is nothing to pass over, and the search for it is left out.
    #[inline(always)]
    pub fn offer_pairs_nearest_first(&self, shapes: &[ObstacleShape], near: &mut NearPairs) {
        if shapes.len() < 2 {
            return self.offer_pairs(shapes, near);
        }
        let (mut first, mut least) = (0, f64::INFINITY);
        for (obstacle, shape) in shapes.iter().enumerate() {
            let gap = self.squared_gap(shape);
            if gap < least {
                (first, least) = (obstacle, gap);
            }
        }
        self.offer_pair(first, &shapes[first], near);
        for (obstacle, shape) in shapes.iter().enumerate() {
            if obstacle != first {
                self.offer_pair(obstacle, shape, near);
            }
        }
    }

    /// The clearance from `shape` the arm queries rank pairs by (the closed form of a box; see
    /// [`segment_distance_bound`]).
    #[inline]
    pub fn closed_form(&self, shape: &ObstacleShape) -> f64 {
        segment_distance_bound(self.a, self.b, shape) - self.radius
    }

    /// The clearance reported for `shape` (obstacle `obstacle`), whose
    /// [`LinkVolume::closed_form`] is `closed_form`: that value, or `−radius` (a distance of
    /// 0) for a box the bare segment touches ([`touches_box`]); nothing is measured again.
    #[inline]
    pub fn clearance(&self, shape: &ObstacleShape, obstacle: usize, closed_form: f64) -> Clearance {
        let distance = if touches_box(self.a, self.b, shape) {
            -self.radius
        } else {
            closed_form
        };
        Clearance {
            distance,
            part: ArmPart::Link(self.index),
            obstacle,
        }
    }
}

/// How many near pairs the first pass remembers before the second pass has to look again.
const NEAR_PAIR_CAPACITY: usize = 8;

/// The first pass's result: the smallest closed-form clearance `bound`, and the pairs whose
/// closed form came within [`near_margin`] of the smallest one seen so far.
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

    /// The smallest closed-form clearance offered.
    #[inline]
    pub fn bound(&self) -> f64 {
        self.bound
    }

    /// The largest closed-form clearance a pair may have and still hold the smallest
    /// reported clearance.
    #[inline]
    pub fn reach(&self) -> f64 {
        self.bound + near_margin(self.bound)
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

    /// The smallest reported clearance over the near pairs, or `None` when the pairs did not
    /// fit (or there are none).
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
                let candidate = LinkVolume::new(arm, link, model).clearance(
                    &obstacles.shapes[obstacle],
                    obstacle,
                    closed_form,
                );
                if best.is_none_or(|b| candidate.beats(&b)) {
                    best = Some(candidate);
                }
            }
        }
        best
    }
}

/// Link `index`'s reported clearance from every obstacle, the least; what the tests of the
/// per-link bounds compare with.
#[cfg(test)]
pub(crate) fn exact_link_clearance(
    arm: &ArmState,
    obstacles: &Obstacles,
    model: LinkModel,
    index: usize,
) -> f64 {
    let link = LinkVolume::new(arm, index, model);
    obstacles
        .shapes
        .iter()
        .enumerate()
        .map(|(obstacle, shape)| {
            link.clearance(shape, obstacle, link.closed_form(shape))
                .distance
        })
        .fold(f64::INFINITY, f64::min)
}
