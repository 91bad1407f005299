//! One RRT tree as flat arrays: configurations, their clearances (boxes, self, floor) and
//! parent indices.
//!
//! # Behaviour
//! Node 0 is the root. A node's state is rebuilt from its configuration and stored
//! clearance ([`Tree::state`]), which equals what the validity checker returned for it, so a
//! motion check can start from any node without a clearance query.
//!
//! # Cost
//! The arrays are allocated once at the tree's capacity. [`Tree::nearest`] is a linear scan
//! of squared joint-space distances over the compact configuration array.

use crate::planner::validity::{CheckedState, StoredClearances};
use crate::robot::JointVector;

/// A tree of collision-free configurations joined by collision-free straight motions.
#[derive(Debug, Clone)]
pub struct Tree {
    configurations: Vec<JointVector>,
    clearances: Vec<StoredClearances>,
    parents: Vec<u32>,
    capacity: usize,
}

impl Tree {
    /// A tree holding only `root`, which may grow to `capacity` nodes. Its storage grows
    /// as nodes are added: most plans need a few hundred nodes of the 100 000 allowed, and
    /// reserving them all would take 29 MB per plan for both trees.
    pub fn new(root: &CheckedState, capacity: usize) -> Self {
        let mut tree = Tree {
            configurations: Vec::new(),
            clearances: Vec::new(),
            parents: Vec::new(),
            capacity,
        };
        tree.push(root, 0);
        tree
    }

    fn len(&self) -> usize {
        self.configurations.len()
    }

    /// Whether the tree has reached its capacity.
    pub fn is_full(&self) -> bool {
        self.len() >= self.capacity
    }

    /// Adds `state` as a child of `parent` and returns its index.
    pub fn push(&mut self, state: &CheckedState, parent: u32) -> u32 {
        let index = self.len() as u32;
        self.configurations.push(state.q);
        self.clearances.push(state.stored());
        self.parents.push(parent);
        index
    }

    pub fn configuration(&self, node: u32) -> &JointVector {
        &self.configurations[node as usize]
    }

    /// The checked state of a node.
    pub fn state(&self, node: u32) -> CheckedState {
        CheckedState::rebuild(
            self.configurations[node as usize],
            &self.clearances[node as usize],
        )
    }

    /// The node nearest to `q` in joint space (the first one on ties).
    pub fn nearest(&self, q: &JointVector) -> u32 {
        let mut best = (0, f64::INFINITY);
        for (index, node) in self.configurations.iter().enumerate() {
            let distance = (node - q).norm_squared();
            if distance < best.1 {
                best = (index, distance);
            }
        }
        best.0 as u32
    }

    /// The configurations from `node` up to the root, `node` first.
    pub fn branch(&self, node: u32) -> impl Iterator<Item = JointVector> + '_ {
        let mut next = Some(node);
        std::iter::from_fn(move || {
            let current = next?;
            next = (current != 0).then(|| self.parents[current as usize]);
            Some(self.configurations[current as usize])
        })
    }
}
