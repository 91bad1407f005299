//! `panda-planner maps`: the built-in maps, one per line.

use panda_planner::core::scene::BUILTIN_MAPS;
use std::process::ExitCode;

pub fn run() -> ExitCode {
    for map in &BUILTIN_MAPS {
        let count = map.scene().obstacles.len();
        let boxes = if count == 1 { "box" } else { "boxes" };
        println!("{:<9} {count} {boxes:<6} {}", map.name, map.description);
    }
    ExitCode::SUCCESS
}
