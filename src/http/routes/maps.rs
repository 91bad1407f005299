//! `GET /v1/maps` and `GET /v1/maps/{name}`.

use crate::api::map::{MapDocument, MapList, map_document, map_list};
use crate::api::{ApiError, ErrorKind};
use crate::core::scene::builtin_map;
use crate::http::error::Problem;
use axum::Json;
use axum::extract::Path;

pub async fn list() -> Json<MapList> {
    Json(map_list())
}

pub async fn get(Path(name): Path<String>) -> Result<Json<MapDocument>, Problem> {
    builtin_map(&name)
        .map(|map| Json(map_document(map)))
        .ok_or_else(|| {
            Problem(ApiError::new(
                ErrorKind::NotFound,
                format!("map: no built-in map named {name:?}"),
            ))
        })
}
