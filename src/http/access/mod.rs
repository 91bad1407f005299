//! Who may do what: bearer tokens with scopes and per-client rate limits, checked by one
//! middleware before any handler reads the request's body.
//!
//! # Behaviour
//!
//! Each request falls in one class ([`RouteClass`]): the dashboard's page and files (open),
//! the probes `/healthz`, `/readyz`, `/metrics` (open, or scope `probes` with
//! `--protect-probes`), and the API: `POST` anywhere needs `plan`, any other method
//! `read` (the maps, the robot, the course pairs, `/openapi.json`, and unknown paths, so a
//! 404 tells a caller without a token nothing).
//!
//! With no token configured the `Authorization` header is not read and every request is let
//! through. With tokens, an API request without an accepted token gets 401 with
//! `WWW-Authenticate: Bearer`: a missing header, a malformed one and an unknown token are
//! answered alike but for the header's `error="invalid_token"` when one was sent, so the
//! answer never says whether a token exists. An accepted token without the route's scope
//! gets 403 naming the scope. Tokens are never logged: this module logs nothing, the
//! request span holds the method and URI only, and the table keeps digests.
//!
//! With `--rate-limit`, API requests take one request from their client's bucket first:
//! the bucket of their accepted token, or else of their peer's IP address (so floods of bad
//! tokens are limited too). Past the bucket: 429 with `Retry-After`. Dashboard files and
//! probes are never limited (a page load fetches dozens of files; an orchestrator's probe
//! refused would take the service out of rotation). Every refusal is counted in
//! `panda_planner_access_refusals_total{reason}`.
//!
//! # Cost
//!
//! Nothing when both are off; otherwise one token lookup (see [`crate::access::tokens`]) and one
//! bucket check (see [`crate::access::rate_limit`]) per API request.

pub mod openapi;

use super::error::Problem;
use crate::api::{ApiError, ErrorKind};
use crate::config::access::AccessConfig;

use axum::http::{HeaderMap, HeaderValue, Method, header};

use crate::access::rate_limit::{ClientBuckets, ClientKey, retry_after_seconds};
use crate::access::tokens::{Scope, Scopes, TokenId, TokenTable, is_b64token};
use axum::response::{IntoResponse, Response};
use std::net::SocketAddr;

/// The realm named in `WWW-Authenticate`.
pub const REALM: &str = "panda-planner";

/// The access policy of a running service.
#[derive(Debug)]
pub struct AccessControl {
    tokens: TokenTable,
    protect_probes: bool,
    buckets: Option<ClientBuckets>,
}

impl AccessControl {
    pub fn new(config: &AccessConfig) -> Self {
        AccessControl {
            tokens: config.tokens(),
            protect_probes: config.protect_probes,
            buckets: config.rate_limit.map(ClientBuckets::new),
        }
    }

    /// Whether API requests need a token.
    pub fn requires_tokens(&self) -> bool {
        !self.tokens.is_empty()
    }
}

/// Logs the access policy at start, and warns when the service listens beyond loopback
/// without tokens: anyone who reaches the address could then plan and read everything.
pub fn warn_if_open(addr: SocketAddr, access: &AccessControl) {
    if access.requires_tokens() {
        tracing::info!(
            tokens = access.tokens.len(),
            protect_probes = access.protect_probes,
            "API requests need a bearer token"
        );
    } else if !addr.ip().is_loopback() {
        tracing::warn!(
            %addr,
            "listening beyond loopback without bearer tokens: anyone who reaches {addr} can plan and read; set --tokens-file or PANDA_PLANNER_TOKENS"
        );
    }
}

/// What kind of resource a request is for, which decides what it needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RouteClass {
    /// `/` and `/assets/...`: static files holding nothing secret.
    Dashboard,
    /// `/healthz`, `/readyz`, `/metrics`.
    Probe,
    /// Everything else, with the scope it needs.
    Api(Scope),
}

