//! The one error type of the wire contract, rendered as an RFC 9457 problem document.
//!
//! Every refusal carries a kind (which fixes the HTTP status and the problem `type`) and a
//! `detail` that names the field and the rule broken.

use serde::Serialize;
use utoipa::ToSchema;

/// What kind of problem a request has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorKind {
    /// The body is not JSON, or not the JSON shape of the request (wrong types, unknown or
    /// missing fields).
    MalformedBody,
    /// The body has the right shape but a value breaks a rule (limits, collisions, ranges).
    InvalidValue,
    /// A named resource (a map) does not exist.
    NotFound,
    /// The route exists but not for this method.
    MethodNotAllowed,
    /// The body is larger than the configured limit.
    PayloadTooLarge,
    /// The service requires a bearer token and the request has none it accepts (missing,
    /// malformed or unknown: the answer does not say which of the last two).
    Unauthorized,
    /// The bearer token is accepted but lacks the scope the route needs.
    Forbidden,
    /// The client has used up its rate limit.
    RateLimited,
    /// The body is not `application/json`.
    UnsupportedMediaType,
    /// The body did not arrive in full within the server's bound.
    RequestTimeout,
    /// Every worker is busy and the admission queue is full.
    Overloaded,
    /// The service is shutting down and takes no new plans.
    ShuttingDown,
    /// A plan failed inside the service (a bug); the worker survives it.
    Internal,
}

impl ErrorKind {
    pub fn status(self) -> u16 {
        match self {
            ErrorKind::MalformedBody => 400,
            ErrorKind::InvalidValue => 422,
            ErrorKind::NotFound => 404,
            ErrorKind::MethodNotAllowed => 405,
            ErrorKind::PayloadTooLarge => 413,
            ErrorKind::Unauthorized => 401,
            ErrorKind::Forbidden => 403,
            ErrorKind::RateLimited => 429,
            ErrorKind::UnsupportedMediaType => 415,
            ErrorKind::RequestTimeout => 408,
            ErrorKind::Overloaded | ErrorKind::ShuttingDown => 503,
            ErrorKind::Internal => 500,
        }
    }

    /// The problem type, a URI reference relative to the service.
    pub fn type_uri(self) -> &'static str {
        match self {
            ErrorKind::MalformedBody => "/problems/malformed-body",
            ErrorKind::InvalidValue => "/problems/invalid-value",
            ErrorKind::NotFound => "/problems/not-found",
            ErrorKind::MethodNotAllowed => "/problems/method-not-allowed",
            ErrorKind::PayloadTooLarge => "/problems/payload-too-large",
            ErrorKind::Unauthorized => "/problems/unauthorized",
            ErrorKind::Forbidden => "/problems/forbidden",
            ErrorKind::RateLimited => "/problems/rate-limited",
            ErrorKind::UnsupportedMediaType => "/problems/unsupported-media-type",
            ErrorKind::RequestTimeout => "/problems/request-timeout",
            ErrorKind::Overloaded => "/problems/overloaded",
            ErrorKind::ShuttingDown => "/problems/shutting-down",
            ErrorKind::Internal => "/problems/internal",
        }
    }

    pub fn title(self) -> &'static str {
        match self {
            ErrorKind::MalformedBody => "Malformed request body",
            ErrorKind::InvalidValue => "Invalid request value",
            ErrorKind::NotFound => "Not found",
            ErrorKind::MethodNotAllowed => "Method not allowed",
            ErrorKind::PayloadTooLarge => "Request body too large",
            ErrorKind::Unauthorized => "Authentication required",
            ErrorKind::Forbidden => "Insufficient scope",
            ErrorKind::RateLimited => "Too many requests",
            ErrorKind::UnsupportedMediaType => "Unsupported media type",
            ErrorKind::RequestTimeout => "Request body too slow",
            ErrorKind::Overloaded => "Service overloaded",
            ErrorKind::ShuttingDown => "Service shutting down",
            ErrorKind::Internal => "Internal error",
        }
    }
}

/// A refused request.
#[derive(Debug, Clone, PartialEq)]
pub struct ApiError {
    pub kind: ErrorKind,
    /// Names the field and the rule, e.g. `goal: expected 7 joint values, got 8`.
    pub detail: String,
}

impl ApiError {
    pub fn new(kind: ErrorKind, detail: impl Into<String>) -> Self {
        ApiError {
            kind,
            detail: detail.into(),
        }
    }

    pub fn invalid(detail: impl Into<String>) -> Self {
        ApiError::new(ErrorKind::InvalidValue, detail)
    }

    /// The RFC 9457 body.
    pub fn problem(&self) -> Problem {
        Problem {
            problem_type: self.kind.type_uri(),
            title: self.kind.title(),
            status: self.kind.status(),
            detail: self.detail.clone(),
        }
    }
}

impl std::fmt::Display for ApiError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} ({}): {}",
            self.kind.title(),
            self.kind.status(),
            self.detail
        )
    }
}

impl std::error::Error for ApiError {}

/// RFC 9457 problem details: an `application/problem+json` document.
#[derive(Debug, Clone, Serialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Problem {
    /// A URI reference naming the kind of problem, e.g. `/problems/invalid-value`.
    #[serde(rename = "type")]
    pub problem_type: &'static str,
    pub title: &'static str,
    pub status: u16,
    /// Names the field and the rule, e.g. `goal: expected 7 joint values, got 8`.
    pub detail: String,
}
