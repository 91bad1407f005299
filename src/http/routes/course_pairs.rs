//! `GET /v1/course-pairs`.

use crate::api::course_pairs::{CoursePairList, course_pair_list};
use axum::Json;

pub async fn list() -> Json<CoursePairList> {
    Json(course_pair_list())
}
