//! The arm's and hand's self-collision volumes: Franka's own coarse capsules per link, the
//! link pairs that are checked, and the margin that widens them.
//!
//! # Where the numbers come from
//! - **Capsules**: the `self_collision_geometries` of `franka_description` (frankaemika/
//!   franka_ros, `franka_description/robots/common/franka_arm.xacro` @ b2a62ff and
//!   `franka_hand.xacro` @ 4e8558d), which `utils.xacro` describes as the "coarse geometries
//!   of real robot's internal self-collision". Each is a cylinder of `length` along an axis
//!   of its link frame ([`crate::robot::link_frames`]) centred at `centre`, with a
//!   sphere at each end (`collision_capsule`), so its axis is a segment and its radius is
//!   the capsule's. Link 7's capsules are given in a frame turned by π/4 about z (its `_sc`
//!   link's `rpy`); they are stored here already turned into link 7's frame.
//! - **Pairs**: Franka's MoveIt configuration (moveit/panda_moveit_config,
//!   `config/arm.xacro` and `config/hand.xacro` @ 1881101) checks the `_sc` capsules of
//!   links 0, 1 and 2 against links 5, 6 and 7, link 3 against link 7, and the hand against
//!   links 0 to 3, and disables every other pair (adjacent links, and pairs it takes the
//!   kinematics to keep apart). The [`SELF_COLLISION_PAIRS`] are those and one more, link 5
//!   against the hand: with joint 6 near the Panda's lower limit the hand folds onto link 5,
//!   and their bare capsules (the robot's own model, no margin) overlap by up to 4 cm in
//!   about 3 % of the configurations inside the Panda's limits, so the kinematics do not
//!   keep that pair apart. Of the other non-adjacent pairs only link 1 against link 3
//!   overlaps: both capsules wrap the joint-2 housing, so their bare capsules overlap in a
//!   quarter of all configurations, which the arm reaches without a reflex; it stays
//!   unchecked. `tests/self_collision.rs` samples both profiles' ranges for these claims.
//! - **Margin**: [`SELF_COLLISION_MARGIN`] = 0.03 m is added to every capsule's radius, the
//!   `safety_distance` `franka_robot.xacro` passes to both macros. The robot's internal
//!   model is the capsules without it, so a configuration accepted here keeps every checked
//!   pair at least 6 cm further apart than the robot's own reflex requires.

use crate::robot::link_frames::{FRANKA_LINK_COUNT, HAND};
use nalgebra::Vector3;
use std::f64::consts::FRAC_1_SQRT_2;

/// Metres added to the radius of every self-collision capsule.
pub const SELF_COLLISION_MARGIN: f64 = 0.03;

/// The checked link pairs (indices into [`crate::robot::link_frames::FRANKA_LINK_NAMES`]),
/// the base-side link first.
pub const SELF_COLLISION_PAIRS: [(usize, usize); 15] = [
    (0, 5),
    (0, 6),
    (0, 7),
    (1, 5),
    (1, 6),
    (1, 7),
    (2, 5),
    (2, 6),
    (2, 7),
    (3, 7),
    (0, HAND),
    (1, HAND),
    (2, HAND),
    (3, HAND),
    (5, HAND),
];

/// One capsule fixed in a Franka link: the axis from `a` to `b` in the link's frame, and its
/// radius without the margin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkCapsule {
    pub link: usize,
    pub a: Vector3<f64>,
    pub b: Vector3<f64>,
    pub radius: f64,
}

/// A capsule as the xacro gives it: centre, unit direction, length of the axis, radius.
const fn capsule(
    link: usize,
    centre: [f64; 3],
    direction: [f64; 3],
    length: f64,
    radius: f64,
) -> LinkCapsule {
    let half = length / 2.0;
    LinkCapsule {
        link,
        a: Vector3::new(
            centre[0] - direction[0] * half,
            centre[1] - direction[1] * half,
            centre[2] - direction[2] * half,
        ),
        b: Vector3::new(
            centre[0] + direction[0] * half,
            centre[1] + direction[1] * half,
            centre[2] + direction[2] * half,
        ),
        radius,
    }
}

const X: [f64; 3] = [1.0, 0.0, 0.0];
const Y: [f64; 3] = [0.0, 1.0, 0.0];
const Z: [f64; 3] = [0.0, 0.0, 1.0];
/// Link 7's second capsule points along its `_sc` frame's x axis, turned by π/4 about z.
const LINK7_X: [f64; 3] = [FRAC_1_SQRT_2, FRAC_1_SQRT_2, 0.0];

