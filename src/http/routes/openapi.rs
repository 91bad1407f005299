//! `GET /openapi.json` and the one function that builds the contract: the OpenAPI 3.1
//! document derived from the wire types of `panda-planner-api` and the `#[utoipa::path]`
//! declarations beside each handler. `openapi/openapi.json` is this document, checked in
//! (`panda-planner openapi > openapi/openapi.json` writes it; a test fails when they differ).

use super::{course_pairs, dashboard, experiments, health, maps, metrics, plan, robot};
use crate::api::experiment::{
    CellReport, ExperimentEnd, ExperimentStart, ProgressReport, SettingSummary,
};
use axum::http::header;
use axum::response::IntoResponse;
use std::sync::LazyLock;
use utoipa::OpenApi;
use utoipa::openapi::{Info, Server};

/// The command that regenerates the checked-in document, for the drift test to name.
pub const REGENERATE: &str = "cargo run -q --bin panda-planner -- openapi > openapi/openapi.json";

#[derive(OpenApi)]
#[openapi(
    paths(
        dashboard::index,
        dashboard::asset_routes,
        plan::plan,
        experiments::run,
        maps::list,
        maps::get,
        robot::get,
        course_pairs::list,
        health::healthz,
        health::readyz,
        metrics::get,
        get,
    ),
    components(schemas(
        ExperimentStart,
        CellReport,
        ProgressReport,
        SettingSummary,
        ExperimentEnd,
    ))
)]
struct Contract;

/// The contract as a document.
pub fn document() -> utoipa::openapi::OpenApi {
    let mut doc = Contract::openapi();
    doc.info = Info::builder()
        .title("panda-planner")
        .version(env!("CARGO_PKG_VERSION"))
        .description(Some(
            "Motion planning for the Franka Emika Panda with the artificial potential field \
             method of the MEAM 520 Lab 4 report. Every response carries `x-request-id`. \
             Errors are RFC 9457 `application/problem+json` documents whose `detail` names \
             the field and the rule broken.",
        ))
        .build();
    doc.servers = Some(vec![Server::new("http://127.0.0.1:8080")]);
    crate::http::access::openapi::describe(&mut doc);
    doc
}

/// The contract as `openapi/openapi.json` holds it: pretty JSON and a final newline.
pub fn document_json() -> String {
    let mut json = document()
        .to_pretty_json()
        .expect("the OpenAPI document serializes");
    json.push('\n');
    json
}

static DOCUMENT: LazyLock<String> = LazyLock::new(document_json);

/// This document
#[utoipa::path(
    get,
    path = "/openapi.json",
    operation_id = "openapi",
    tag = "openapi",
    responses((status = 200, description = "The OpenAPI 3.1 description of the service.",
        body = Object, content_type = "application/json"))
)]
pub async fn get() -> impl IntoResponse {
    (
        [(header::CONTENT_TYPE, "application/json")],
        DOCUMENT.as_str(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The checked-in contract is what the code generates: a doc comment, a constraint or a
    /// route changed without regenerating the file fails here.
    #[test]
    fn the_checked_in_document_is_the_generated_one() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/openapi.json");
        let checked_in = std::fs::read_to_string(path).expect("openapi/openapi.json is readable");
        let generated = document_json();
        if checked_in != generated {
            let (line, (old, new)) = checked_in
                .lines()
                .chain(std::iter::repeat(""))
                .zip(generated.lines().chain(std::iter::repeat("")))
                .enumerate()
                .find(|(_, (old, new))| old != new)
                .expect("documents that differ differ in a line");
            panic!(
                "openapi/openapi.json is not the document the code generates; regenerate it \
                 with `{REGENERATE}`.\nFirst difference at line {}:\n  checked in: {old}\n  generated:  {new}",
                line + 1
            );
        }
    }

    /// utoipa renders a described `inline` field of a non-object type as `allOf: [X,
    /// {"type": "object", "description": …}]`, which no value satisfies; such fields must be
    /// `$ref`s instead. Any `allOf` whose members declare different types is refused here.
    #[test]
    fn no_all_of_mixes_types() {
        fn walk(node: &serde_json::Value, at: &str) {
            match node {
                serde_json::Value::Object(map) => {
                    if let Some(serde_json::Value::Array(items)) = map.get("allOf") {
                        let types: std::collections::BTreeSet<String> = items
                            .iter()
                            .filter_map(|item| item.get("type"))
                            .map(|t| t.to_string())
                            .collect();
                        assert!(types.len() <= 1, "{at}: allOf of types {types:?}");
                    }
                    for (key, value) in map {
                        walk(value, &format!("{at}/{key}"));
                    }
                }
                serde_json::Value::Array(items) => {
                    for (i, value) in items.iter().enumerate() {
                        walk(value, &format!("{at}[{i}]"));
                    }
                }
                _ => {}
            }
        }
        let document: serde_json::Value = serde_json::from_str(&document_json()).unwrap();
        walk(&document, "");
    }
}
