//! How thick the arm's links are: the course's zero-thickness segments, capsules sized
//! from the real Panda around them, or spheres fitted to the Panda's collision meshes in
//! Franka's own link frames, each widened by a safety margin.
//!
//! # Behaviour
//! Every model keeps the link segments of [`LINKS`] and widens link `i` into a capsule of
//! radius [`LinkModel::radius`]`(i)`: the shape's radius for that link plus the model's
//! margin. A link's clearance from a box is the segment's distance minus that radius.
//!
//! - [`LinkShape::Segments`] is the MEAM 520 course checker: radius 0 everywhere, touching a
//!   face, edge or corner counts as contact (the course's `detectCollision`). The `apf` planner
//!   reproduces the report with it (and no margin).
//! - [`LinkShape::Capsules`] sizes each course segment from Franka's own collision capsules,
//!   the `collision_capsule` elements of `franka_description` (frankaemika/franka_ros,
//!   `franka_description/robots/panda_arm.xacro` @ 034e284 and
//!   `franka_description/robots/common/franka_hand.xacro` @ 4e8558d). Those capsules have
//!   radius 0.06 m on links 1 to 5 (link 5 adds a thin 0.025 m part), 0.05 m on link 6,
//!   0.04 m on link 7 and 0.04 m across the hand (with 0.02 m at the fingers). A course segment
//!   spans the bodies between two joint centres, so it takes the largest radius of the Franka
//!   capsules it covers:
//!
//!   | course link | Franka bodies it covers | radius |
//!   |---|---|---|
//!   | joint1–joint2 | link1 column | 0.06 |
//!   | joint2–joint3 | link2, link3 (upper arm) | 0.06 |
//!   | joint3–joint4 | link3, link4 (elbow) | 0.06 |
//!   | joint4–joint5 | link4, link5 (forearm) | 0.06 |
//!   | joint5–joint6 | link5 base, link6 | 0.06 |
//!   | joint6–joint7 | link6 (wrist) | 0.05 |
//!   | joint7–end_effector | link7, flange, hand centre | 0.04 |
//!   | hand_left–hand_right | the hand across its fingers | 0.04 |
//!
//!   As a cross-check, NVIDIA's STORM sphere model of the real Panda (NVlabs/storm,
//!   `content/configs/robot/franka_real_robot.yml` @ e53556b) uses 0.05–0.06 m spheres along
//!   links 1 to 6 (0.1 m around the shoulder housings), 0.05 m on link 7 and up to 0.05 m on
//!   the hand: Franka's capsules are the tighter of the two and are used here. The course's
//!   segments stay the capsule axes, so the volumes follow the course geometry, not Franka's
//!   exact link frames.
//!
//! - [`LinkShape::Spheres`] is the default of the planners that do not reproduce the report:
//!   the spheres of [`super::link_spheres`], fixed in Franka's link frames and fitted to the
//!   Panda's collision meshes so that they contain them (see that module for the procedure
//!   and the figures that chose it over capsules).
//!
//! The margin plays the part of franka_description's `safety_distance`, by which Franka
//! widens all those capsules at once; in the sphere model it widens every sphere.

use crate::robot::LINKS;
use thiserror::Error;

/// Number of link segments a model gives a radius to.
pub const LINK_COUNT: usize = LINKS.len();

/// Capsule radii of [`LinkShape::Capsules`], metres, in [`LINKS`] order.
pub const PANDA_CAPSULE_RADII: [f64; LINK_COUNT] = [0.06, 0.06, 0.06, 0.06, 0.06, 0.05, 0.04, 0.04];

const SEGMENT_RADII: [f64; LINK_COUNT] = [0.0; LINK_COUNT];

/// The course links' names in [`LINKS`] order, as [`crate::robot::Link::name`] spells them.
pub const LINK_NAMES: [&str; LINK_COUNT] = [
    "joint1-joint2",
    "joint2-joint3",
    "joint3-joint4",
    "joint4-joint5",
    "joint5-joint6",
    "joint6-joint7",
    "joint7-end_effector",
    "hand_left-hand_right",
];

/// The largest margin a model may add to every link, metres.
pub const MAX_MARGIN: f64 = 0.5;

/// The shape of the arm's collision volumes before any margin.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum LinkShape {
    /// The course's zero-thickness link segments.
    #[default]
    Segments,
    /// Capsules around the segments, sized from Franka's collision capsules.
    Capsules,
    /// Spheres fitted to the collision meshes, in Franka's link frames.
    Spheres,
}

