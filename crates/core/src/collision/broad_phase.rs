//! The broad phase for large scenes: parry's bounding-volume hierarchy over the boxes, so a
//! query only runs the narrow phase on boxes that can matter.
//!
//! # Behaviour
//! [`BroadPhase::offer_near_pairs`] finds, for one link, the boxes nearest to it by their
//! closed-form clearance, visiting the nearer subtree first and pruning every subtree whose
//! bounding box is already farther than the best found. [`BroadPhase::for_each_within`] visits the boxes
//! within a distance of a link, and [`BroadPhase::for_each_near_point`] those within a
//! distance of a point, in index order. The arm queries ([`super::arm_boxes`]) and the
//! repulsive field built on them give exactly the brute-force answers: the same `f64`
//! clearances from the same narrow-phase calls with the same tie-breaking, and the field
//! summed in box order (the boxes it skips contribute exactly zero there).
//!
//! # Cost
//! Building is `O(n log n)` once per plan. A link query costs a root-to-leaf descent plus the
//! subtrees that reach closer than the best clearance so far, instead of `n` box tests; a
//! range query costs the subtrees within the distance. None allocates.

use super::ObstacleShape;
use super::link_box::{LinkVolume, NearPairs};
use nalgebra::Vector3;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy, BvhNode};
use std::cell::RefCell;

/// How many nearby boxes a point query sorts on the stack; beyond that it falls back to
/// visiting every box, which gives the same sum.
const NEAR_POINT_CAPACITY: usize = 64;

/// Margin added to a point query's distance so that floating-point rounding in the bound can
/// never drop a box the narrow phase would count.
const NEAR_POINT_MARGIN: f64 = 1e-9;

/// A bounding-volume hierarchy over a scene's boxes; leaf `i` is box `i`.
#[derive(Debug, Clone)]
pub struct BroadPhase {
    bvh: Bvh,
}

/// Distance between the node's bounding box and the box `[min, max]` (0 when they meet).
#[inline]
fn node_gap(node: &BvhNode, min: &Vector3<f64>, max: &Vector3<f64>) -> f64 {
    let (node_min, node_max) = (node.mins(), node.maxs());
    let gap =
        |lo: f64, hi: f64, node_lo: f64, node_hi: f64| (node_lo - hi).max(lo - node_hi).max(0.0);
    let x = gap(min.x, max.x, node_min.x, node_max.x);
    let y = gap(min.y, max.y, node_min.y, node_max.y);
    let z = gap(min.z, max.z, node_min.z, node_max.z);
    (x * x + y * y + z * z).sqrt()
}

impl BroadPhase {
    pub fn new(shapes: &[ObstacleShape]) -> Self {
        let aabbs: Vec<_> = shapes.iter().map(|shape| shape.aabb).collect();
        BroadPhase {
            bvh: Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs),
        }
    }

    /// Offers `near` the closed-form clearance of `link` from every box that may come within
    /// its reach, visiting the nearer subtree first and skipping every subtree whose bounding
    /// box lies beyond the reach.
    pub fn offer_near_pairs(
        &self,
        shapes: &[ObstacleShape],
        link: &LinkVolume,
        near: &mut NearPairs,
    ) {
        let shared = RefCell::new(*near);
        let reach = near.reach();
        let max_cost = if reach.is_finite() {
            reach.next_up()
        } else {
            f64::MAX
        };
        self.bvh.find_best(
            max_cost,
            |node: &BvhNode, _| node_gap(node, &link.min, &link.max) - link.radius,
            |leaf, _| {
                let closed_form = link.closed_form(&shapes[leaf as usize]);
                let mut near = shared.borrow_mut();
                near.offer(link.index, leaf as usize, closed_form);
                // The search keeps visiting subtrees up to the reach of the best pair so far.
                Some(near.reach().next_up())
            },
        );
        *near = shared.into_inner();
    }

    /// Calls `visit` with the index of every box whose bounding box lies within `reach` of
    /// `link`'s surface (the gap between bounding boxes minus the radius), in tree order.
    pub fn for_each_within(&self, link: &LinkVolume, reach: f64, visit: impl FnMut(usize)) {
        self.bvh
            .leaves(|node: &BvhNode| node_gap(node, &link.min, &link.max) - link.radius <= reach)
            .map(|leaf| leaf as usize)
            .for_each(visit);
    }

    /// Calls `visit` with the index of every box whose distance from `point` may be below
    /// `distance`, in increasing index order; `None` when more boxes qualify than the query
    /// holds, in which case the caller visits every box itself.
    pub fn for_each_near_point(
        &self,
        point: &Vector3<f64>,
        distance: f64,
        mut visit: impl FnMut(usize),
    ) -> Option<()> {
        let reach = distance + NEAR_POINT_MARGIN;
        let mut near = [0u32; NEAR_POINT_CAPACITY];
        let mut count = 0;
        for leaf in self
            .bvh
            .leaves(|node: &BvhNode| node_gap(node, point, point) <= reach)
        {
            if count == NEAR_POINT_CAPACITY {
                return None;
            }
            near[count] = leaf;
            count += 1;
        }
        let near = &mut near[..count];
        near.sort_unstable();
        near.iter().for_each(|&leaf| visit(leaf as usize));
        Some(())
    }
}
