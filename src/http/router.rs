//! The router, built by one function that both the server and the tests call: the API,
//! the probes and the dashboard (`/` and `/assets/`).
//!
//! Layers, outermost first: request id (accepted from or set in `x-request-id`, echoed
//! back), a tracing span per request carrying that id, CORS, per-route request metrics,
//! tokens and rate limits ([`access`]), and the body-size limit. Error answers are logged at debug level only: a 503 storm under
//! overload is counted by the metrics, not written line by line.

use super::access;
use super::routes::{
    course_pairs, dashboard, experiments, health, maps, metrics, openapi, plan, robot,
};
use super::state::AppState;
use crate::api::{ApiError, ErrorKind};
use crate::config::CorsOrigin;
use crate::http::error::Problem;
use crate::http::metrics::RequestLabels;
use axum::Router;
use axum::extract::{ConnectInfo, DefaultBodyLimit, MatchedPath, Request, State};
use axum::http::{HeaderName, Method};
use axum::middleware::{self, Next};
use axum::response::Response;
use axum::routing::{get, post};
use std::net::SocketAddr;
use tower::ServiceBuilder;
use tower_http::cors::{AllowOrigin, Any, CorsLayer};
use tower_http::request_id::{
    MakeRequestUuid, PropagateRequestIdLayer, RequestId, SetRequestIdLayer,
};
use tower_http::trace::{DefaultOnFailure, TraceLayer};
use tracing::Level;

const REQUEST_ID: HeaderName = HeaderName::from_static("x-request-id");

pub fn router(state: AppState) -> Router {
    let routes = Router::new()
        .route("/", get(dashboard::index))
        .merge(dashboard::asset_routes(&state.assets_dir))
        .route("/v1/plan", post(plan::plan))
        .route("/v1/experiments", post(experiments::run))
        .route("/v1/maps", get(maps::list))
        .route("/v1/maps/{name}", get(maps::get))
        .route("/v1/robot", get(robot::get))
        .route("/v1/course-pairs", get(course_pairs::list))
        .route("/healthz", get(health::healthz))
        .route("/readyz", get(health::readyz))
        .route("/metrics", get(metrics::get))
        .route("/openapi.json", get(openapi::get))
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .layer(DefaultBodyLimit::max(state.max_body_bytes))
        .layer(middleware::from_fn_with_state(state.clone(), access_guard))
        .layer(middleware::from_fn_with_state(
            state.clone(),
            record_request,
        ));
    let cors = cors_layer(&state.cors_origins.0);
    routes.with_state(state).layer(
        ServiceBuilder::new()
            .layer(SetRequestIdLayer::new(REQUEST_ID, MakeRequestUuid))
            .layer(PropagateRequestIdLayer::new(REQUEST_ID))
            .layer(
                TraceLayer::new_for_http()
                    .make_span_with(request_span)
                    .on_failure(DefaultOnFailure::new().level(Level::DEBUG)),
            )
            .option_layer(cors),
    )
}

fn request_span(request: &Request) -> tracing::Span {
    let id = request
        .extensions()
        .get::<RequestId>()
        .and_then(|id| id.header_value().to_str().ok())
        .unwrap_or("-");
    tracing::info_span!("request", method = %request.method(), uri = %request.uri(), request_id = %id)
}

fn cors_layer(origins: &[CorsOrigin]) -> Option<CorsLayer> {
    if origins.is_empty() {
        return None;
    }
    let allow = if origins.contains(&CorsOrigin::Any) {
        AllowOrigin::from(Any)
    } else {
        AllowOrigin::list(origins.iter().filter_map(|o| match o {
            CorsOrigin::Exact(origin) => Some(origin.clone()),
            CorsOrigin::Any => None,
        }))
    };
    Some(
        CorsLayer::new()
            .allow_origin(allow)
            .allow_methods([Method::GET, Method::POST])
            .allow_headers([
                axum::http::header::CONTENT_TYPE,
                axum::http::header::AUTHORIZATION,
                REQUEST_ID,
            ])
            .expose_headers([
                REQUEST_ID,
                axum::http::header::RETRY_AFTER,
                axum::http::header::WWW_AUTHENTICATE,
            ])
            .max_age(std::time::Duration::from_secs(600)),
    )
}

async fn record_request(State(state): State<AppState>, request: Request, next: Next) -> Response {
    let route = request
        .extensions()
        .get::<MatchedPath>()
        .map(|p| p.as_str())
        .or_else(|| super::asset_dirs::asset_route(request.uri().path()))
        .unwrap_or("unmatched")
        .to_string();
    let method = request.method().to_string();
    let response = next.run(request).await;
    let labels = RequestLabels {
        route,
        method,
        status: response.status().as_u16(),
    };
    state.metrics.requests.get_or_create(&labels).inc();
    response
}

async fn not_found(request: Request) -> Problem {
    Problem(ApiError::new(
        ErrorKind::NotFound,
        format!("path: no route for {}", request.uri().path()),
    ))
}

async fn method_not_allowed(request: Request) -> Problem {
    Problem(ApiError::new(
        ErrorKind::MethodNotAllowed,
        format!(
            "method: {} is not allowed on {}",
            request.method(),
            request.uri().path()
        ),
    ))
}

/// The access middleware ([`access`]): refuses the request, or passes it on untouched.
async fn access_guard(State(state): State<AppState>, request: Request, next: Next) -> Response {
    let path = request.uri().path();
    let route = request
        .extensions()
        .get::<MatchedPath>()
        .map_or(path, |p| p.as_str());
    let class = access::route_class(request.method(), path, route);
    let peer = request
        .extensions()
        .get::<ConnectInfo<SocketAddr>>()
        .map(|info| info.0);
    match state.access.check(class, request.headers(), peer) {
        None => next.run(request).await,
        Some(refusal) => {
            state.metrics.record_access_refusal(refusal.reason());
            refusal.response()
        }
    }
}
