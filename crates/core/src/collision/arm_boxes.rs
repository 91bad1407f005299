//! The whole arm against every box: the clearance with the link and box where it is
//! smallest, its lower bounds, and whether one link touches the scene.
//!
//! # Behaviour
//! Link `i` is the segment of [`LINKS`]`[i]` widened by the model's radius for it. The
//! clearance is the smallest `segment distance − radius` over every link and box
//! ([`segment_distance`](super::segment_obstacle::segment_distance): exact up to rounding,
//! 0 where the bare segment touches a box), ties going to the lower link and then the lower
//! box index, so every way of computing it returns the same value and the same pair.
//!
//! # Cost
//! Whether a link touches ([`link_touches_scene`]) measures only the obstacles whose
//! bounding boxes meet the link's. Clearance finds the smallest closed-form clearance,
//! skipping every pair whose bounding boxes are already farther apart (the hand, searched
//! first, measures its nearest obstacle by bounding boxes before the others, so that a
//! reach is set before any other pair is measured: on the 30 quick 5-box problems of
//! `cargo bench --bench planners`, 42,098 → 30,276 closed forms; one exact query among 30
//! boxes 1337 → 1096 ns, record `2026-12-24-planners-side-by-side-nearest-first`), and
//! remembers the pairs that came within [`near_margin`] of it ([`NearPairs`], nearly always
//! one). Their closed forms are the reported values, but for a box the bare segment touches
//! (one slab test each), so no other pair can hold the smallest reported clearance and
//! nothing is measured twice. (When more pairs are that close than fit, a second pass visits them
//! again.) Pairs are visited through the scene's broad phase when it has one
//! ([`arm_clearance_broad_phase`]), or all of them otherwise
//! ([`arm_clearance_exhaustive`]).
//!
//! The meshes model ([`LinkShape::Meshes`](super::LinkShape::Meshes)) answers both queries
//! with [`ArmMeshes`]' exact GJK distances instead, less the
//! model's margin ([`mesh_clearance`]), naming the mesh part.

use super::arm_meshes::ArmMeshes;
use super::broad_phase::BroadPhase;
use super::link_box::{Clearance, LinkVolume, NearPairs, near_margin};
use super::{ArmPart, LinkModel, Obstacles};
use crate::robot::{ArmState, LINKS};

/// The links from the hand back to the base: the hand is most often nearest a box, and an
/// early small bound lets the search skip more pairs (the answer does not depend on order).
const SEARCH_ORDER: [usize; LINKS.len()] = [6, 7, 5, 4, 3, 2, 1, 0];

fn links(arm: &ArmState, model: LinkModel) -> impl Iterator<Item = LinkVolume<'_>> {
    SEARCH_ORDER
        .into_iter()
        .map(move |index| LinkVolume::new(arm, index, model))
}

/// Whether link `index` touches an obstacle: whether its clearance from one, as
/// [`arm_clearance`] reports it, is at most zero. Only the obstacles whose bounding boxes
/// meet the link's are measured (through the broad phase when the scene has one). Not for
/// the meshes, whose parts are not links.
pub fn link_touches_scene(
    arm: &ArmState,
    obstacles: &Obstacles,
    model: LinkModel,
    index: usize,
) -> bool {
    let link = LinkVolume::new(arm, index, model);
    let touches = |obstacle: usize, shape| {
        let closed_form = link.closed_form(shape);
        link.clearance(shape, obstacle, closed_form).distance <= 0.0
    };
    match obstacles.broad_phase() {
        Some(broad_phase) => {
            let mut touched = false;
            broad_phase.for_each_within(&link, 0.0, |obstacle| {
                touched = touched || touches(obstacle, &obstacles.shapes[obstacle]);
            });
            touched
        }
        None => obstacles
            .shapes
            .iter()
            .enumerate()
            .any(|(obstacle, shape)| link.may_reach(shape, 0.0) && touches(obstacle, shape)),
    }
}

/// The arm's clearance from the scene, or `None` for a scene without boxes; through the
/// broad phase when the scene has one; the meshes' when the model is theirs.
pub fn arm_clearance(arm: &ArmState, obstacles: &Obstacles, model: LinkModel) -> Option<Clearance> {
    if let Some(meshes) = model.meshes() {
        return mesh_clearance(meshes, arm, obstacles, model.margin());
    }
    match obstacles.broad_phase() {
        Some(broad_phase) => arm_clearance_broad_phase(arm, obstacles, broad_phase, model),
        None => arm_clearance_exhaustive(arm, obstacles, model),
    }
}

