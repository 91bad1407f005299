//! Who may do what, as data: the bearer-token table with its scopes and the per-client
//! request buckets. Free of HTTP, so the configuration can parse and validate them at start;
//! `http::access` is the middleware that applies them to requests.

pub mod rate_limit;
pub mod tokens;
