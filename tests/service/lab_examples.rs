//! The lab examples offered by name like the course maps, through the real router: listed by
//! `GET /v1/maps` with their kind and object count, their objects served by
//! `GET /v1/maps/{name}`, each one's start and goal among `GET /v1/course-pairs`, planned by
//! name with the default planner (reaching, final check passed), usable as an experiment's
//! `course_pair`, and unknown names still refused naming the map.

use super::experiments::{cells, run};
use super::util::{TestServer, problem, timeless};
use panda_planner::core::lab::LAB_EXAMPLES;
use serde_json::{Value, json};

async fn json_of(server: &TestServer, path: &str) -> Value {
    let response = server.get(path).await;
    assert_eq!(response.status(), 200, "GET {path}");
    response.json().await.expect("a JSON document")
}

#[tokio::test(flavor = "multi_thread")]
async fn the_lab_examples_are_listed_after_the_course_maps_with_kind_and_object_count() {
    let server = TestServer::start().await;
    let list = json_of(&server, "/v1/maps").await;
    let maps = list["maps"].as_array().unwrap();
    let names: Vec<&str> = maps.iter().map(|m| m["name"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "map1",
            "map2",
            "map3",
            "map4",
            "map5",
            "emptyMap",
            "lab-table",
            "lab-shelf",
            "lab-cage"
        ]
    );
    for course in &maps[..6] {
        assert_eq!(course["kind"], "course", "{course}");
        assert_eq!(course["box_count"], course["object_count"], "{course}");
    }
    for (entry, example) in maps[6..].iter().zip(LAB_EXAMPLES) {
        assert_eq!(entry["kind"], example.kind.name(), "{entry}");
        assert_eq!(entry["description"], example.description);
        assert_eq!(
            entry["object_count"],
            example.scene().obstacles.len(),
            "{entry}"
        );
        assert!(
            entry.get("box_count").is_none(),
            "a lab scene has no box count: {entry}"
        );
    }
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_lab_example_document_holds_its_posed_objects_and_no_course_form() {
    let server = TestServer::start().await;
    let shelf = json_of(&server, "/v1/maps/lab-shelf").await;
    assert_eq!(shelf["kind"], "shelf");
    assert!(
        shelf.get("text").is_none() && shelf.get("boxes").is_none(),
        "{shelf}"
    );
    let objects = shelf["objects"].as_array().unwrap();
    let scene = LAB_EXAMPLES[1].scene();
    assert_eq!(objects.len(), scene.obstacles.len());
    for (i, object) in objects.iter().enumerate() {
        assert_eq!(object["id"], scene.id(i).unwrap(), "{object}");
        assert_eq!(object["type"], scene.obstacles[i].kind(), "{object}");
    }
    let board = objects.iter().find(|o| o["id"] == "shelf_board_0").unwrap();
    assert_eq!(board["size"].as_array().unwrap().len(), 3);
    let turn = board["orientation"].as_array().unwrap();
    assert!(
        turn[2].as_f64().unwrap().abs() > 1e-3,
        "the shelf is turned about z: {board}"
    );
    let cans: Vec<&Value> = objects.iter().filter(|o| o["type"] == "cylinder").collect();
    assert!(!cans.is_empty(), "the shelf has cans");
    for can in cans {
        assert!(
            can["height"].is_number() && can["radius"].is_number(),
            "{can}"
        );
        assert!(
            can.get("size").is_none(),
            "a cylinder is written without a size: {can}"
        );
    }
    // A course map's document keeps its boxes and text and has no objects.
    let map3 = json_of(&server, "/v1/maps/map3").await;
    assert_eq!(map3["kind"], "course");
    assert!(map3["text"].is_string() && map3["boxes"].is_array() && map3.get("objects").is_none());
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn each_lab_example_plans_by_name_and_reaches_with_its_final_check_passed() {
    let server = TestServer::start().await;
    let pairs = json_of(&server, "/v1/course-pairs").await;
    for example in LAB_EXAMPLES {
        let pair = pairs["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["name"] == example.pair)
            .unwrap_or_else(|| panic!("{} is among the course pairs", example.pair));
        assert_eq!(pair["map"], example.name);
        assert_eq!(
            (&pair["start"], &pair["goal"]),
            (&json!(example.start), &json!(example.goal))
        );
        let by_name = json!({ "map": example.name, "start": pair["start"], "goal": pair["goal"] });
        let plan = server.plan_ok(&by_name).await;
        assert_eq!(
            plan["status"], "reached",
            "{}: {}",
            example.name, plan["message"]
        );
        let check = &plan["diagnostics"]["final_check"];
        assert_eq!(check["passed"], true, "{}: {check}", example.name);
        assert!(check["min_clearance"]["distance"].as_f64().unwrap() > 0.0);
        let document = json_of(&server, &format!("/v1/maps/{}", example.name)).await;
        let ids: Vec<&Value> = document["objects"]
            .as_array()
            .unwrap()
            .iter()
            .map(|o| &o["id"])
            .collect();
        assert!(
            ids.contains(&&check["min_clearance"]["id"]),
            "{}: {check}",
            example.name
        );
        // The document's objects posted back plan the same plan among the same obstacles.
        // With capsules: their clearances move only in the last bits when the posted
        // quaternions are normalised again, while the meshes' GJK distances can move enough
        // to change a motion check's steps, and so the path.
        let inline = json!({ "objects": document["objects"] });
        let capsules = |map: &Value| json!({ "map": map, "start": pair["start"], "goal": pair["goal"], "link_model": "capsules" });
        let named = server.plan_ok(&capsules(&json!(example.name))).await;
        let posted = server.plan_ok(&capsules(&inline)).await;
        assert_same_plan(example.name, posted, named);
    }
    server.stop().await;
}

/// `posted` is the plan `named` up to the last bits of its clearances: the posted objects'
/// quaternions are normalised again on the way in, so distances may differ by rounding.
fn assert_same_plan(name: &str, posted: Value, named: Value) {
    let (posted, named) = (timeless(posted), timeless(named));
    if let Some(at) = first_difference(&posted, &named, String::new()) {
        panic!("{name}: the plans differ at {at}:\n{posted}\n{named}");
    }
}

/// Where `a` and `b` first differ (a JSON path), numbers counting as equal within 1e-12.
fn first_difference(a: &Value, b: &Value, at: String) -> Option<String> {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            ((x - y).abs() > 1e-12).then_some(format!("{at}: {x} against {y}"))
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => x
            .iter()
            .zip(y)
            .enumerate()
            .find_map(|(k, (x, y))| first_difference(x, y, format!("{at}[{k}]"))),
        (Value::Object(x), Value::Object(y)) if x.len() == y.len() => {
            x.iter().find_map(|(k, v)| {
                y.get(k).map_or(Some(format!("{at}.{k}: missing")), |w| {
                    first_difference(v, w, format!("{at}.{k}"))
                })
            })
        }
        _ => (a != b).then(|| format!("{at}: {a} against {b}")),
    }
}

#[tokio::test(flavor = "multi_thread")]
async fn an_experiment_takes_a_lab_example_pair_by_name() {
    let server = TestServer::start().await;
    let body = json!({
        "problems": [{"course_pair": "lab-table-demo"}],
        "grid": {"step_size": [0.03]},
        "planner": "auto"
    });
    let events = run(&server, "/v1/experiments", &body, None).await;
    assert_eq!(events[0].data["problems"][0]["map"], "lab-table");
    let cells = cells(&events);
    assert_eq!(cells.len(), 1);
    assert_eq!(cells[0].data["status"], "reached", "{}", cells[0].data);
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn unknown_scene_names_are_refused_naming_the_map() {
    let server = TestServer::start().await;
    let (status, body) = problem(server.get("/v1/maps/lab-shelves").await).await;
    assert_eq!(status, 404);
    assert_eq!(body["detail"], "map: no built-in map named \"lab-shelves\"");
    let example = &LAB_EXAMPLES[1];
    let request = json!({ "map": "lab-shelves", "start": example.start, "goal": example.goal });
    let (status, body) = problem(server.post_plan(&request).await).await;
    assert_eq!(status, 422);
    let detail = body["detail"].as_str().unwrap();
    assert!(
        detail.starts_with("map: unknown built-in map \"lab-shelves\""),
        "{detail}"
    );
    assert!(
        detail.contains("lab-table, lab-shelf, lab-cage"),
        "the known names are listed: {detail}"
    );
    let experiment =
        json!({ "problems": [{"course_pair": "lab-shelf"}], "grid": {"step_size": [0.03]} });
    let response = server
        .client
        .post(server.url("/v1/experiments"))
        .json(&experiment)
        .send()
        .await
        .unwrap();
    let (status, body) = problem(response).await;
    assert_eq!(status, 422);
    let detail = body["detail"].as_str().unwrap();
    assert!(
        detail.starts_with("problems[0].course_pair: unknown course pair \"lab-shelf\""),
        "{detail}"
    );
    assert!(detail.contains("lab-shelf-demo"), "{detail}");
    server.stop().await;
}