/// Every link–box pair's closed form offered to `near` as far as the reach allows, the first
/// link (the hand) its nearest obstacle by bounding boxes first, so that a reach is set
/// before any other pair is measured. `near` is filled in place: returned, it was copied out
/// on every call.
#[inline(always)]
fn offer_every_pair(arm: &ArmState, obstacles: &Obstacles, model: LinkModel, near: &mut NearPairs) {
    let mut links = links(arm, model);
    if let Some(hand) = links.next() {
        hand.offer_pairs_nearest_first(&obstacles.shapes, near);
    }
    for link in links {
        link.offer_pairs(&obstacles.shapes, near);
    }
}

/// The arm's clearance, visiting every link–box pair.
pub fn arm_clearance_exhaustive(
    arm: &ArmState,
    obstacles: &Obstacles,
    model: LinkModel,
) -> Option<Clearance> {
    let mut near = NearPairs::new();
    offer_every_pair(arm, obstacles, model, &mut near);
    if let Some(best) = near.best(arm, obstacles, model) {
        return Some(best);
    }
    let reach = near.reach();
    let mut best: Option<Clearance> = None;
    for link in links(arm, model) {
        for (obstacle, shape) in obstacles.shapes.iter().enumerate() {
            if !link.may_reach(shape, reach) {
                continue;
            }
            let closed_form = link.closed_form(shape);
            if closed_form <= reach {
                let candidate = link.clearance(shape, obstacle, closed_form);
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
            let closed_form = link.closed_form(shape);
            if closed_form <= reach {
                let candidate = link.clearance(shape, obstacle, closed_form);
                if best.is_none_or(|b| candidate.beats(&b)) {
                    best = Some(candidate);
                }
            }
        });
    }
    best
}

/// A lower bound on [`arm_clearance`]'s distance that skips its search for the reported pair:
/// the least closed-form clearance less [`near_margin`], which
/// covers how far a touched box's 0 may lie below its closed form. Infinite without
/// obstacles; `None` for the meshes, whose only query is GJK.
pub fn arm_clearance_lower_bound(
    arm: &ArmState,
    obstacles: &Obstacles,
    model: LinkModel,
) -> Option<f64> {
    if model.meshes().is_some() {
        return None;
    }
    let mut near = NearPairs::new();
    match obstacles.broad_phase() {
        Some(broad_phase) => {
            for link in links(arm, model) {
                broad_phase.offer_near_pairs(&obstacles.shapes, &link, &mut near);
            }
        }
        None => offer_every_pair(arm, obstacles, model, &mut near),
    }
    Some(less_near_margin(near.bound()))
}

/// Per link, a lower bound on its clearance from the scene, as
/// [`arm_clearance_lower_bound`] gives for the whole arm: [`link_clearance_lower_bound`] of
/// every link. Infinite for a link with no obstacle; `None` for the meshes.
pub fn link_clearance_lower_bounds(
    arm: &ArmState,
    obstacles: &Obstacles,
    model: LinkModel,
) -> Option<[f64; LINKS.len()]> {
    if model.meshes().is_some() {
        return None;
    }
    Some(std::array::from_fn(|index| {
        link_clearance_lower_bound(arm, obstacles, model, index)
    }))
}

/// A lower bound on link `index`'s clearance from the scene: its least closed-form clearance
/// less [`near_margin`]; infinite with no obstacle. Each link
/// searches the pairs with its own nearest so far, so it visits more pairs than the whole
/// arm's bound, which prunes by the nearest link. Not for the meshes, whose parts are not
/// links.
pub fn link_clearance_lower_bound(
    arm: &ArmState,
    obstacles: &Obstacles,
    model: LinkModel,
    index: usize,
) -> f64 {
    let link = LinkVolume::new(arm, index, model);
    let mut near = NearPairs::new();
    match obstacles.broad_phase() {
        Some(broad_phase) => broad_phase.offer_near_pairs(&obstacles.shapes, &link, &mut near),
        None => link.offer_pairs_nearest_first(&obstacles.shapes, &mut near),
    }
    less_near_margin(near.bound())
}

/// A closed-form clearance less how far the reported one may lie below it.
fn less_near_margin(bound: f64) -> f64 {
    if bound.is_finite() {
        bound - near_margin(bound)
    } else {
        bound
    }
}

