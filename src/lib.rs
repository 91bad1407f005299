//! panda-planner: a motion-planning service for the Franka Emika Panda.
//!
//! Layers, dependencies pointing down only (see the book's architecture page): [`core`]
//! plans, purely and deterministically (crate `panda-planner-core`); [`api`] is the wire
//! contract and its validation (crate `panda-planner-api`); [`http`] is the axum service and
//! [`config`] its settings. The robot-side client behind `panda-stream` is its own crate,
//! `panda-planner-client`, sharing only `api` and `core` with the service.

pub use panda_planner_api as api;
pub use panda_planner_core as core;

pub mod access;
pub mod config;
pub mod http;
pub mod robot_meshes;
pub mod telemetry;
