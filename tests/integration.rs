//! Every integration test of the package, one module per file of `tests/`, in one test
//! binary: `cargo test --test integration planner::` runs one file's tests. One binary links
//! the dependencies once and compiles the shared helpers of `common/` once, where a binary
//! per file did both twenty times (see the book's Testing page for the build times).

mod common;

mod arm_meshes;
mod clearance_queries;
mod dense_recheck;
mod experiment_command;
mod final_check;
mod health_command;
mod kinematics;
mod lab_scenes;
mod mesh_link_model;
mod parsers;
mod plan_api;
mod planner;
mod planners;
mod scene_primitives;
mod self_collision;
mod service;
mod stream_client;
mod stream_e2e;
mod tls;
mod trajectory_limits;
