//! Everything the service offers by name: the scenes (the course maps and the lab examples)
//! and the start/goal pairs (the course pairs and each lab example's start and goal).
//!
//! # Behaviour
//! One namespace for scenes and one for pairs, so a plan request's `map`, `GET /v1/maps`,
//! `GET /v1/course-pairs`, an experiment's `course_pair` and the command line resolve the
//! same names. The course maps come first, then the lab examples; the course pairs first,
//! then the examples' pairs. Names are matched exactly.
//!
//! # Cost
//! A lookup is a scan of nine scenes or twelve pairs; a lab scene is generated on each
//! [`NamedScene::scene`] call (microseconds).

use crate::lab::{LAB_EXAMPLES, LabExample};
use crate::scene::{BUILTIN_MAPS, BuiltinMap, COURSE_PAIRS, CoursePair, Scene};

/// The [`NamedScene::kind`] of a course map.
pub const COURSE_KIND: &str = "course";

/// A scene offered by name.
#[derive(Debug, Clone, Copy)]
pub enum NamedScene {
    /// A course map: axis-aligned boxes with the course's text.
    Course(&'static BuiltinMap),
    /// A generated lab scene: posed boxes and cylinders with ids.
    Lab(&'static LabExample),
}

impl NamedScene {
    pub fn name(&self) -> &'static str {
        match self {
            NamedScene::Course(map) => map.name,
            NamedScene::Lab(example) => example.name,
        }
    }

    pub fn description(&self) -> &'static str {
        match self {
            NamedScene::Course(map) => map.description,
            NamedScene::Lab(example) => example.description,
        }
    }

    /// What the scene is: `course` for a course map, else the lab scene's kind (`table`,
    /// `shelf`, `cage`).
    pub fn kind(&self) -> &'static str {
        match self {
            NamedScene::Course(_) => COURSE_KIND,
            NamedScene::Lab(example) => example.kind.name(),
        }
    }

    /// The scene's obstacles, without a floor.
    pub fn scene(&self) -> Scene {
        match self {
            NamedScene::Course(map) => map.scene(),
            NamedScene::Lab(example) => example.scene(),
        }
    }
}

/// Every named scene: the course maps, then the lab examples.
pub fn named_scenes() -> impl Iterator<Item = NamedScene> {
    let course = BUILTIN_MAPS.iter().map(NamedScene::Course);
    course.chain(LAB_EXAMPLES.iter().map(NamedScene::Lab))
}

/// The scene with this exact name.
pub fn named_scene(name: &str) -> Option<NamedScene> {
    named_scenes().find(|scene| scene.name() == name)
}

/// Every named pair: the course pairs, then the lab examples' start and goal.
pub fn named_pairs() -> impl Iterator<Item = CoursePair> {
    let course = COURSE_PAIRS.iter().copied();
    course.chain(LAB_EXAMPLES.iter().map(LabExample::course_pair))
}

/// The pair with this exact name.
pub fn named_pair(name: &str) -> Option<CoursePair> {
    named_pairs().find(|pair| pair.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_pair_names_a_scene_and_names_are_unique() {
        let scenes: Vec<&str> = named_scenes().map(|s| s.name()).collect();
        let pairs: Vec<&str> = named_pairs().map(|p| p.name).collect();
        for names in [&scenes, &pairs] {
            let mut sorted = names.to_vec();
            sorted.sort_unstable();
            sorted.dedup();
            assert_eq!(sorted.len(), names.len(), "{names:?} has a name twice");
        }
        for pair in named_pairs() {
            assert!(
                named_scene(pair.map).is_some(),
                "{} names {}",
                pair.name,
                pair.map
            );
        }
    }

    #[test]
    fn lab_examples_resolve_as_scenes_and_pairs() {
        let shelf = named_scene("lab-shelf").expect("lab-shelf is offered");
        assert_eq!(shelf.kind(), "shelf");
        assert_eq!(shelf.scene(), LAB_EXAMPLES[1].scene());
        let pair = named_pair("lab-shelf-demo").expect("its pair is offered");
        assert_eq!(pair.map, "lab-shelf");
        assert_eq!(pair.start, LAB_EXAMPLES[1].start);
        assert_eq!(named_scene("map3").map(|s| s.kind()), Some("course"));
        assert!(named_scene("lab-shelves").is_none());
        assert!(named_pair("lab-shelf").is_none());
    }
}