/// The class of a request for `path`, whose matched route is `route` (its path when none
/// matched; nested asset services match none).
pub fn route_class(method: &Method, path: &str, route: &str) -> RouteClass {
    match route {
        _ if super::asset_dirs::asset_route(path).is_some() => RouteClass::Dashboard,
        "/" if method == Method::GET || method == Method::HEAD => RouteClass::Dashboard,
        "/healthz" | "/readyz" | "/metrics" => RouteClass::Probe,
        _ if method == Method::POST => RouteClass::Api(Scope::Plan),
        _ => RouteClass::Api(Scope::Read),
    }
}

/// What the `Authorization` header holds.
enum Presented<'a> {
    Nothing,
    /// Sent, but not one `Bearer <b64token>` header.
    Malformed,
    Token(&'a str),
}

fn presented(headers: &HeaderMap) -> Presented<'_> {
    let mut values = headers.get_all(header::AUTHORIZATION).iter();
    let (Some(value), None) = (values.next(), values.next()) else {
        return if headers.contains_key(header::AUTHORIZATION) {
            Presented::Malformed
        } else {
            Presented::Nothing
        };
    };
    let Ok(text) = value.to_str() else {
        return Presented::Malformed;
    };
    let Some((scheme, token)) = text.trim().split_once(' ') else {
        return Presented::Malformed;
    };
    let token = token.trim_start_matches(' ');
    if !scheme.eq_ignore_ascii_case("bearer") || !is_b64token(token) {
        return Presented::Malformed;
    }
    Presented::Token(token)
}

/// Who sent a request, as far as the token table tells.
enum Caller {
    Known(TokenId, Scopes),
    /// No accepted token; `sent` when an `Authorization` header was there.
    Anonymous {
        sent: bool,
    },
}

fn caller(table: &TokenTable, headers: &HeaderMap) -> Caller {
    match presented(headers) {
        Presented::Nothing => Caller::Anonymous { sent: false },
        Presented::Malformed => Caller::Anonymous { sent: true },
        Presented::Token(token) => match table.find(token) {
            Some((id, scopes)) => Caller::Known(id, scopes),
            None => Caller::Anonymous { sent: true },
        },
    }
}

/// Why a request was refused, as the metrics label it.
#[derive(Debug, Clone, Copy)]
pub enum Refusal {
    MissingToken,
    InvalidToken,
    InsufficientScope(Scope),
    RateLimited(ClientKey, std::time::Duration),
}

impl Refusal {
    pub fn reason(self) -> &'static str {
        match self {
            Refusal::MissingToken => "missing_token",
            Refusal::InvalidToken => "invalid_token",
            Refusal::InsufficientScope(_) => "insufficient_scope",
            Refusal::RateLimited(key, _) => match key.kind() {
                "token" => "rate_limited_token",
                _ => "rate_limited_address",
            },
        }
    }

    pub fn response(self) -> Response {
        let (kind, detail, challenge) = match self {
            Refusal::MissingToken => (
                ErrorKind::Unauthorized,
                "authorization: this service needs `Authorization: Bearer <token>`".to_string(),
                format!("Bearer realm=\"{REALM}\""),
            ),
            Refusal::InvalidToken => (
                ErrorKind::Unauthorized,
                "authorization: expected `Bearer <token>` with a token this service accepts"
                    .to_string(),
                format!("Bearer realm=\"{REALM}\", error=\"invalid_token\""),
            ),
            Refusal::InsufficientScope(scope) => (
                ErrorKind::Forbidden,
                format!(
                    "authorization: this token lacks the `{}` scope this request needs",
                    scope.as_str()
                ),
                format!(
                    "Bearer realm=\"{REALM}\", error=\"insufficient_scope\", scope=\"{}\"",
                    scope.as_str()
                ),
            ),
            Refusal::RateLimited(_, wait) => {
                let seconds = retry_after_seconds(wait);
                let mut response = Problem(ApiError::new(
                    ErrorKind::RateLimited,
                    format!(
                        "rate limit: this client has made more requests than PANDA_PLANNER_RATE_LIMIT allows; retry in {seconds} s"
                    ),
                ))
                .into_response();
                response
                    .headers_mut()
                    .insert(header::RETRY_AFTER, HeaderValue::from(seconds));
                return response;
            }
        };
        let mut response = Problem(ApiError::new(kind, detail)).into_response();
        let challenge = HeaderValue::from_str(&challenge).expect("challenges are ASCII");
        response
            .headers_mut()
            .insert(header::WWW_AUTHENTICATE, challenge);
        response
    }
}

