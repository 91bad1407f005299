//! `panda-planner maps`: the built-in maps (course maps, then lab examples), one per line.

use panda_planner::core::catalogue::{NamedScene, named_scenes};
use std::process::ExitCode;

pub fn run() -> ExitCode {
    for named in named_scenes() {
        let count = named.scene().obstacles.len();
        let noun = match (named, count) {
            (NamedScene::Course(_), 1) => "box",
            (NamedScene::Course(_), _) => "boxes",
            (NamedScene::Lab(_), 1) => "object",
            (NamedScene::Lab(_), _) => "objects",
        };
        println!(
            "{:<9} {count} {noun:<7} {}",
            named.name(),
            named.description()
        );
    }
    ExitCode::SUCCESS
}
