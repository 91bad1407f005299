//! Pick and place poses for generated scenes: configurations whose hand is next to an
//! obstacle and whose collision meshes touch nothing, as MotionBenchMaker's starts and goals
//! are grasps next to the objects of a scene.
//!
//! # Behaviour
//! [`PickPoses::next`] draws configurations uniformly inside the joint limits (a seeded
//! stream) and keeps the first whose hand (link 7, the hand and its fingers, in
//! [`ArmMeshes`]) lies within [`HAND_NEAR`] of some obstacle, whose every mesh part is clear
//! of every obstacle (distance > 0) and which Franka's own self-collision model accepts
//! ([`self_clearance_in`] with [`SELF_COLLISION_MARGIN`], as the robot would). The meshes
//! come parsed from the caller, so the core stays free of IO. The scene's floor, when it
//! has one, is not consulted: generated scenes have none. The same seed, scene and meshes
//! give the same poses.
//!
//! # Cost
//! Most draws end at the hand test (forward kinematics and up to eleven bounding-sphere
//! tests); the few whose hand is near pay the mesh queries (GJK per nearby part and
//! obstacle). In the generated scenes about one draw in a few hundred is a pick pose.

use crate::collision::arm_meshes::ArmMeshes;
use crate::collision::self_capsules::SELF_COLLISION_MARGIN;
use crate::collision::{Obstacles, self_clearance_in};
use crate::robot::{JointLimits, JointVector, forward_kinematics};
use crate::scene::Scene;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// How near an obstacle the hand of a pick pose is, metres.
pub const HAND_NEAR: f64 = 0.05;

/// The first Franka link counted as the hand (link 7 carries the hand's flange).
const FIRST_HAND_LINK: usize = 7;

/// A seeded stream of pick poses in one scene.
#[derive(Debug)]
pub struct PickPoses<'a> {
    meshes: &'a ArmMeshes,
    obstacles: Obstacles,
    hand_parts: Vec<usize>,
    limits: JointLimits,
    rng: ChaCha8Rng,
    draws: u64,
}

impl<'a> PickPoses<'a> {
    /// Pick poses in `scene` for the arm `meshes` inside `limits`, drawn from `seed`.
    pub fn new(scene: &Scene, meshes: &'a ArmMeshes, limits: &JointLimits, seed: u64) -> Self {
        let hand_parts = (0..meshes.parts.len())
            .filter(|&i| meshes.parts[i].link >= FIRST_HAND_LINK)
            .collect();
        PickPoses {
            meshes,
            obstacles: Obstacles::new(scene),
            hand_parts,
            limits: *limits,
            rng: ChaCha8Rng::seed_from_u64(seed),
            draws: 0,
        }
    }

    /// The next pick pose, or `None` when `max_draws` more draws found none (or the scene has
    /// no obstacles, so no hand can be near one).
    pub fn next(&mut self, max_draws: u64) -> Option<JointVector> {
        if self.obstacles.is_empty() {
            return None;
        }
        for _ in 0..max_draws {
            self.draws += 1;
            let q = JointVector::from_fn(|j, _| {
                self.rng
                    .random_range(self.limits.lower[j]..=self.limits.upper[j])
            });
            if self.is_pick_pose(&q) {
                return Some(q);
            }
        }
        None
    }

    /// How many configurations this stream has drawn so far.
    pub fn draws(&self) -> u64 {
        self.draws
    }

    /// Whether `q` is a pick pose of this scene: hand near, meshes clear, no self-collision.
    pub fn is_pick_pose(&self, q: &JointVector) -> bool {
        let frames = forward_kinematics(q).franka_frames();
        let hand = self
            .meshes
            .part_clearance(&frames, &self.obstacles, &self.hand_parts);
        if !hand.is_some_and(|c| c.distance > 0.0 && c.distance < HAND_NEAR) {
            return false;
        }
        let arm = self.meshes.clearance(&frames, &self.obstacles);
        arm.is_some_and(|c| c.distance > 0.0)
            && self_clearance_in(&frames, SELF_COLLISION_MARGIN).distance > 0.0
    }
}
