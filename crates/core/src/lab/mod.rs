//! Generated lab scenes for benchmarks, tests and examples: seeded tables, shelves and cages
//! in MotionBenchMaker's style ([`scenes`]), and pick poses next to their obstacles that are
//! free for the robot's collision meshes ([`pick_poses`]), and a few of them with a start and
//! goal as named examples ([`examples`]).

pub mod examples;
pub mod pick_poses;
pub mod scenes;

pub use examples::{LAB_EXAMPLES, LabExample, lab_example};
pub use pick_poses::{HAND_NEAR, PickPoses};
pub use scenes::SceneKind;
