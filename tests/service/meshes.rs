//! The `meshes` link model through the real router: refused naming `link_model` by a service
//! that has not loaded the robot's collision meshes (whose default stays `capsules`), and, on
//! one that has (the assets `scripts/dashboard-assets.sh` installs), a plan checked against
//! the meshes whose clearances name the object and the mesh part, and the default of `auto`.

use super::util::{MAP3_GOAL, MAP3_START, TestServer, problem};
use panda_planner::config::{DEFAULT_ASSETS_DIR, ServeConfig};
use panda_planner::robot_meshes::installed_mesh_dir;
use serde_json::{Value, json};
use std::path::Path;

/// A can standing beside map3's straight line, so the plan's clearances name it.
fn request(link_model: Option<&str>) -> Value {
    let mut body = json!({
        "map": {"objects": [{"id": "can", "type": "cylinder", "height": 0.3, "radius": 0.05,
                              "position": [0.45, 0.0, 0.15]}]},
        "start": MAP3_START, "goal": MAP3_GOAL, "seed": 3, "planner": "rrt_connect",
    });
    if let Some(name) = link_model {
        body["link_model"] = json!(name);
    }
    body
}

/// A mesh part's name: a Franka link or a finger box.
fn is_mesh_part(name: &str) -> bool {
    name == "hand" || name.starts_with("link") || name.contains("finger")
}

#[tokio::test(flavor = "multi_thread")]
async fn a_service_without_the_meshes_refuses_them_naming_link_model_and_defaults_to_capsules() {
    let mut config = ServeConfig::for_tests();
    config.assets_dir =
        std::env::temp_dir().join(format!("panda-planner-no-assets-{}", std::process::id()));
    let server = TestServer::with_config(config).await;
    let (status, body) = problem(server.post_plan(&request(Some("meshes"))).await).await;
    assert_eq!(status, 422, "{body}");
    let detail = body["detail"].as_str().unwrap();
    assert!(
        detail.starts_with("link_model: \"meshes\" needs the robot's collision meshes"),
        "{detail}"
    );
    let plan = server.plan_ok(&request(None)).await;
    assert_eq!(plan["diagnostics"]["link_model"], "capsules", "{plan}");
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_plan_with_the_meshes_passes_its_final_check_and_names_the_object_and_the_part() {
    if installed_mesh_dir(Path::new(DEFAULT_ASSETS_DIR)).is_none() {
        eprintln!(
            "skipped: no meshes under {DEFAULT_ASSETS_DIR}; run `bash scripts/dashboard-assets.sh`"
        );
        return;
    }
    let server = TestServer::start().await;
    let plan = server.plan_ok(&request(Some("meshes"))).await;
    assert_eq!(plan["status"], "reached", "{}", plan["message"]);
    let diagnostics = &plan["diagnostics"];
    assert_eq!(diagnostics["link_model"], "meshes");
    let check = &diagnostics["final_check"];
    assert_eq!(check["passed"], true, "{check}");
    for nearest in [&diagnostics["min_clearance"], &check["min_clearance"]] {
        assert_eq!(nearest["id"], "can", "{nearest}");
        assert_eq!(nearest["kind"], "box", "{nearest}");
        assert!(nearest["distance"].as_f64().unwrap() > 0.0, "{nearest}");
        let part = nearest["link"].as_str().unwrap();
        assert!(is_mesh_part(part), "{nearest}");
    }
    // Without a link model, `rrt_connect` plans against the meshes the service loaded.
    let default = server.plan_ok(&request(None)).await;
    assert_eq!(default["diagnostics"]["link_model"], "meshes");
    // A goal whose hand is inside a can is refused, naming the object and the mesh part.
    let mut inside = request(Some("meshes"));
    inside["map"]["objects"][0]["position"] = json!([0.54, 0.38, 0.38]);
    inside["map"]["objects"][0]["radius"] = json!(0.08);
    inside["map"]["objects"][0]["height"] = json!(0.2);
    let (status, body) = problem(server.post_plan(&inside).await).await;
    assert_eq!(status, 422, "{body}");
    let detail = body["detail"].as_str().unwrap();
    assert!(
        detail.starts_with("goal is in collision with object \"can\" (link "),
        "{detail}"
    );
    let part = detail
        .rsplit("(link ")
        .next()
        .unwrap()
        .trim_end_matches(')');
    assert!(is_mesh_part(part), "{detail}");
    server.stop().await;
}
