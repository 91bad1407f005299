//! Scenes: axis-aligned boxes and posed primitives (oriented boxes, cylinders, spheres) in
//! metres in the robot base frame, read from the course's text map format or given directly,
//! the six built-in course maps, and the optional floor.

pub mod builtin;
#[cfg(test)]
pub mod cluttered;
pub mod course_pairs;
pub mod floor;
pub mod map_file;
pub mod obstacle;
pub mod primitive;

pub use builtin::{BUILTIN_MAPS, BuiltinMap, builtin_map};
pub use course_pairs::{COURSE_PAIRS, CoursePair, course_pair, pairs_for};
pub use floor::{DEFAULT_FLOOR_HEIGHT, Floor, FloorError, MAX_FLOOR_HEIGHT};
pub use map_file::{MapFileError, parse_map_file};
pub use obstacle::{BoxError, BoxObstacle, Names, Obstacle, Scene};
pub use primitive::{Cylinder, OrientedBox, Pose, PrimitiveError, Sphere, pose};
