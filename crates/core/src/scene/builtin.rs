//! The six course maps, built in under their course names.

use super::map_file::parse_map_file;
use super::obstacle::Scene;

/// A built-in map: its name, what it is, and its text in the course format.
#[derive(Debug, Clone, Copy)]
pub struct BuiltinMap {
    pub name: &'static str,
    pub description: &'static str,
    pub text: &'static str,
}

impl BuiltinMap {
    /// The map's obstacles.
    pub fn scene(&self) -> Scene {
        parse_map_file(self.text).expect("built-in maps are valid course map text")
    }
}

/// The course maps of MEAM 520 Lab 4, with the numbers of the course's files.
pub const BUILTIN_MAPS: [BuiltinMap; 6] = [
    BuiltinMap {
        name: "map1",
        description: "a thin horizontal plate centred at z = 0.5 m",
        text: include_str!("../../../../maps/map1.txt"),
    },
    BuiltinMap {
        name: "map2",
        description: "a narrow passage between two thin walls",
        text: include_str!("../../../../maps/map2.txt"),
    },
    BuiltinMap {
        name: "map3",
        description: "one box in front of the robot",
        text: include_str!("../../../../maps/map3.txt"),
    },
    BuiltinMap {
        name: "map4",
        description: "an overhead slab and a low pillar",
        text: include_str!("../../../../maps/map4.txt"),
    },
    BuiltinMap {
        name: "map5",
        description: "a 0.1 m thick wall in front of the robot",
        text: include_str!("../../../../maps/map5.txt"),
    },
    BuiltinMap {
        name: "emptyMap",
        description: "no obstacles",
        text: include_str!("../../../../maps/emptyMap.txt"),
    },
];

/// Looks a built-in map up by its exact name.
pub fn builtin_map(name: &str) -> Option<&'static BuiltinMap> {
    BUILTIN_MAPS.iter().find(|map| map.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_map_parses_with_the_course_box_counts() {
        let counts: Vec<(&str, usize)> = BUILTIN_MAPS
            .iter()
            .map(|m| (m.name, m.scene().obstacles.len()))
            .collect();
        assert_eq!(
            counts,
            [
                ("map1", 1),
                ("map2", 2),
                ("map3", 1),
                ("map4", 2),
                ("map5", 1),
                ("emptyMap", 0)
            ]
        );
    }

    #[test]
    fn map2_walls_match_the_course_file() {
        let scene = builtin_map("map2").unwrap().scene();
        assert_eq!(
            scene.boxes().next().unwrap().bounds(),
            [0.18, 0.19665, -0.25, 0.69, 0.20335, 0.65]
        );
        assert_eq!(
            scene.boxes().nth(1).unwrap().bounds(),
            [0.18, -0.20335, -0.25, 0.69, -0.19665, 0.65]
        );
    }

    #[test]
    fn unknown_names_are_not_found() {
        assert!(builtin_map("map6").is_none());
        assert!(builtin_map("MAP1").is_none());
    }
}
