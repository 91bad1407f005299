//! Start/goal pairs published with the course maps (notes §5): the demo scripts' pairs and
//! the students' extra pairs that lie inside the joint limits and are collision-free.
//!
//! They are test vectors for every planner and the presets of the dashboard's form.

use crate::robot::HANDOUT_POSE;

/// One start/goal pair on a built-in map.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoursePair {
    pub name: &'static str,
    pub map: &'static str,
    pub start: [f64; 7],
    pub goal: [f64; 7],
    /// Where the pair was published.
    pub source: &'static str,
}

/// Every course pair, official ones first.
pub const COURSE_PAIRS: [CoursePair; 9] = [
    CoursePair {
        name: "map1-demo",
        map: "map1",
        start: [0.0, -1.0, 0.0, -2.0, 0.0, 1.57, 0.0],
        goal: [-1.2, 1.57, 1.57, -2.07, -1.57, 1.57, 0.7],
        source: "course potentialField_demo.py test 1",
    },
    CoursePair {
        name: "map2-demo",
        map: "map2",
        start: [0.0, 0.4, 0.0, -2.5, 0.0, 2.7, 0.707],
        goal: [1.9, 1.57, -1.57, -1.57, 1.57, 1.57, 0.707],
        source: "course potentialField_demo.py test 2",
    },
    CoursePair {
        name: "map3-demo",
        map: "map3",
        start: [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707],
        goal: [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707],
        source: "course planning_demo.py test 2 (2022-23)",
    },
    CoursePair {
        name: "map2-student",
        map: "map2",
        start: HANDOUT_POSE,
        goal: [
            0.40586, 0.01584, 0.38218, -1.86523, -0.0062, 1.87991, 1.57528,
        ],
        source: "student pair, 2021 (NaiveD planning_demo.py)",
    },
    CoursePair {
        name: "map2-student-2",
        map: "map2",
        start: [
            -0.16344, -0.84826, 0.12434, -2.61019, 0.09496, 1.76492, 0.68605,
        ],
        goal: [-0.5767, -0.0745, 1.2743, -0.0819, -1.0496, 2.2222, -0.8858],
        source: "student pair, 2021 (NaiveD planning_demo.py)",
    },
    CoursePair {
        name: "map3-student",
        map: "map3",
        start: [
            -0.39976, 0.04211, -0.39125, -1.96422, 0.01768, 2.0031, -0.0127,
        ],
        goal: [0.4272, 0.04166, 0.36336, -1.96423, -0.0163, 2.00312, 1.5825],
        source: "student pair, 2021 (NaiveD planning_demo.py)",
    },
    CoursePair {
        name: "map3-student-2",
        map: "map3",
        start: [-0.7407, -0.264, -0.9245, -2.0476, -0.2632, 1.862, -0.8108],
        goal: [0.5696, 0.364, 0.108, -1.778, -0.00035, 2.118, 1.427],
        source: "student pair, Fall 2023 (orlando21lara rrt_demo.py)",
    },
    CoursePair {
        name: "map4-student",
        map: "map4",
        start: [
            -0.16344, -0.84826, 0.12434, -2.61019, 0.09496, 1.76492, 0.68605,
        ],
        goal: [-0.5767, -0.0745, 1.2743, -0.0819, -1.0496, 2.2222, -0.8858],
        source: "student pair, 2021 (NaiveD planning_demo.py)",
    },
    CoursePair {
        name: "map4-student-2",
        map: "map4",
        start: [
            0.01967448,
            0.04546567,
            -0.02241544,
            -2.53605974,
            0.03051571,
            2.5404769,
            0.72864662,
        ],
        goal: [-0.0178, -0.1318, 0.0198, -1.2949, 0.0298, 2.3562, 0.7534],
        source: "student pair, Fall 2023 (orlando21lara rrt_demo.py)",
    },
];

/// The pairs published for one map.
pub fn pairs_for(map: &str) -> impl Iterator<Item = &'static CoursePair> + '_ {
    COURSE_PAIRS.iter().filter(move |p| p.map == map)
}

/// The pair with this name.
pub fn course_pair(name: &str) -> Option<&'static CoursePair> {
    COURSE_PAIRS.iter().find(|p| p.name == name)
}
