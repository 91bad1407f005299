//! The wire contract: JSON types exactly as `openapi/openapi.json` documents them, and the
//! one place that converts wire values into core types, validating as it goes.
//!
//! The CLI and the HTTP service share everything here, so `panda-planner plan` prints the
//! same document `POST /v1/plan` answers.

pub mod clearance;
pub mod convert;
pub mod course_pairs;
pub mod error;
pub mod final_check;
pub mod map;
pub mod plan;
pub mod response;
pub mod robot;
pub mod schema;
pub mod trajectory;

pub use convert::{PlanJob, RequestLimits, parse_plan_request, robot_profile};
pub use error::{ApiError, ErrorKind};
pub use plan::PlanRequest;
pub use response::{PlanResponse, run_plan};