impl AccessControl {
    /// The refusal of a request, if it is refused.
    pub fn check(
        &self,
        class: RouteClass,
        headers: &HeaderMap,
        peer: Option<SocketAddr>,
    ) -> Option<Refusal> {
        let need = match class {
            RouteClass::Dashboard => return None,
            RouteClass::Probe if !self.protect_probes => return None,
            RouteClass::Probe => Scope::Probes,
            RouteClass::Api(scope) => scope,
        };
        let caller = if self.tokens.is_empty() {
            Caller::Anonymous { sent: false }
        } else {
            caller(&self.tokens, headers)
        };
        if let (Some(buckets), RouteClass::Api(_)) = (&self.buckets, class) {
            let key = match (&caller, peer) {
                (Caller::Known(id, _), _) => ClientKey::Token(*id),
                (Caller::Anonymous { .. }, Some(addr)) => ClientKey::Address(addr.ip()),
                (Caller::Anonymous { .. }, None) => ClientKey::Unknown,
            };
            if let Err(wait) = buckets.check(key) {
                return Some(Refusal::RateLimited(key, wait));
            }
        }
        if self.tokens.is_empty() {
            return None;
        }
        match caller {
            Caller::Known(_, scopes) if scopes.contains(need) => None,
            Caller::Known(..) => Some(Refusal::InsufficientScope(need)),
            Caller::Anonymous { sent: false } => Some(Refusal::MissingToken),
            Caller::Anonymous { sent: true } => Some(Refusal::InvalidToken),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn routes_fall_in_their_classes() {
        let get = Method::GET;
        assert_eq!(route_class(&get, "/", "/"), RouteClass::Dashboard);
        assert_eq!(
            route_class(&get, "/assets/app/main.js", "/assets/app/main.js"),
            RouteClass::Dashboard
        );
        assert_eq!(route_class(&get, "/metrics", "/metrics"), RouteClass::Probe);
        assert_eq!(
            route_class(&Method::POST, "/v1/plan", "/v1/plan"),
            RouteClass::Api(Scope::Plan)
        );
        assert_eq!(
            route_class(&Method::POST, "/", "/"),
            RouteClass::Api(Scope::Plan)
        );
        assert_eq!(
            route_class(&get, "/v1/maps/{name}", "/v1/maps/{name}"),
            RouteClass::Api(Scope::Read)
        );
        assert_eq!(
            route_class(&get, "/openapi.json", "/openapi.json"),
            RouteClass::Api(Scope::Read)
        );
        assert_eq!(
            route_class(&get, "/assets/nothing", "/assets/nothing"),
            RouteClass::Api(Scope::Read)
        );
        assert_eq!(
            route_class(&get, "/no/such/path", "/no/such/path"),
            RouteClass::Api(Scope::Read)
        );
    }

    #[test]
    fn only_one_bearer_header_with_a_b64token_is_a_token() {
        let headers = |values: &[&str]| {
            let mut map = HeaderMap::new();
            for v in values {
                map.append(header::AUTHORIZATION, HeaderValue::from_str(v).unwrap());
            }
            map
        };
        let token = |values: &[&str]| match presented(&headers(values)) {
            Presented::Token(t) => Some(t.to_string()),
            Presented::Nothing | Presented::Malformed => None,
        };
        assert_eq!(
            token(&["Bearer abc.DEF-123=="]).as_deref(),
            Some("abc.DEF-123==")
        );
        assert_eq!(token(&["bearer   abc"]).as_deref(), Some("abc"));
        for bad in [
            &["Basic YWxhZGRpbjpvcGVu"][..],
            &["Bearer"],
            &["Bearer "],
            &["Bearer a b"],
            &["Bearer a=b"],
            &["Bearer abc", "Bearer abc"],
        ] {
            assert!(
                matches!(presented(&headers(bad)), Presented::Malformed),
                "{bad:?}"
            );
        }
        assert!(matches!(presented(&HeaderMap::new()), Presented::Nothing));
    }
}