/// The meshes' clearance from the scene at `arm`'s configuration, less `margin`: the exact
/// GJK distance from the nearest part's solid to the nearest obstacle.
pub fn mesh_clearance(
    meshes: &ArmMeshes,
    arm: &ArmState,
    obstacles: &Obstacles,
    margin: f64,
) -> Option<Clearance> {
    meshes
        .clearance(&arm.franka_frames(), obstacles)
        .map(|c| Clearance {
            distance: c.distance - margin,
            part: ArmPart::Mesh(c.part),
            obstacle: c.obstacle,
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::LinkShape;
    use crate::collision::link_box::exact_link_clearance;
    use crate::robot::{JointVector, forward_kinematics};
    use crate::scene::cluttered::cluttered;
    use rand::{RngExt, SeedableRng};

    /// Each link's bound lies below its reported clearance from every obstacle and within the
    /// near margin of it, with and without the broad phase, and the least of them is the
    /// whole arm's bound.
    #[test]
    fn each_links_bound_lies_just_below_its_exact_clearance() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(31);
        let padded = LinkModel::new(LinkShape::Capsules, 0.02).unwrap();
        for round in 0..30 {
            let scene = cluttered(&mut rng);
            let model = [LinkModel::CAPSULES, LinkModel::SEGMENTS, padded][round % 3];
            let obstacles = Obstacles::with_broad_phase(&scene, round % 2 == 0);
            for _ in 0..40 {
                let q = JointVector::from_fn(|_, _| rng.random_range(-2.5..=2.5));
                let arm = forward_kinematics(&q);
                let bounds = link_clearance_lower_bounds(&arm, &obstacles, model).unwrap();
                for (index, &bound) in bounds.iter().enumerate() {
                    let exact = exact_link_clearance(&arm, &obstacles, model, index);
                    assert!(bound <= exact, "link {index}: {bound} > {exact} at {q:?}");
                    assert!(
                        exact - bound <= 2.0 * near_margin(exact),
                        "link {index}: {bound} far below {exact}"
                    );
                }
                let least = bounds.into_iter().fold(f64::INFINITY, f64::min);
                assert_eq!(
                    Some(least),
                    arm_clearance_lower_bound(&arm, &obstacles, model)
                );
            }
        }
    }

    /// Whether a link touches the scene is decided as the exact clearance decides it, link by
    /// link and for the whole arm, with and without the broad phase: at random
    /// configurations and at configurations bisected to within 1e-12 rad of where contact
    /// begins.
    #[test]
    fn a_link_touches_the_scene_where_its_exact_clearance_is_at_most_zero() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(37);
        let padded = LinkModel::new(LinkShape::Capsules, 0.02).unwrap();
        let (mut touching, mut free, mut bisected) = (0, 0, 0);
        for round in 0..30 {
            let scene = cluttered(&mut rng);
            let model = [LinkModel::CAPSULES, LinkModel::SEGMENTS, padded][round % 3];
            let obstacles = Obstacles::with_broad_phase(&scene, round % 2 == 0);
            let touches = |q: &JointVector| {
                let arm = forward_kinematics(q);
                let links: Vec<bool> = (0..LINKS.len())
                    .map(|link| link_touches_scene(&arm, &obstacles, model, link))
                    .collect();
                for (link, &touched) in links.iter().enumerate() {
                    let exact = exact_link_clearance(&arm, &obstacles, model, link);
                    assert_eq!(touched, exact <= 0.0, "link {link} at {q:?}: {exact}");
                }
                let arm_touches =
                    arm_clearance(&arm, &obstacles, model).is_some_and(|c| c.distance <= 0.0);
                assert_eq!(links.contains(&true), arm_touches, "at {q:?}");
                arm_touches
            };
            let mut seen = (None, None);
            for _ in 0..100 {
                let q = JointVector::from_fn(|_, _| rng.random_range(-2.5..=2.5));
                if touches(&q) {
                    touching += 1;
                    seen.0 = Some(q);
                } else {
                    free += 1;
                    seen.1 = Some(q);
                }
            }
            if let (Some(mut inside), Some(mut outside)) = seen {
                while (inside - outside).norm() > 1e-12 {
                    let middle = (inside + outside) / 2.0;
                    if touches(&middle) {
                        inside = middle;
                    } else {
                        outside = middle;
                    }
                    bisected += 1;
                }
            }
        }
        assert!(
            touching > 100 && free > 1000 && bisected > 500,
            "{touching} {free} {bisected}"
        );
    }
}
