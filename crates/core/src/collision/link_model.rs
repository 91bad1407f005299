//! How thick the arm's links are: the course's zero-thickness segments, capsules sized from
//! the real Panda, or the Panda's collision meshes themselves, each widened by a safety margin.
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
//! - [`LinkShape::Meshes`] is the Panda's collision meshes as exact convex solids
//!   ([`ArmMeshes`]: the nine link hulls and the URDF's finger boxes, fingers open): it
//!   contains the meshes because it is them, and accepts exactly the poses they leave free.
//!   The core reads no files, so a model of this shape carries the meshes the caller loaded
//!   ([`LinkModel::with_meshes`]); [`LinkModel::new`] refuses it. Its queries are
//!   [`super::arm_meshes`]'s, not the link segments'.
//!
//! The margin plays the part of franka_description's `safety_distance`, by which Franka
//! widens all those capsules at once. For the meshes it is the distance a part must keep: a
//! clearance is the GJK distance between the part's solid and the obstacle less the margin,
//! so a margin `m` refuses every pose with a mesh within `m` of an obstacle or of the floor.

use super::arm_meshes::{ArmMeshes, LoadedMeshes};
use crate::robot::LINKS;
use thiserror::Error;

/// Number of link segments a model gives a radius to.
pub const LINK_COUNT: usize = LINKS.len();

/// The least of per-link values (infinite for none below it): the whole arm's bound from the
/// links' own.
pub fn least_of_links(values: &[f64; LINK_COUNT]) -> f64 {
    values.iter().copied().fold(f64::INFINITY, f64::min)
}

/// Capsule radii of [`LinkShape::Capsules`], metres, in [`LINKS`] order.
pub const PANDA_CAPSULE_RADII: [f64; LINK_COUNT] = [0.06, 0.06, 0.06, 0.06, 0.06, 0.05, 0.04, 0.04];

const SEGMENT_RADII: [f64; LINK_COUNT] = [0.0; LINK_COUNT];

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
    /// The Panda's collision meshes as exact convex solids.
    Meshes,
}

impl LinkShape {
    /// Every shape, in the order the wire contract lists them.
    pub const ALL: [LinkShape; 3] = [LinkShape::Segments, LinkShape::Capsules, LinkShape::Meshes];

    /// The shape's name on the wire: `segments` or `capsules`.
    pub fn as_str(self) -> &'static str {
        match self {
            LinkShape::Segments => "segments",
            LinkShape::Capsules => "capsules",
            LinkShape::Meshes => "meshes",
        }
    }

    /// The shape with this wire name, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|shape| shape.as_str() == name)
    }

    /// Every link segment's radius, metres, in [`LINKS`] order (zero for the meshes, whose
    /// queries do not use the segments).
    #[inline]
    pub fn radii(self) -> &'static [f64; LINK_COUNT] {
        match self {
            LinkShape::Segments | LinkShape::Meshes => &SEGMENT_RADII,
            LinkShape::Capsules => &PANDA_CAPSULE_RADII,
        }
    }
}

/// Why a link model cannot be made.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum LinkModelError {
    #[error("link margin {0} m: must be a finite number >= 0 and <= {MAX_MARGIN}")]
    Margin(f64),
    #[error("the meshes link model needs the robot's collision meshes, and none are loaded")]
    MeshesNotLoaded,
}

/// The arm's collision volumes: a shape, a safety margin added to every link's radius, and
/// for [`LinkShape::Meshes`] the meshes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LinkModel {
    shape: LinkShape,
    margin: f64,
    meshes: Option<LoadedMeshes>,
}

impl LinkModel {
    /// The course's segments, with no margin.
    pub const SEGMENTS: LinkModel = LinkModel {
        shape: LinkShape::Segments,
        margin: 0.0,
        meshes: None,
    };
    /// Franka's capsules, with no margin.
    pub const CAPSULES: LinkModel = LinkModel {
        shape: LinkShape::Capsules,
        margin: 0.0,
        meshes: None,
    };

    /// `shape` widened by `margin` metres, refusing a margin outside `[0, MAX_MARGIN]` and
    /// the meshes (which only [`LinkModel::with_meshes`] can give).
    pub fn new(shape: LinkShape, margin: f64) -> Result<Self, LinkModelError> {
        if shape == LinkShape::Meshes {
            return Err(LinkModelError::MeshesNotLoaded);
        }
        Self::checked(shape, margin, None)
    }

    /// The meshes `meshes` kept `margin` metres from everything, refusing a margin outside
    /// `[0, MAX_MARGIN]`.
    pub fn with_meshes(meshes: LoadedMeshes, margin: f64) -> Result<Self, LinkModelError> {
        Self::checked(LinkShape::Meshes, margin, Some(meshes))
    }

    fn checked(
        shape: LinkShape,
        margin: f64,
        meshes: Option<LoadedMeshes>,
    ) -> Result<Self, LinkModelError> {
        if (0.0..=MAX_MARGIN).contains(&margin) {
            Ok(LinkModel {
                shape,
                margin,
                meshes,
            })
        } else {
            Err(LinkModelError::Margin(margin))
        }
    }

    /// The meshes a [`LinkShape::Meshes`] model queries; `None` for the other shapes.
    #[inline]
    pub fn meshes(self) -> Option<&'static ArmMeshes> {
        self.meshes.map(LoadedMeshes::meshes)
    }

    pub fn shape(self) -> LinkShape {
        self.shape
    }

    pub fn margin(self) -> f64 {
        self.margin
    }

    /// The capsule radius of one link segment, metres.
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
        assert_eq!(
            LinkModel::new(LinkShape::Meshes, 0.0),
            Err(LinkModelError::MeshesNotLoaded)
        );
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
