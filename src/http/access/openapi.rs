//! The access policy as the OpenAPI document states it: the `bearer` security scheme, each
//! operation's scope, and its 401, 403 and 429 answers.
//!
//! # Behaviour
//!
//! Derived from [`route_class`], the function the middleware decides by, so the document
//! cannot drift from what is enforced. Tokens and rate limits are off by default, so every
//! requirement lists the empty alternative `{}` beside `bearer`: a client may send no token
//! to a service that asks none.

use super::{RouteClass, route_class};
use crate::access::tokens::Scope;
use axum::http::Method;
use utoipa::openapi::content::Content;
use utoipa::openapi::header::Header;
use utoipa::openapi::response::{Response, ResponseBuilder};
use utoipa::openapi::schema::{Components, Object, Type};
use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityRequirement, SecurityScheme};
use utoipa::openapi::{OpenApi, Ref, RefOr};

/// The security scheme's name in the document.
pub const SCHEME: &str = "bearer";

const UNAUTHORIZED: &str = "Unauthorized";
const FORBIDDEN: &str = "Forbidden";
const RATE_LIMITED: &str = "RateLimited";

fn problem_response(description: &str, header: (&str, Header)) -> Response {
    ResponseBuilder::new()
        .description(description)
        .content(
            "application/problem+json",
            Content::new(Some(Ref::from_schema_name("Problem"))),
        )
        .header(header.0, header.1)
        .build()
}

fn header(kind: Type, description: &str) -> Header {
    let mut header = Header::new(Object::with_type(kind));
    header.description = Some(description.to_string());
    header
}

/// Adds the scheme, the shared refusals and each operation's requirement to `doc`.
pub fn describe(doc: &mut OpenApi) {
    let components = doc.components.get_or_insert_with(Components::new);
    components.add_security_scheme(
        SCHEME,
        SecurityScheme::Http(
            HttpBuilder::new()
                .scheme(HttpAuthScheme::Bearer)
                .description(Some(
                    "A token of `--tokens-file` or `PANDA_PLANNER_TOKENS`, when the service has \
                     any; its scopes (`plan`, `read`, `probes`) decide what it may do.",
                ))
                .build(),
        ),
    );
    let challenge = || {
        header(
            Type::String,
            "`Bearer realm=\"panda-planner\"`, with `error` and `scope` as RFC 6750 describes.",
        )
    };
    for (name, response) in [
        (
            UNAUTHORIZED,
            problem_response(
                "The service needs a bearer token and none it accepts was sent (missing, malformed or unknown: the answer does not say which).",
                ("WWW-Authenticate", challenge()),
            ),
        ),
        (
            FORBIDDEN,
            problem_response(
                "The bearer token is accepted but lacks the scope this operation needs.",
                ("WWW-Authenticate", challenge()),
            ),
        ),
        (
            RATE_LIMITED,
            problem_response(
                "This client (its token, or else its address) has used up its `--rate-limit`.",
                (
                    "Retry-After",
                    header(
                        Type::Integer,
                        "Seconds until the client's bucket admits a request.",
                    ),
                ),
            ),
        ),
    ] {
        components
            .responses
            .insert(name.to_string(), RefOr::T(response));
    }

    for (path, item) in doc.paths.paths.iter_mut() {
        // The document's `/assets/{path}` stands for the asset directories, all open.
        if path.starts_with("/assets/") {
            continue;
        }
        for (method, operation) in [
            (Method::GET, item.get.as_mut()),
            (Method::POST, item.post.as_mut()),
            (Method::PUT, item.put.as_mut()),
            (Method::DELETE, item.delete.as_mut()),
        ] {
            let Some(operation) = operation else { continue };
            let (scope, refusals): (Scope, &[&str]) = match route_class(&method, path, path) {
                RouteClass::Dashboard => continue,
                RouteClass::Probe => (Scope::Probes, &[UNAUTHORIZED, FORBIDDEN]),
                RouteClass::Api(scope) => (scope, &[UNAUTHORIZED, FORBIDDEN, RATE_LIMITED]),
            };
            operation.security = Some(vec![
                SecurityRequirement::default(),
                SecurityRequirement::new(SCHEME, [scope.as_str()]),
            ]);
            for (status, name) in
                ["401", "403", "429"]
                    .into_iter()
                    .zip([UNAUTHORIZED, FORBIDDEN, RATE_LIMITED])
            {
                if refusals.contains(&name) {
                    operation.responses.responses.insert(
                        status.to_string(),
                        RefOr::Ref(Ref::from_response_name(name)),
                    );
                }
            }
        }
    }
}
