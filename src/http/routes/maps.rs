//! `GET /v1/maps` and `GET /v1/maps/{name}`.

use crate::api::error::Problem as ProblemDocument;
use crate::api::map::{MapDocument, MapList, map_document, map_list};
use crate::api::{ApiError, ErrorKind};
use crate::core::scene::builtin_map;
use crate::http::error::Problem;
use axum::Json;
use axum::extract::Path;

/// List the built-in maps
#[utoipa::path(
    get,
    path = "/v1/maps",
    operation_id = "listMaps",
    responses((status = 200, description = "The built-in maps.", body = MapList))
)]
pub async fn list() -> Json<MapList> {
    Json(map_list())
}

/// One built-in map: its boxes and original text
#[utoipa::path(
    get,
    path = "/v1/maps/{name}",
    operation_id = "getMap",
    params(("name" = String, Path, example = "map1")),
    responses(
        (status = 200, description = "The map.", body = MapDocument),
        (status = 404, description = "No built-in map has that name.",
            body = ProblemDocument, content_type = "application/problem+json"),
    )
)]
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
