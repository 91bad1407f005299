//! A few generated lab scenes with a start and goal each, offered by name beside the course
//! maps: one table, one shelf and one cage.
//!
//! # Behaviour
//! Each example is a [`SceneKind`] and a seed (its scene is [`SceneKind::generate`] of that
//! seed) and a start and goal that are the first two [`super::PickPoses`] of that scene
//! drawn from the same seed with the Panda's limits and the installed collision meshes
//! (`tests/lab_scenes.rs` draws them again and checks they are these numbers, free for the
//! meshes). Each seed is the first (from 0) whose two poses the capsule model also accepts,
//! so every link model (segments, capsules, meshes) takes them.
//! The start and goal are offered as a pair too, named after the example (`lab-shelf-demo`),
//! as each course map has its `-demo` pair.
//!
//! # Cost
//! Generating a scene: microseconds.

use super::scenes::SceneKind;
use crate::scene::{CoursePair, Scene};

/// Where every example's start and goal come from, as a course pair says it.
const PAIR_SOURCE: &str =
    "lab example: the first two pick poses of its generated scene, drawn from its seed";

/// One generated scene with a start and goal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LabExample {
    /// The name a plan request gives as its map, e.g. `lab-table`.
    pub name: &'static str,
    /// The name of its start and goal among the course pairs, e.g. `lab-table-demo`.
    pub pair: &'static str,
    pub description: &'static str,
    pub kind: SceneKind,
    pub seed: u64,
    pub start: [f64; 7],
    pub goal: [f64; 7],
}

impl LabExample {
    /// The example's obstacles.
    pub fn scene(&self) -> Scene {
        self.kind.generate(self.seed)
    }

    /// Its start and goal as a pair on its own scene, named [`LabExample::pair`].
    pub fn course_pair(&self) -> CoursePair {
        CoursePair {
            name: self.pair,
            map: self.name,
            start: self.start,
            goal: self.goal,
            source: PAIR_SOURCE,
        }
    }
}

/// Every example: a table, a shelf and a cage.
pub const LAB_EXAMPLES: [LabExample; 3] = [
    LabExample {
        name: "lab-table",
        pair: "lab-table-demo",
        description: "a table with cans and a turned box (generated: table seed 4)",
        kind: SceneKind::Table,
        seed: 4,
        start: [
            0.7540214442020385,
            0.5406819344775906,
            -0.3467388824752091,
            -2.8246477687859413,
            0.14964356574905135,
            3.364029282307269,
            -0.8998430679550771,
        ],
        goal: [
            0.5401698102796781,
            1.2150592695471585,
            -0.6957746701529555,
            -1.0262148603819639,
            -0.844058294874849,
            2.954077884655929,
            2.1378526801412767,
        ],
    },
    LabExample {
        name: "lab-shelf",
        pair: "lab-shelf-demo",
        description: "a bookshelf turned about z with cans on its boards (generated: shelf seed 0)",
        kind: SceneKind::Shelf,
        seed: 0,
        start: [
            -0.3899048730325201,
            0.3663502225746247,
            1.6944075336526168,
            -0.6947062432967046,
            -2.865972139755207,
            1.7407192476463944,
            -2.1613296823169903,
        ],
        goal: [
            -1.2543419851842708,
            1.6272573245614375,
            2.294794708638092,
            -1.9342205883720713,
            1.1289654341809965,
            2.962691896813705,
            0.06012337160524872,
        ],
    },
    LabExample {
        name: "lab-cage",
        pair: "lab-cage-demo",
        description: "a cage of posts and beams with a can inside (generated: cage seed 2)",
        kind: SceneKind::Cage,
        seed: 2,
        start: [
            -2.8014176854203336,
            -1.1562062417598948,
            -1.5707157595727719,
            -0.8171615416101199,
            2.7483182269131263,
            1.1503912322593415,
            1.762544701573359,
        ],
        goal: [
            -2.268142675337479,
            0.10766282656866144,
            1.8998474378620291,
            -2.5972983299881003,
            1.0682127937569525,
            2.891657719746496,
            -1.5939779929947628,
        ],
    },
];

/// The example with this name.
pub fn lab_example(name: &str) -> Option<&'static LabExample> {
    LAB_EXAMPLES.iter().find(|example| example.name == name)
}