impl LinkShape {
    /// Every shape, in the order the wire contract lists them.
    pub const ALL: [LinkShape; 3] = [LinkShape::Segments, LinkShape::Capsules, LinkShape::Spheres];

    /// The shape's name on the wire: `segments`, `capsules` or `spheres`.
    pub fn as_str(self) -> &'static str {
        match self {
            LinkShape::Segments => "segments",
            LinkShape::Capsules => "capsules",
            LinkShape::Spheres => "spheres",
        }
    }

    /// The shape with this wire name, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|shape| shape.as_str() == name)
    }

    /// Every course link's radius, metres, in [`LINKS`] order; zero for the sphere model,
    /// which has no volume on the course's links (its volumes are [`super::link_spheres`]).
    #[inline]
    pub fn radii(self) -> &'static [f64; LINK_COUNT] {
        match self {
            LinkShape::Segments | LinkShape::Spheres => &SEGMENT_RADII,
            LinkShape::Capsules => &PANDA_CAPSULE_RADII,
        }
    }
}

/// Why a margin cannot widen the links.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
#[error("link margin {margin} m: must be a finite number >= 0 and <= {MAX_MARGIN}")]
pub struct MarginError {
    pub margin: f64,
}

/// The arm's collision volumes: a shape and a safety margin added to every link's radius.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinkModel {
    shape: LinkShape,
    margin: f64,
}

impl LinkModel {
    /// The course's segments, with no margin.
    pub const SEGMENTS: LinkModel = LinkModel {
        shape: LinkShape::Segments,
        margin: 0.0,
    };
    /// Franka's capsules, with no margin.
    pub const CAPSULES: LinkModel = LinkModel {
        shape: LinkShape::Capsules,
        margin: 0.0,
    };
    /// The spheres fitted to the meshes, with no margin.
    pub const SPHERES: LinkModel = LinkModel {
        shape: LinkShape::Spheres,
        margin: 0.0,
    };

    /// `shape` widened by `margin` metres, refusing a margin outside `[0, MAX_MARGIN]`.
    pub fn new(shape: LinkShape, margin: f64) -> Result<Self, MarginError> {
        if (0.0..=MAX_MARGIN).contains(&margin) {
            Ok(LinkModel { shape, margin })
        } else {
            Err(MarginError { margin })
        }
    }

    pub fn shape(self) -> LinkShape {
        self.shape
    }

    pub fn margin(self) -> f64 {
        self.margin
    }

    /// The capsule radius of one course link, metres (the margin alone in the sphere model).
    #[inline]
    pub fn radius(self, link: usize) -> f64 {
        self.shape.radii()[link] + self.margin
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_unknown_names_are_refused() {
        for shape in LinkShape::ALL {
            assert_eq!(LinkShape::from_name(shape.as_str()), Some(shape));
        }
        assert_eq!(LinkShape::from_name("capsule"), None);
        assert_eq!(LinkModel::default(), LinkModel::SEGMENTS);
    }

    #[test]
    fn link_names_are_the_course_links_names() {
        for (link, name) in LINKS.iter().zip(LINK_NAMES) {
            assert_eq!(link.name(), name);
        }
    }

    #[test]
    fn segments_are_thin_and_capsules_thin_towards_the_hand() {
        assert!((0..LINK_COUNT).all(|link| LinkModel::SEGMENTS.radius(link) == 0.0));
        let capsules: Vec<f64> = (0..LINK_COUNT)
            .map(|link| LinkModel::CAPSULES.radius(link))
            .collect();
        assert!(capsules.iter().all(|&r| r > 0.0));
        assert!(capsules[..6].windows(2).all(|w| w[0] >= w[1]));
    }

    #[test]
    fn the_margin_widens_every_link_and_must_be_in_range() {
        let padded = LinkModel::new(LinkShape::Capsules, 0.01).unwrap();
        assert!((padded.radius(0) - 0.07).abs() < 1e-15);
        assert_eq!(
            LinkModel::new(LinkShape::Segments, 0.02).unwrap().radius(3),
            0.02
        );
        for margin in [-0.001, 0.6, f64::NAN, f64::INFINITY] {
            let err = LinkModel::new(LinkShape::Segments, margin).unwrap_err();
            assert!(err.to_string().starts_with("link margin"), "{err}");
        }
    }
}
