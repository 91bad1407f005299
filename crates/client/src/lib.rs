//! The robot-side client behind `panda-stream`: get a plan ([`fetch`], over the checked
//! connection of [`link`], an `https://` server verified against [`trust`]), check it into 1 ms
//! setpoints ([`plan`]), and stream one position command per cycle ([`playback`], [`stream`])
//! to a [`backend`]: the simulated Panda, or the real one through `franka-rs` (feature
//! `franka`). [`token`] is the bearer token sent to a service that asks for one. [`sink`] writes the command stream of a dry run; [`report`] is what the run
//! tells the operator.
//!
//! It shares only [`panda_planner_api`] (the response's shape) and [`panda_planner_core::trajectory`] (the
//! evaluation of the plan's trajectory into 1 ms commands, and the jerk-limited profiles of
//! the approach and the stop) with the service.

pub mod backend;
pub mod fetch;
pub mod link;
pub mod plan;
pub mod playback;
pub mod report;
pub mod sink;
pub mod stream;
pub mod token;
pub mod trust;
