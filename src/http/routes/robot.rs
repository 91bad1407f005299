//! `GET /v1/robot`: the robot model, its control points and limits; `?profile=fr3` for
//! another profile's limits.

use crate::api::robot::{RobotReport, robot_report};
use crate::api::{ApiError, robot_profile};
use crate::http::error::Problem;
use axum::Json;
use axum::extract::Query;
use axum::extract::rejection::QueryRejection;
use serde::Deserialize;

#[derive(Debug, Deserialize)]
pub struct RobotQuery {
    profile: Option<String>,
}

pub async fn get(
    query: Result<Query<RobotQuery>, QueryRejection>,
) -> Result<Json<RobotReport>, Problem> {
    let Query(query) = query.map_err(|e| ApiError::invalid(format!("query: {}", e.body_text())))?;
    let profile = robot_profile("profile", query.profile.as_deref())?;
    Ok(Json(robot_report(&profile)))
}
