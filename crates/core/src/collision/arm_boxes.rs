//! The whole arm against every box: the first contact, and the clearance with the link and
//! box where it is smallest.
//!
//! # Behaviour
//! The arm is the model's volumes ([`ArmVolumes`]): link `i` is the segment of
//! [`crate::robot::LINKS`]`[i]` widened by the model's radius for it, or, in the sphere
//! model, sphere `i` of its table. The clearance is the smallest GJK `segment distance −
//! radius` (a sphere's: its centre's distance − radius) over every volume and box, ties
//! going to the lower volume and then the lower box index, so every way of computing it
//! returns the same value and the same pair.
//!
//! # Cost
//! Contact is `volumes × boxes` tests and stops at the first hit. Clearance finds the
//! smallest closed-form clearance, skipping every pair whose bounding boxes are already
//! farther apart, and remembers the pairs that came within [`gjk_margin`](super::link_box::gjk_margin) of it
//! ([`NearPairs`],
//! nearly always one). Only those get the GJK distance that is reported: GJK agrees with the
//! closed form to within its relative tolerance of 5e-8, so no other pair can hold the
//! smallest GJK clearance. (When more pairs are that close than fit, a second pass visits them
//! again.) Pairs are visited through the scene's broad phase when it has one
//! ([`arm_clearance_broad_phase`]), or all of them otherwise ([`arm_clearance_exhaustive`]).

use super::broad_phase::BroadPhase;
use super::link_box::{ArmVolumes, Clearance, NearPairs};
use super::segment_obstacle::segment_touches;
use super::{LinkModel, Obstacles};
use crate::robot::ArmState;

/// A link (index into [`LINKS`]) in contact with a box (index into the scene).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Contact {
    pub link: usize,
    pub obstacle: usize,
}

fn links(arm: &ArmState, model: LinkModel) -> ArmVolumes<'_> {
    ArmVolumes::new(arm, model)
}

/// A link–box contact, or `None` if the arm is free: the first in box order of the first
/// volume in contact, volumes visited hand first.
pub fn first_contact(arm: &ArmState, obstacles: &Obstacles, model: LinkModel) -> Option<Contact> {
    for link in links(arm, model) {
        for (obstacle, shape) in obstacles.shapes.iter().enumerate() {
            let hit = if link.radius > 0.0 {
                link.clearance(shape, obstacle).distance <= 0.0
            } else {
                segment_touches(&link.a, &link.b, shape)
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
