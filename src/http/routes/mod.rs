//! One file per resource; each handler extracts, converts through `api`, and answers.

pub mod course_pairs;
pub mod dashboard;
pub mod experiments;
pub mod health;
pub mod maps;
pub mod metrics;
pub mod openapi;
pub mod plan;
pub mod robot;
