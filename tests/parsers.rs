//! Parsers under attack: property-based tests (proptest, stable Rust) of everything that reads
//! outside input: the course map text parser, the plan request's JSON conversion (random
//! documents, and valid ones with one part mutated, objects and MoveIt collision objects
//! included), and every request header the service reads. None may panic or hang, and every
//! refusal names the field it is about.
//!
//! Each property runs proptest's default 256 cases, the header ones (which go through the
//! whole router) a quarter of that; `PROPTEST_CASES=N` runs N, and N/4 (docs/src/testing.md).

use axum::body::Body;
use axum::http::{HeaderName, HeaderValue, Request, header};
use panda_planner::api::{ApiError, RequestLimits, parse_plan_request, plan_job};
use panda_planner::config::ServeConfig;
use panda_planner::core::scene::parse_map_file;
use panda_planner::http::{AppState, router};
use proptest::prelude::*;
use serde_json::{Map, Value, json};
use std::sync::LazyLock;
use tower::ServiceExt;

// ---------------------------------------------------------------------------------------
// The course map text.

/// Words a map line is made of: the format's own, numbers of every kind, and junk.
fn map_word() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("block".to_string()),
        Just("boundary".to_string()),
        Just("#".to_string()),
        Just("nan".to_string()),
        Just("inf".to_string()),
        Just("-0".to_string()),
        Just("1e309".to_string()),
        any::<f64>().prop_map(|x| x.to_string()),
        (-2.0..2.0f64).prop_map(|x| format!("{x:.3}")),
        "[a-z#]{1,6}",
        "\\PC{1,4}",
    ]
}

/// Lines like a map file's, broken in every way: words joined by spaces, tabs or nothing.
fn map_text() -> impl Strategy<Value = String> {
    let line = prop::collection::vec(map_word(), 0..9).prop_flat_map(|words| {
        prop_oneof![Just(" "), Just("\t"), Just("  ")].prop_map(move |gap| words.join(gap))
    });
    // Blocks of six numbers in any order: some boxes, some with a min above its max.
    let block = prop::collection::vec(-2.0..2.0f64, 6).prop_map(|v| {
        let words: Vec<String> = v.iter().map(f64::to_string).collect();
        format!("block {}", words.join(" "))
    });
    let line = prop_oneof![3 => line, 1 => block];
    prop::collection::vec(line, 0..12).prop_map(|lines| lines.join("\n"))
}

/// A map error's line number: `line N: ...`.
fn error_line(message: &str) -> usize {
    let rest = message
        .strip_prefix("line ")
        .unwrap_or_else(|| panic!("the error does not start with its line: {message}"));
    rest.split(':').next().unwrap().parse().unwrap()
}

proptest! {
    #[test]
    fn any_text_is_a_scene_or_an_error_naming_a_line_that_has_content(text in prop_oneof![map_text(), "\\PC{0,200}"]) {
        match parse_map_file(&text) {
            Ok(scene) => prop_assert!(scene.boxes().count() <= text.lines().count()),
            Err(error) => {
                let message = error.to_string();
                let line = error_line(&message);
                let named = text.lines().nth(line - 1);
                prop_assert!(named.is_some(), "{message} names no line of {text:?}");
                let first = named.unwrap().split_whitespace().next();
                prop_assert!(
                    first.is_some_and(|w| !w.starts_with('#') && w != "boundary"),
                    "{message} names a line the parser skips: {:?}", named
                );
            }
        }
    }

    #[test]
    fn well_formed_blocks_all_parse(boxes in prop::collection::vec(
        prop::array::uniform3((-1.0..1.0f64, 0.0..0.5f64)), 0..20)
    ) {
        let text: String = boxes
            .iter()
            .map(|axes| {
                let (min, max): (Vec<f64>, Vec<f64>) =
                    axes.iter().map(|(lo, extent)| (*lo, lo + extent)).unzip();
                format!("block {} {} {} {} {} {}\n", min[0], min[1], min[2], max[0], max[1], max[2])
            })
            .collect();
        let scene = parse_map_file(&format!("# generated\nboundary -2 -2 0 2 2 2\n{text}"));
        prop_assert_eq!(scene.map(|s| s.boxes().count()), Ok(boxes.len()));
    }
}

