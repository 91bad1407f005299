//! The whole arm against every box: the first contact, and the clearance with the link and
//! box where it is smallest.
//!
//! # Behaviour
//! Link `i` is the segment of [`LINKS`]`[i]` widened by the model's radius for it. The
//! clearance is the smallest GJK `segment distance − radius` over every link and box, ties
//! going to the lower link and then the lower box index, so every way of computing it
//! returns the same value and the same pair.
//!
//! # Cost
//! Contact is `links × boxes` slab tests and stops at the first hit. Clearance finds the
//! smallest closed-form clearance, skipping every pair whose bounding boxes are already
//! farther apart, and remembers the pairs that came within [`gjk_margin`] of it ([`NearPairs`],
//! nearly always one). Only those get the GJK distance that is reported: GJK agrees with the
//! closed form to within its relative tolerance of 5e-8, so no other pair can hold the
//! smallest GJK clearance. (When more pairs are that close than fit, a second pass visits them
//! again.) Pairs are visited through the scene's broad phase when it has one
//! ([`arm_clearance_broad_phase`]), or all of them otherwise ([`arm_clearance_exhaustive`]).

use super::broad_phase::BroadPhase;
use super::segment_box::{
    segment_box_distance, segment_box_distance_closed_form, segment_touches_box,
};
use super::{LinkModel, ObstacleShape, Obstacles};
use crate::robot::{ArmState, LINKS};
use nalgebra::Vector3;

/// A link (index into [`LINKS`]) in contact with a box (index into the scene).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Contact {
    pub link: usize,
    pub obstacle: usize,
}

/// The smallest distance between the arm's link surfaces and a box, and where it occurs.
/// `distance` is ≤ 0 when a link touches or overlaps the box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    pub distance: f64,
    pub link: usize,
    pub obstacle: usize,
}

impl Clearance {
    /// Whether `self` is a better answer than `other`: smaller, or as small at a lower link
    /// and box.
    #[inline]
    fn beats(&self, other: &Clearance) -> bool {
        (self.distance, self.link, self.obstacle) < (other.distance, other.link, other.obstacle)
    }
}

/// How far above the smallest closed-form clearance `bound` a pair's closed form may lie and
/// still need its GJK value: well above GJK's relative tolerance at any scale.
#[inline]
pub fn gjk_margin(bound: f64) -> f64 {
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

    /// The closed-form clearance from `shape`.
    #[inline]
    pub fn closed_form(&self, shape: &ObstacleShape) -> f64 {
        segment_box_distance_closed_form(self.a, self.b, shape) - self.radius
    }

    /// The GJK clearance from `shape`, the value reported.
    #[inline]
    pub fn clearance(&self, shape: &ObstacleShape, obstacle: usize) -> Clearance {
        let distance = segment_box_distance(self.a, self.b, shape) - self.radius;
        Clearance {
            distance,
            link: self.index,
            obstacle,
        }
    }
}

/// The links from the hand back to the base: the hand is most often nearest a box, and an
/// early small bound lets the search skip more pairs (the answer does not depend on order).
const SEARCH_ORDER: [usize; LINKS.len()] = [6, 7, 5, 4, 3, 2, 1, 0];

fn links(arm: &ArmState, model: LinkModel) -> impl Iterator<Item = LinkVolume<'_>> {
    SEARCH_ORDER
        .into_iter()
        .map(move |index| LinkVolume::new(arm, index, model))
}

/// The first link–box contact in link-then-box order, or `None` if the arm is free.
pub fn first_contact(arm: &ArmState, obstacles: &Obstacles, model: LinkModel) -> Option<Contact> {
    for index in 0..LINKS.len() {
        let link = LinkVolume::new(arm, index, model);
        for (obstacle, shape) in obstacles.shapes.iter().enumerate() {
            let hit = if link.radius > 0.0 {
                segment_box_distance(link.a, link.b, shape) <= link.radius
            } else {
                segment_touches_box(link.a, link.b, shape)
            };
            if hit {
                return Some(Contact {
                    link: link.index,
                    obstacle,
                });
            }
        }
    }
    None
}

/// The arm's clearance from the scene, or `None` for a scene without boxes; through the
/// broad phase when the scene has one.
pub fn arm_clearance(arm: &ArmState, obstacles: &Obstacles, model: LinkModel) -> Option<Clearance> {
    match obstacles.broad_phase() {
        Some(broad_phase) => arm_clearance_broad_phase(arm, obstacles, broad_phase, model),
        None => arm_clearance_exhaustive(arm, obstacles, model),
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
    fn new() -> Self {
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
    fn best(&self, arm: &ArmState, obstacles: &Obstacles, model: LinkModel) -> Option<Clearance> {
        if self.overflowed {
            return None;
        }
        let reach = self.reach();
        let mut best: Option<Clearance> = None;
        for &(link, obstacle, closed_form) in &self.pairs[..self.len] {
            if closed_form <= reach {
                let candidate = LinkVolume::new(arm, link, model)
                    .clearance(&obstacles.shapes[obstacle], obstacle);
                if best.is_none_or(|b| candidate.beats(&b)) {
                    best = Some(candidate);
                }
            }
        }
        best
    }
}

/// The arm's clearance, visiting every link–box pair.
pub fn arm_clearance_exhaustive(
    arm: &ArmState,
    obstacles: &Obstacles,
    model: LinkModel,
) -> Option<Clearance> {
    let mut near = NearPairs::new();
    for link in links(arm, model) {
        for (obstacle, shape) in obstacles.shapes.iter().enumerate() {
            if link.may_reach(shape, near.reach()) {
                near.offer(link.index, obstacle, link.closed_form(shape));
            }
        }
    }
    if let Some(best) = near.best(arm, obstacles, model) {
        return Some(best);
    }
    let reach = near.reach();
    let mut best: Option<Clearance> = None;
    for link in links(arm, model) {
        for (obstacle, shape) in obstacles.shapes.iter().enumerate() {
            if link.may_reach(shape, reach) && link.closed_form(shape) <= reach {
                let candidate = link.clearance(shape, obstacle);
                if best.is_none_or(|b| candidate.beats(&b)) {
                    best = Some(candidate);
                }
            }
        }
    }
    best
}

/// The arm's clearance, visiting the pairs through `broad_phase` (built over `obstacles`).
pub fn arm_clearance_broad_phase(
    arm: &ArmState,
    obstacles: &Obstacles,
    broad_phase: &BroadPhase,
    model: LinkModel,
) -> Option<Clearance> {
    let mut near = NearPairs::new();
    for link in links(arm, model) {
        broad_phase.offer_near_pairs(&obstacles.shapes, &link, &mut near);
    }
    if let Some(best) = near.best(arm, obstacles, model) {
        return Some(best);
    }
    let reach = near.reach();
    let mut best: Option<Clearance> = None;
    for link in links(arm, model) {
        broad_phase.for_each_within(&link, reach, |obstacle| {
            let shape = &obstacles.shapes[obstacle];
            if link.closed_form(shape) <= reach {
                let candidate = link.clearance(shape, obstacle);
                if best.is_none_or(|b| candidate.beats(&b)) {
                    best = Some(candidate);
                }
            }
        });
    }
    best
}
