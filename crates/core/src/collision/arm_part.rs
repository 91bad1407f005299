//! Which volume of the arm a clearance names: a link segment of the segment and capsule
//! models, or a part of the meshes model.
//!
//! # Behaviour
//! A link is named by its two control points (`joint7-end_effector`, [`LINKS`]); a mesh part
//! by its Franka link or finger box (`hand`, `leftfinger2`, [`MESH_PART_NAMES`]). Parts order
//! links before mesh parts, then by index, which is how ties between equal clearances are
//! broken.

use super::arm_meshes::MESH_PART_NAMES;
use crate::robot::LINKS;

/// One volume of the arm's link model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ArmPart {
    /// Link segment `i` of [`LINKS`] (segments and capsules).
    Link(usize),
    /// Part `i` of [`ArmMeshes::parts`](super::arm_meshes::ArmMeshes::parts) (meshes).
    Mesh(usize),
}

impl ArmPart {
    /// The part as messages and responses name it.
    pub fn name(self) -> String {
        match self {
            ArmPart::Link(link) => LINKS[link].name(),
            ArmPart::Mesh(part) => MESH_PART_NAMES[part].to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_and_mesh_parts_are_named_as_their_models_name_them() {
        assert_eq!(ArmPart::Link(6).name(), "joint7-end_effector");
        assert_eq!(ArmPart::Mesh(8).name(), "hand");
        assert_eq!(ArmPart::Mesh(16).name(), "rightfinger3");
        assert!(ArmPart::Link(7) < ArmPart::Mesh(0));
    }
}