// ---------------------------------------------------------------------------------------
// The plan request's JSON.

/// Any JSON value, nested a few levels.
fn json_value() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        any::<u64>().prop_map(Value::from),
        any::<f64>()
            .prop_map(|x| serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number)),
        (-3.0..3.0f64).prop_map(Value::from),
        "\\PC{0,12}".prop_map(Value::from),
        prop_oneof![
            Just("box"),
            Just("cylinder"),
            Just("sphere"),
            Just("BOX"),
            Just("map1"),
            Just("fr3"),
            Just("apf")
        ]
        .prop_map(Value::from),
    ];
    leaf.prop_recursive(4, 48, 8, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..9).prop_map(Value::Array),
            prop::collection::btree_map("[a-z_]{1,10}", inner, 0..6)
                .prop_map(|m| Value::Object(m.into_iter().collect::<Map<_, _>>())),
        ]
    })
}

/// Valid requests with every kind of map.
fn valid_requests() -> Vec<Value> {
    let start = [-1.2, 0.4, 0.7, -1.5, -0.2, 1.8, 0.707];
    let goal = [1.2, 0.4, -0.7, -1.5, 0.2, 1.8, 0.707];
    let pose = |x: f64, y: f64, z: f64| {
        json!({
            "position": {"x": x, "y": y, "z": z}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}
        })
    };
    [
        json!("map3"),
        json!({"boxes": [[0.2, -0.1, 0.05, 0.6, 0.1, 0.45]]}),
        json!({"text": "# map3\nblock 0.2 -0.1 0.05 0.6 0.1 0.45\n"}),
        json!({"objects": [
            {"id": "block", "type": "box", "size": [0.3, 0.2, 0.3], "position": [0.42, 0.0, 0.2],
             "orientation": [0.0, 0.0, 0.2588190451025208, 0.9659258262890683]},
            {"id": "can", "type": "cylinder", "height": 0.2, "radius": 0.04, "position": [0.76, 0.0, 0.45]},
            {"type": "sphere", "radius": 0.05, "position": [-0.4, 0.0, 0.6]}
        ]}),
        json!({"collision_objects": [{
            "header": {"frame_id": "panda_link0"},
            "id": "cell",
            "pose": pose(0.5, 0.0, 0.25),
            "primitives": [
                {"type": 1, "dimensions": [0.3, 0.2, 0.3]},
                {"type": "CYLINDER", "dimensions": [0.2, 0.04]},
                {"type": 2, "dimensions": [0.05]}
            ],
            "primitive_poses": [pose(-0.08, 0.0, -0.05), pose(0.26, 0.0, 0.2), pose(-0.9, 0.0, 0.35)],
            "operation": 0
        }]}),
    ]
    .into_iter()
    .map(|map| json!({
        "map": map, "start": start, "goal": goal, "seed": 3, "timeout_ms": 500,
        "params": {"step_size": 0.02}, "planner": "apf", "robot": "panda"
    }))
    .collect()
}

/// Every place in `value` a mutation may hit: JSON pointers.
fn pointers(value: &Value, at: String, out: &mut Vec<String>) {
    out.push(at.clone());
    match value {
        Value::Object(map) => map
            .iter()
            .for_each(|(k, v)| pointers(v, format!("{at}/{k}"), out)),
        Value::Array(items) => items
            .iter()
            .enumerate()
            .for_each(|(i, v)| pointers(v, format!("{at}/{i}"), out)),
        _ => {}
    }
}

#[derive(Debug, Clone)]
enum Mutation {
    Replace(Value),
    Remove,
    AddKey(String, Value),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        3 => json_value().prop_map(Mutation::Replace),
        1 => Just(Mutation::Remove),
        1 => ("[a-z_]{1,8}", json_value()).prop_map(|(k, v)| Mutation::AddKey(k, v)),
    ]
}

/// Applies `mutation` at `pointer` (not the root).
fn mutate(document: &mut Value, pointer: &str, mutation: Mutation) {
    let (parent, key) = pointer.rsplit_once('/').unwrap();
    let target = document.pointer_mut(pointer).unwrap();
    match mutation {
        Mutation::Replace(value) => *target = value,
        Mutation::AddKey(k, v) => match target {
            Value::Object(map) => {
                map.insert(k, v);
            }
            other => *other = v,
        },
        Mutation::Remove => match document.pointer_mut(parent).unwrap() {
            Value::Object(map) => {
                map.remove(key);
            }
            Value::Array(items) => {
                items.remove(key.parse::<usize>().unwrap());
            }
            _ => unreachable!("a pointer's parent holds it"),
        },
    }
}

