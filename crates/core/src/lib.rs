//! The planning core: pure, synchronous and deterministic.
//!
//! It knows no HTTP, no async runtime and no global state. Time enters only through the
//! [`planner::Termination`] value a caller passes in, and randomness only through the seed of
//! a request. [`pipeline`] runs a whole plan: the planners of [`planner`], then the
//! shortening, timing and final check of [`trajectory`], all on one validity checker;
//! [`best_of`] chooses among several seeds' plans of one request. [`catalogue`] names the
//! scenes and start/goal pairs the service offers.

pub mod best_of;
pub mod catalogue;
pub mod collision;
pub mod experiment;
pub mod lab;
pub mod pipeline;
pub mod planner;
pub mod robot;
pub mod scene;
pub mod time_law;
pub mod trajectory;
