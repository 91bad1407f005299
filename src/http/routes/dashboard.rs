//! The lab dashboard: `GET /` serves the page and `/assets/...` its files, all from the
//! directory `scripts/dashboard-assets.sh` installs (`ServeConfig::assets_dir`).
//!
//! Every file is served as its `.br` or `.gz` twin when the client accepts that encoding
//! (the install script writes the twins), with an `ETag` for revalidation. Files under
//! `vendor/` and `robot/` carry their package's version in their path and never change, so
//! they are cached for a year as `immutable`; the page itself (`index.html`, `app/`) is
//! revalidated on every load (`no-cache`), so an edited page shows at once. When the
//! directory has no `index.html`, `/` answers a short page naming the install command; the
//! API does not depend on any of this.

use crate::api::error::Problem as ProblemDocument;
use crate::api::{ApiError, ErrorKind};
use crate::http::AppState;
use crate::http::asset_dirs::{ASSET_DIRS, REVALIDATE};
use crate::http::error::Problem;
use axum::Router;
use axum::body::Body;
use axum::extract::{OriginalUri, Request, State};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{Html, IntoResponse, Response};
use std::convert::Infallible;
use std::path::{Path, PathBuf};
use tower::{Service, ServiceExt, service_fn};
use tower_http::services::{ServeDir, ServeFile};
use tower_http::set_header::SetResponseHeader;

/// The page, at the top of the asset directory.
pub const INDEX_FILE: &str = "index.html";
/// The command that installs the asset directory, as the fallback page names it.
pub const INSTALL_COMMAND: &str = "bash scripts/dashboard-assets.sh";

/// The asset routes, one per [`ASSET_DIRS`] entry; the contract documents them as one path.
#[utoipa::path(
    get,
    path = "/assets/{path}",
    operation_id = "dashboardAsset",
    summary = "A file of the dashboard",
    description = "`path` is one of `app/...` (the page's own modules, `Cache-Control: no-cache`), \
        `vendor/<package>@<version>/...` (three, urdf-loader, uplot) and \
        `robot/example-robot-data@<version>/...` (the Panda URDF and meshes), both \
        `Cache-Control: public, max-age=31536000, immutable`; it may contain `/`. Served as its \
        precompressed `.br` or `.gz` twin when the client accepts that encoding \
        (`Content-Encoding`, `Vary: accept-encoding`), with an `ETag`. Paths never leave the \
        asset directory.",
    params(("path" = String, Path, example = "app/main.js")),
    responses(
        (status = 200, description = "The file.", body = String, content_type = "*/*"),
        (status = 304, description = "Not modified (`If-None-Match` matched the file's `ETag`)."),
        (status = 404, description = "No such file in the asset directory.",
            body = ProblemDocument, content_type = "application/problem+json"),
    )
)]
pub fn asset_routes(dir: &Path) -> Router<AppState> {
    ASSET_DIRS.iter().fold(Router::new(), |router, asset| {
        router.nest_service(
            &format!("/assets/{}", asset.name),
            files(dir.join(asset.name), asset.cache_policy),
        )
    })
}

/// The lab dashboard: the scene, the plan form and the result
///
/// The page of the asset directory (`--assets-dir`, `PANDA_PLANNER_ASSETS_DIR`), in the
/// encoding the client accepts (`br`, `gzip` or none) with `Cache-Control: no-cache` and an
/// `ETag`. When the assets are not installed, a short page naming the command that installs
/// them (`bash scripts/dashboard-assets.sh`).
#[utoipa::path(
    get,
    path = "/",
    operation_id = "dashboard",
    responses(
        (status = 200, description = "The dashboard page, or the page saying how to install it.",
            body = String, content_type = "text/html"),
        (status = 304, description = "Not modified (`If-None-Match` matched the page's `ETag`)."),
    )
)]
pub async fn index(State(state): State<AppState>, request: Request) -> Response {
    let index = state.assets_dir.join(INDEX_FILE);
    let installed = tokio::fs::metadata(&index)
        .await
        .is_ok_and(|meta| meta.is_file());
    if !installed {
        return not_installed(&state.assets_dir);
    }
    let served = ServeFile::new(index)
        .precompressed_br()
        .precompressed_gzip()
        .oneshot(request)
        .await;
    match served {
        Ok(response) => with_cache_policy(response.map(Body::new), REVALIDATE),
        Err(never) => match never {},
    }
}

/// One directory of files with its cache policy; a missing file is a 404 problem.
fn files(
    dir: PathBuf,
    cache_policy: &'static str,
) -> impl Service<
    Request,
    Response = Response,
    Error = Infallible,
    Future = impl Future<Output = Result<Response, Infallible>> + Send,
> + Clone
+ Send
+ Sync
+ 'static {
    let serve = ServeDir::new(dir)
        .precompressed_br()
        .precompressed_gzip()
        .fallback(service_fn(missing_file))
        .map_response(IntoResponse::into_response);
    SetResponseHeader::overriding(serve, header::CACHE_CONTROL, move |response: &Response| {
        cacheable(response.status()).then_some(HeaderValue::from_static(cache_policy))
    })
}

fn cacheable(status: StatusCode) -> bool {
    status.is_success() || status == StatusCode::NOT_MODIFIED
}

fn with_cache_policy(mut response: Response, policy: &'static str) -> Response {
    if cacheable(response.status()) {
        response
            .headers_mut()
            .insert(header::CACHE_CONTROL, HeaderValue::from_static(policy));
    }
    response
}

async fn missing_file(request: Request) -> Result<Response, Infallible> {
    let path = request.extensions().get::<OriginalUri>().map_or_else(
        || request.uri().path().to_string(),
        |uri| uri.path().to_string(),
    );
    Ok(Problem(ApiError::new(
        ErrorKind::NotFound,
        format!("path: no file at {path}"),
    ))
    .into_response())
}

/// The page served when the asset directory is missing: what to run, and that the API works.
fn not_installed(dir: &Path) -> Response {
    let dir = escape_html(&dir.display().to_string());
    let page = format!(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
         <title>panda-planner: dashboard not installed</title></head>\n<body>\
         <h1>The dashboard is not installed</h1>\n\
         <p>Its files (three.js, urdf-loader, uPlot and the Panda meshes) are not in \
         <code>{dir}</code>. Install them from the repository with</p>\n\
         <pre>{INSTALL_COMMAND}</pre>\n\
         <p>then reload this page (or start the service with <code>bash scripts/serve.sh</code>, \
         which installs them first). Another directory can be given with \
         <code>--assets-dir</code> or <code>PANDA_PLANNER_ASSETS_DIR</code>.</p>\n\
         <p>The API works without them: <a href=\"/openapi.json\">/openapi.json</a>, \
         <a href=\"/v1/maps\">/v1/maps</a>, <a href=\"/v1/robot\">/v1/robot</a>, \
         <code>POST /v1/plan</code>.</p>\n</body></html>\n"
    );
    let mut response = Html(page).into_response();
    response
        .headers_mut()
        .insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
    response
}

fn escape_html(text: &str) -> String {
    text.chars()
        .map(|c| match c {
            '&' => "&amp;".to_string(),
            '<' => "&lt;".to_string(),
            '>' => "&gt;".to_string(),
            '"' => "&quot;".to_string(),
            c => c.to_string(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_install_page_escapes_the_directory_name() {
        assert_eq!(escape_html("/tmp/<a&b>\""), "/tmp/&lt;a&amp;b&gt;&quot;");
    }
}