/// Parse and convert as `POST /v1/plan` does.
fn convert(body: &[u8]) -> Result<(), ApiError> {
    let request = parse_plan_request(body)?;
    plan_job(request, &RequestLimits::default()).map(|_| ())
}

proptest! {
    #[test]
    fn any_json_document_is_converted_or_refused_with_a_detail(document in json_value()) {
        let body = serde_json::to_vec(&document).unwrap();
        if let Err(error) = convert(&body) {
            prop_assert!(!error.detail.is_empty());
            prop_assert!(matches!(error.kind.status(), 400 | 422), "{error}");
        }
    }

    #[test]
    fn any_bytes_are_refused_with_a_detail(body in prop::collection::vec(any::<u8>(), 0..200)) {
        let error = convert(&body).expect_err("random bytes are no plan request");
        prop_assert!(!error.detail.is_empty());
    }

    /// One part of a valid request changed: an error names the top-level field the change
    /// is under (or the start or goal, which a changed scene, robot or floor may make
    /// invalid).
    #[test]
    fn a_mutated_request_is_refused_naming_the_field_it_broke(
        which in 0..5usize,
        pick in any::<prop::sample::Index>(),
        change in mutation(),
    ) {
        let mut document = valid_requests().swap_remove(which);
        let mut places = Vec::new();
        pointers(&document, String::new(), &mut places);
        places.retain(|p| !p.is_empty());
        let pointer = pick.get(&places).clone();
        mutate(&mut document, &pointer, change);
        let field = pointer.split('/').nth(1).unwrap().to_string();
        if let Err(error) = convert(&serde_json::to_vec(&document).unwrap()) {
            let detail = &error.detail;
            let names_it = detail.contains(&field)
                || detail.contains("start")
                || detail.contains("goal")
                // A removed required field, or an unknown one, is named by serde.
                || detail.contains("missing field")
                || detail.contains("unknown field");
            prop_assert!(names_it, "changed {pointer} of {document}: {detail}");
        }
    }
}

#[test]
fn every_valid_request_converts() {
    for document in valid_requests() {
        convert(&serde_json::to_vec(&document).unwrap())
            .unwrap_or_else(|e| panic!("{document}: {e}"));
    }
}

// ---------------------------------------------------------------------------------------
// The headers the service reads.

const TOKEN: &str = "parser-token-0123456789";

static RUNTIME: LazyLock<tokio::runtime::Runtime> = LazyLock::new(|| {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .unwrap()
});

/// The application, with tokens and CORS on so that every header reader is in the path.
static APP: LazyLock<axum::Router> = LazyLock::new(|| {
    let mut config = ServeConfig::for_tests();
    config.access = config
        .access
        .with_tokens_text(&format!("{TOKEN} plan,read"))
        .unwrap();
    config.cors_origins = "https://lab.example".parse().unwrap();
    let _runtime = RUNTIME.enter();
    router(AppState::new(&config))
});

/// Header values as a client may send them: visible ASCII, spaces, tabs and obs-text bytes.
fn header_value() -> impl Strategy<Value = HeaderValue> {
    let byte = prop_oneof![8 => 0x20u8..0x7f, 1 => Just(b'\t'), 1 => 0x80u8..=0xff];
    let near = prop_oneof![
        Just("application/json".to_string()),
        Just(format!("Bearer {TOKEN}")),
        Just("br, gzip;q=0.5, *;q=0".to_string()),
        Just("\"etag\", W/\"x\"".to_string()),
        "[a-zA-Z/+;=, \"*.-]{0,40}",
    ];
    prop_oneof![
        prop::collection::vec(byte, 0..60).prop_map(|b| HeaderValue::from_bytes(&b).unwrap()),
        near.prop_map(|s| HeaderValue::from_str(&s).unwrap()),
    ]
}

