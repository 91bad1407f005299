//! `panda-planner fk Q`: the control points at one configuration, as JSON.

use clap::Args;
use panda_planner::api::args::NumberList;
use panda_planner::api::convert::joint_vector;
use panda_planner::api::robot::control_points;
use panda_planner::core::robot::forward_kinematics;
use serde_json::json;
use std::process::ExitCode;

#[derive(Debug, Args)]
pub struct FkArgs {
    /// Seven comma-separated joint angles in radians.
    #[arg(allow_hyphen_values = true)]
    q: NumberList,
}

pub fn run(args: FkArgs) -> ExitCode {
    let q = match joint_vector("q", &args.q.0) {
        Ok(q) => q,
        Err(err) => {
            eprintln!("panda-planner fk: {}", err.detail);
            return ExitCode::from(2);
        }
    };
    let (rotation, position) = forward_kinematics(&q).end_effector();
    let rows: Vec<[f64; 3]> = rotation.row_iter().map(|r| [r[0], r[1], r[2]]).collect();
    let document = json!({
        "q": args.q.0,
        "control_points": control_points(&q),
        "end_effector": { "position": [position.x, position.y, position.z], "rotation": rows },
    });
    println!(
        "{}",
        serde_json::to_string_pretty(&document).expect("JSON values serialize")
    );
    ExitCode::SUCCESS
}
