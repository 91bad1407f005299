//! `GET /v1/course-pairs`.

use crate::api::course_pairs::{CoursePairList, course_pair_list};
use axum::Json;

/// The course's start/goal pairs on the built-in maps
///
/// The pairs published with the course maps (the demo scripts' and students' pairs that lie
/// inside the joint limits and are collision-free with the course's segment links), official
/// ones first.
#[utoipa::path(
    get,
    path = "/v1/course-pairs",
    operation_id = "listCoursePairs",
    responses((status = 200, description = "The course pairs.", body = CoursePairList))
)]
pub async fn list() -> Json<CoursePairList> {
    Json(course_pair_list())
}