/// Sends a request with `name: value` (and an accepted token unless `name` is the
/// authorization header): its status, headers and body.
fn send(
    method: &str,
    path: &str,
    name: HeaderName,
    value: HeaderValue,
    body: Vec<u8>,
) -> (u16, axum::http::HeaderMap, Value) {
    let mut request = Request::builder().method(method).uri(path);
    if name != header::AUTHORIZATION {
        request = request.header(header::AUTHORIZATION, format!("Bearer {TOKEN}"));
    }
    if name != header::CONTENT_TYPE {
        request = request.header(header::CONTENT_TYPE, "application/json");
    }
    let request = request.header(name, value).body(Body::from(body)).unwrap();
    RUNTIME.block_on(async {
        let response = tokio::time::timeout(
            std::time::Duration::from_secs(10),
            APP.clone().oneshot(request),
        )
        .await
        .expect("answered within 10 s")
        .unwrap();
        let status = response.status().as_u16();
        let headers = response.headers().clone();
        let bytes = axum::body::to_bytes(response.into_body(), 1 << 22)
            .await
            .unwrap();
        let body = serde_json::from_slice(&bytes).unwrap_or(Value::Null);
        (status, headers, body)
    })
}

/// A plan request that is refused after its headers have been read (the goal has 6
/// values), so no case plans.
fn refused_plan() -> Vec<u8> {
    serde_json::to_vec(
        &json!({"map": "map1", "start": [0, 0, 0, -1.5, 0, 1.5, 0], "goal": [0, 0, 0, 0, 0, 0]}),
    )
    .unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: (ProptestConfig::default().cases / 4).max(1), ..ProptestConfig::default() })]

    #[test]
    fn any_authorization_but_the_token_is_refused_naming_the_header(value in header_value()) {
        let (status, headers, body) = send("GET", "/v1/maps", header::AUTHORIZATION, value.clone(), Vec::new());
        if value.as_bytes().strip_prefix(b"Bearer ").is_some_and(|t| t.trim_ascii_start() == TOKEN.as_bytes()) {
            prop_assert_eq!(status, 200);
        } else {
            prop_assert_eq!(status, 401, "{:?}: {}", value, body);
            prop_assert!(headers.contains_key(header::WWW_AUTHENTICATE));
            prop_assert!(body["detail"].as_str().unwrap().starts_with("authorization: "), "{body}");
        }
    }

    #[test]
    fn any_content_type_is_json_or_refused_naming_the_header(value in header_value()) {
        let (status, _, body) = send("POST", "/v1/plan", header::CONTENT_TYPE, value.clone(), refused_plan());
        match status {
            415 => prop_assert_eq!(&body["detail"], "content-type: expected application/json"),
            422 => prop_assert!(body["detail"].as_str().unwrap().starts_with("goal: "), "{body}"),
            other => prop_assert!(false, "{:?} answered {}: {}", value, other, body),
        }
    }

    /// Headers read by the layers and the dashboard's files: the request id, CORS, content
    /// negotiation, revalidation and ranges.
    #[test]
    fn any_other_header_value_gets_an_answer_not_an_error(
        which in 0..7usize,
        path in prop_oneof![Just("/"), Just("/v1/maps/map1"), Just("/assets/app/main.js"), Just("/healthz")],
        value in header_value(),
    ) {
        let name = [
            HeaderName::from_static("x-request-id"),
            header::ORIGIN,
            header::ACCEPT,
            header::ACCEPT_ENCODING,
            header::IF_NONE_MATCH,
            header::IF_MODIFIED_SINCE,
            header::RANGE,
        ][which].clone();
        let (status, headers, body) = send("GET", path, name.clone(), value.clone(), Vec::new());
        prop_assert!(status < 500, "{name}: {value:?} on {path} answered {status}: {body}");
        prop_assert!(headers.contains_key("x-request-id"));
    }
}

#[test]
fn the_map_strategy_reaches_every_error_kind() {
    // The generator is worth its cases only if it reaches each branch of the parser.
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let mut kinds = std::collections::HashSet::new();
    for _ in 0..2000 {
        let text =
            proptest::strategy::ValueTree::current(&map_text().new_tree(&mut runner).unwrap());
        if let Err(error) = parse_map_file(&text) {
            kinds.insert(std::mem::discriminant(&error));
        }
    }
    assert_eq!(kinds.len(), 4, "{kinds:?}");
}