/// Every self-collision capsule, in link order.
pub const SELF_CAPSULES: [LinkCapsule; 12] = [
    capsule(0, [-0.075, 0.0, 0.06], X, 0.03, 0.06),
    capsule(1, [0.0, 0.0, -0.1915], Z, 0.283, 0.06),
    capsule(2, [0.0, 0.0, 0.0], Z, 0.12, 0.06),
    capsule(3, [0.0, 0.0, -0.145], Z, 0.15, 0.06),
    capsule(4, [0.0, 0.0, 0.0], Z, 0.12, 0.06),
    capsule(5, [0.0, 0.0, -0.26], Z, 0.10, 0.06),
    capsule(5, [0.0, 0.08, -0.13], Z, 0.14, 0.025),
    capsule(6, [0.0, 0.0, -0.03], Z, 0.08, 0.05),
    capsule(7, [0.0, 0.0, 0.01], Z, 0.14, 0.04),
    capsule(
        7,
        [0.06 * FRAC_1_SQRT_2, 0.06 * FRAC_1_SQRT_2, 0.082],
        LINK7_X,
        0.01,
        0.03,
    ),
    capsule(HAND, [0.0, 0.0, 0.04], Y, 0.1, 0.04),
    capsule(HAND, [0.0, 0.0, 0.10], Y, 0.1, 0.02),
];

/// Every capsule combination of the checked pairs, as `(pair, first, second)`: the index of
/// the pair in [`SELF_COLLISION_PAIRS`] and of a capsule of each of its two links in
/// [`SELF_CAPSULES`], in pair order, then by the first link's capsule, then by the second's.
/// A table, so that a query visits the combinations without searching the capsules for each
/// pair's links.
pub const CAPSULE_COMBINATIONS: [(usize, usize, usize); combination_count()] = combinations();

/// How many capsule combinations the checked pairs have.
const fn combination_count() -> usize {
    let mut count = 0;
    let mut pair = 0;
    while pair < SELF_COLLISION_PAIRS.len() {
        let (first, second) = SELF_COLLISION_PAIRS[pair];
        count += capsule_count(first) * capsule_count(second);
        pair += 1;
    }
    count
}

const fn capsule_count(link: usize) -> usize {
    let (mut count, mut i) = (0, 0);
    while i < SELF_CAPSULES.len() {
        if SELF_CAPSULES[i].link == link {
            count += 1;
        }
        i += 1;
    }
    count
}

const fn combinations() -> [(usize, usize, usize); combination_count()] {
    let mut table = [(0, 0, 0); combination_count()];
    let (mut next, mut pair) = (0, 0);
    while pair < SELF_COLLISION_PAIRS.len() {
        let (first, second) = SELF_COLLISION_PAIRS[pair];
        let mut i = 0;
        while i < SELF_CAPSULES.len() {
            let mut k = 0;
            while SELF_CAPSULES[i].link == first && k < SELF_CAPSULES.len() {
                if SELF_CAPSULES[k].link == second {
                    table[next] = (pair, i, k);
                    next += 1;
                }
                k += 1;
            }
            i += 1;
        }
        pair += 1;
    }
    table
}

/// The capsules of one link.
pub fn capsules_of(link: usize) -> impl Iterator<Item = &'static LinkCapsule> {
    debug_assert!(link < FRANKA_LINK_COUNT);
    SELF_CAPSULES.iter().filter(move |c| c.link == link)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_combination_table_holds_each_pairs_capsule_combinations_once() {
        let mut expected = Vec::new();
        for (pair, &(first, second)) in SELF_COLLISION_PAIRS.iter().enumerate() {
            for (i, a) in SELF_CAPSULES.iter().enumerate() {
                for (k, b) in SELF_CAPSULES.iter().enumerate() {
                    if a.link == first && b.link == second {
                        expected.push((pair, i, k));
                    }
                }
            }
        }
        assert_eq!(CAPSULE_COMBINATIONS.to_vec(), expected);
        assert_eq!(CAPSULE_COMBINATIONS.len(), 29);
    }

    #[test]
    fn every_link_has_a_capsule_and_no_pair_joins_links_closer_than_three_apart() {
        for link in 0..FRANKA_LINK_COUNT {
            assert!(capsules_of(link).count() >= 1, "link {link}");
        }
        for (a, b) in SELF_COLLISION_PAIRS {
            assert!(a < b && b - a >= 3, "{a}-{b}");
        }
    }

    #[test]
    fn capsules_are_centred_on_the_xacro_centres() {
        let link1 = capsules_of(1).next().unwrap();
        assert!(((link1.a + link1.b) / 2.0 - Vector3::new(0.0, 0.0, -0.1915)).norm() < 1e-15);
        assert!(((link1.b - link1.a).norm() - 0.283).abs() < 1e-15);
    }
}
