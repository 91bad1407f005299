//! `GET /v1/robot`: the robot model, its control points and limits; `?profile=fr3` for
//! another profile's limits.

use crate::api::error::Problem as ProblemDocument;
use crate::api::robot::{RobotReport, robot_report};
use crate::api::schema::ProfileName;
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

/// The robot model: limits of every profile, control points, collision links and the self-collision model
#[utoipa::path(
    get,
    path = "/v1/robot",
    operation_id = "getRobot",
    params(("profile" = inline(Option<ProfileName>), Query,
        description = "The profile whose limits `joint_limits` holds (default `panda`). Unknown: 422, detail `profile: unknown robot profile \"ur5\" (expected one of panda, fr3)`.")),
    responses(
        (status = 200, description = "The robot.", body = RobotReport),
        (status = 422, description = "An unknown `profile`.",
            body = ProblemDocument, content_type = "application/problem+json"),
    )
)]
pub async fn get(
    query: Result<Query<RobotQuery>, QueryRejection>,
) -> Result<Json<RobotReport>, Problem> {
    let Query(query) = query.map_err(|e| ApiError::invalid(format!("query: {}", e.body_text())))?;
    let profile = robot_profile("profile", query.profile.as_deref())?;
    Ok(Json(robot_report(&profile)))
}
