//! [`Problem`]: the one error type of the HTTP handlers, an [`ApiError`] rendered as an
//! `application/problem+json` response, with `Retry-After` when the service is saturated.

use crate::api::{ApiError, ErrorKind};
use axum::http::{HeaderValue, StatusCode, header};
use axum::response::{IntoResponse, Response};

/// Seconds a saturated client is asked to wait.
pub const RETRY_AFTER_SECONDS: u32 = 1;

/// A refused request as the service answers it.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem(pub ApiError);

impl From<ApiError> for Problem {
    fn from(error: ApiError) -> Self {
        Problem(error)
    }
}

impl IntoResponse for Problem {
    fn into_response(self) -> Response {
        let Problem(error) = self;
        let status =
            StatusCode::from_u16(error.kind.status()).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
        let body = serde_json::to_vec(&error.problem()).expect("problem documents serialize");
        let mut response = (status, body).into_response();
        let headers = response.headers_mut();
        headers.insert(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/problem+json"),
        );
        if matches!(error.kind, ErrorKind::Overloaded | ErrorKind::ShuttingDown) {
            headers.insert(header::RETRY_AFTER, HeaderValue::from(RETRY_AFTER_SECONDS));
        }
        response
    }
}
