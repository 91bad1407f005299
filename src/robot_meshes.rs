//! The Panda's collision meshes read from disk: example-robot-data's STL files, which
//! `scripts/dashboard-assets.sh` installs under `web/dist/robot/`, parsed into the core's
//! [`ArmMeshes`] (the core itself does no IO).
//!
//! # Behaviour
//! [`installed_mesh_dir`] finds the newest installed example-robot-data under an assets
//! directory (`web/dist` in a checkout); [`load_arm_meshes`] reads the nine link meshes from
//! such a directory and builds the arm with the fingers fully open. Errors name the file.
//! [`installed_arm_meshes`] is what the service does at start: the installed meshes, loaded
//! once per directory for the whole process and kept for every plan's `meshes` link model.
//!
//! # Cost
//! Reading and parsing nine small STL files and taking their convex hulls: milliseconds,
//! once per directory and process.

use crate::config::DEFAULT_ASSETS_DIR;
use crate::core::collision::arm_meshes::{ArmMeshes, FINGER_TRAVEL, LoadedMeshes};
use crate::core::collision::stl::parse_stl;
use crate::core::robot::link_frames::{FRANKA_LINK_COUNT, FRANKA_LINK_NAMES};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// The collision-mesh directory of the newest example-robot-data under `assets`
/// (`assets/robot/example-robot-data@<version>/robots/panda_description/meshes/collision`),
/// or `None` when none is installed.
pub fn installed_mesh_dir(assets: &Path) -> Option<PathBuf> {
    let newest = std::fs::read_dir(assets.join("robot"))
        .ok()?
        .flatten()
        .map(|entry| entry.path())
        .max()?;
    let dir = newest.join("robots/panda_description/meshes/collision");
    dir.is_dir().then_some(dir)
}

/// The arm from the link meshes in `dir` (`link0.stl` … `link7.stl`, `hand.stl`), fingers
/// fully open.
pub fn load_arm_meshes(dir: &Path) -> Result<ArmMeshes, String> {
    let mut meshes: [Vec<_>; FRANKA_LINK_COUNT] = Default::default();
    for (link, mesh) in meshes.iter_mut().enumerate() {
        let path = dir.join(format!("{}.stl", FRANKA_LINK_NAMES[link]));
        let bytes = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        *mesh = parse_stl(&bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    ArmMeshes::new(&meshes, FINGER_TRAVEL).map_err(|e| format!("{}: {e}", dir.display()))
}

/// The meshes installed under `assets`, loaded on the first call for their directory and
/// shared by every later one; an error says what is missing or which file is bad.
pub fn installed_arm_meshes(assets: &Path) -> Result<LoadedMeshes, String> {
    static LOADED: OnceLock<Mutex<HashMap<PathBuf, LoadedMeshes>>> = OnceLock::new();
    let dir = installed_mesh_dir(assets).ok_or_else(|| {
        format!(
            "no robot collision meshes under {} (scripts/dashboard-assets.sh installs them)",
            assets.display()
        )
    })?;
    let mut loaded = LOADED
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(meshes) = loaded.get(&dir) {
        return Ok(*meshes);
    }
    let meshes = LoadedMeshes::keep(load_arm_meshes(&dir)?);
    loaded.insert(dir, meshes);
    Ok(meshes)
}

/// The meshes a local command (`plan`, `experiment`) plans with: those installed in the
/// assets directory a service started here would use (`PANDA_PLANNER_ASSETS_DIR`, else the
/// checkout's `web/dist`), so that a document gives the same answer locally and on such a
/// service; `None` when none are installed.
pub fn local_arm_meshes() -> Option<LoadedMeshes> {
    let assets = std::env::var_os("PANDA_PLANNER_ASSETS_DIR")
        .map_or_else(|| PathBuf::from(DEFAULT_ASSETS_DIR), PathBuf::from);
    installed_arm_meshes(&assets).ok()
}
