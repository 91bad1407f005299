//! The wire contract: JSON types exactly as `openapi/openapi.json` documents them, and the
//! one place that converts wire values into core types, validating as it goes.
//!
//! The CLI and the HTTP service share everything here, so `panda-planner plan` prints the
//! same document `POST /v1/plan` answers.

pub mod args;
pub mod attempts;
pub mod attempts_report;
pub mod clearance;
pub mod convert;
pub mod course_pairs;
pub mod error;
pub mod experiment;
pub mod final_check;
pub mod map;
pub mod object_documents;
pub mod objects;
pub mod plan;
pub mod response;
pub mod robot;
pub mod scene_objects;
pub mod schema;
pub mod status;
pub mod trajectory;

pub use convert::{RequestLimits, parse_plan_request, plan_job, robot_profile};
pub use error::{ApiError, ErrorKind};
pub use panda_planner_core::pipeline::PlanJob;
pub use plan::PlanRequest;
pub use response::PlanResponse;
pub use status::PlanStatus;
