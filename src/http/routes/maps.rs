//! `GET /v1/maps` and `GET /v1/maps/{name}`.

use crate::api::error::Problem as ProblemDocument;
use crate::api::map::{MapDocument, MapList, map_document, map_list};
use crate::api::{ApiError, ErrorKind};
use crate::core::catalogue::named_scene;
use crate::http::error::Problem;
use axum::Json;
use axum::extract::Path;

/// List the built-in maps
///
/// The course maps, then the lab examples (generated table, shelf and cage scenes), each with
/// its kind and obstacle count.
#[utoipa::path(
    get,
    path = "/v1/maps",
    operation_id = "listMaps",
    responses((status = 200, description = "The built-in maps.", body = MapList))
)]
pub async fn list() -> Json<MapList> {
    Json(map_list())
}

/// One built-in map in the form a plan request may post back
///
/// A course map's boxes and original text, or a lab example's posed objects with their ids.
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
    named_scene(&name)
        .map(|named| Json(map_document(named)))
        .ok_or_else(|| {
            Problem(ApiError::new(
                ErrorKind::NotFound,
                format!("map: no built-in map named {name:?}"),
            ))
        })
}
