//! Issue #8 over HTTP: self-colliding starts and goals refused with the exact link pair, the
//! floor per request and server-wide, robot profiles (a goal valid for the Panda refused
//! under `fr3`, an FR3 plan timed within the FR3's limits and slower than the Panda's),
//! `/v1/robot` profiles, and the final check reported in reached plans.

use super::util::{MAP3_GOAL, MAP3_START, SELF_COLLIDING, TestServer, map3_request, problem};
use panda_planner::config::ServeConfig;
use panda_planner::core::robot::RobotProfile;
use panda_planner::core::scene::Floor;
use serde_json::{Value, json};

fn with(field: &str, value: Value) -> Value {
    let mut request = map3_request();
    request[field] = value;
    request
}

async fn refused(server: &TestServer, body: &Value) -> (u16, String) {
    let (status, problem) = problem(server.post_plan(body).await).await;
    (status, problem["detail"].as_str().unwrap().to_string())
}

#[tokio::test(flavor = "multi_thread")]
async fn a_self_colliding_start_or_goal_is_refused_naming_both_links() {
    let server = TestServer::start().await;
    for field in ["start", "goal"] {
        let body = json!({"map": "emptyMap", "start": MAP3_START, "goal": MAP3_GOAL, field: SELF_COLLIDING});
        let (status, detail) = refused(&server, &body).await;
        assert_eq!(status, 422, "{detail}");
        // The hand folded into the shoulder column: the pair and depth `tests/self_collision.rs`
        // finds in-process.
        assert_eq!(
            detail,
            format!(
                "{field} is in self-collision: Franka's capsules of link1 and hand overlap by 0.1236 m (with the 0.03 m margin)"
            )
        );
    }
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn bad_profiles_and_floors_are_refused_naming_the_field_and_rule() {
    let server = TestServer::start().await;
    let cases = [
        (
            with("robot", json!("ur5")),
            422,
            "robot: unknown robot profile \"ur5\" (expected one of panda, fr3)",
        ),
        (
            with("floor", json!({"height": -0.1})),
            422,
            "floor.height: floor height -0.1 m: must be a finite number >= 0 and <= 0.14",
        ),
        (
            with("floor", json!({"height": 2.0})),
            422,
            "floor.height: floor height 2 m: must be a finite number >= 0 and <= 0.14",
        ),
        (
            with("floor", json!("yes")),
            400,
            "floor: true, false or an object",
        ),
        (
            with("floor", json!({"height": 0.1, "extra": 1})),
            400,
            "floor: true, false or an object",
        ),
        // The report's map3 goal is valid for the Panda; joint 6 at 0.5 is below the FR3's range.
        (
            json!({"map": "map3", "start": MAP3_START, "goal": [1.2, 0.4, -0.7, -1.5, 0.2, 0.5, 0.707], "robot": "fr3"}),
            422,
            "goal[5] = 0.5 is below joint 6's lower limit 0.8521",
        ),
    ];
    for (body, status, detail) in cases {
        let (got, text) = refused(&server, &body).await;
        assert_eq!(
            (got, text.contains(detail)),
            (status, true),
            "{body}: {text}"
        );
    }
    let panda_goal = json!({"map": "map3", "start": MAP3_START, "goal": [1.2, 0.4, -0.7, -1.5, 0.2, 0.5, 0.707]});
    assert_eq!(server.post_plan(&panda_goal).await.status(), 200);
    server.stop().await;
}

/// The plan reached its goal and says it was made for `robot`.
fn assert_reached_for(plan: &Value, robot: &str) {
    assert_eq!(
        (plan["status"].as_str(), plan["robot"].as_str()),
        (Some("reached"), Some(robot)),
        "{}",
        plan["message"]
    );
}

#[tokio::test(flavor = "multi_thread")]
async fn an_fr3_plan_is_timed_within_the_fr3_limits_and_says_its_profile() {
    let server = TestServer::start().await;
    let body = json!({"map": "map3", "start": MAP3_START, "goal": MAP3_GOAL, "robot": "fr3",
                      "seed": 3, "sample_period": 0.001});
    let plan = server.plan_ok(&body).await;
    assert_reached_for(&plan, "fr3");
    let fr3 = RobotProfile::fr3().limits;
    let samples = plan["trajectory"]["samples"].as_array().unwrap();
    let dt = plan["trajectory"]["sample_period"].as_f64().unwrap();
    assert_eq!(dt, 0.001);
    let position = |k: usize, j: usize| samples[k]["position"][j].as_f64().unwrap();
    for j in 0..7 {
        for k in 1..samples.len() {
            let q = position(k, j);
            assert!(
                q >= fr3.lower[j] && q <= fr3.upper[j],
                "joint {} at {k}: {q}",
                j + 1
            );
            let v = (q - position(k - 1, j)) / dt;
            assert!(
                v.abs() <= fr3.velocity[j],
                "joint {} velocity {v} at {k}",
                j + 1
            );
        }
        let peak = plan["trajectory"]["peak_velocity"][j].as_f64().unwrap();
        assert!(peak <= fr3.velocity[j], "joint {}: {peak}", j + 1);
    }
    let check = &plan["diagnostics"]["final_check"];
    assert_eq!(check["passed"], true);
    assert_eq!(check["samples"].as_u64().unwrap() as usize, samples.len());
    assert_eq!(check["min_clearance"]["kind"], "box");
    assert!(check["min_clearance"]["distance"].as_f64().unwrap() > 0.0);
    assert!(check["min_self_clearance"]["distance"].as_f64().unwrap() > 0.0);
    // The same request for the Panda: its faster limits make a shorter motion.
    let mut panda_body = body.clone();
    panda_body["robot"] = json!("panda");
    let panda = server.plan_ok(&panda_body).await;
    assert_reached_for(&panda, "panda");
    let duration = |plan: &Value| plan["trajectory"]["duration"].as_f64().unwrap();
    assert!(
        duration(&plan) > duration(&panda),
        "the FR3 takes {} s, the Panda {} s",
        duration(&plan),
        duration(&panda)
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn the_floor_is_refused_per_request_and_by_the_servers_setting() {
    // The map2 course pair starts with the end effector 1.5 cm above the base plane.
    let map2 = json!({"map": "map2", "start": [0.0, 0.4, 0.0, -2.5, 0.0, 2.7, 0.707],
                      "goal": [1.9, 1.57, -1.57, -1.57, 1.57, 1.57, 0.707], "link_model": "segments"});
    let server = TestServer::start().await;
    assert_eq!(
        server.post_plan(&map2).await.status(),
        200,
        "no floor by default"
    );
    let mut floored = map2.clone();
    floored["floor"] = json!(true);
    let (status, detail) = refused(&server, &floored).await;
    assert_eq!(status, 422);
    assert!(
        detail.starts_with("start is below the floor: link ") && detail.contains("z = 0.05 m"),
        "{detail}"
    );
    server.stop().await;

    let mut config = ServeConfig::for_tests();
    config.floor = Some(Floor::COURSE);
    let server = TestServer::with_config(config).await;
    let (status, detail) = refused(&server, &map2).await;
    assert_eq!(status, 422, "{detail}");
    assert!(detail.starts_with("start is below the floor"), "{detail}");
    let mut off = map2.clone();
    off["floor"] = json!(false);
    assert_eq!(
        server.post_plan(&off).await.status(),
        200,
        "a request may turn it off"
    );
    let plan = server.plan_ok(&map3_request()).await;
    assert_eq!(plan["diagnostics"]["floor"], 0.05);
    let lowest = &plan["diagnostics"]["final_check"]["min_floor_clearance"];
    assert_eq!(lowest["kind"], "floor");
    assert!(lowest["distance"].as_f64().unwrap() > 0.0, "{lowest}");
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn robot_reports_every_profile_and_the_self_collision_model() {
    let server = TestServer::start().await;
    let robot: Value = server.get("/v1/robot").await.json().await.unwrap();
    let names: Vec<&str> = robot["profiles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["panda", "fr3"]);
    assert_eq!(robot["profiles"][1]["joint_limits"]["lower"][5], 0.8521);
    assert_eq!(robot["self_collision"]["margin"], 0.03);
    assert_eq!(
        robot["self_collision"]["pairs"].as_array().unwrap().len(),
        15
    );
    let fr3: Value = server
        .get("/v1/robot?profile=fr3")
        .await
        .json()
        .await
        .unwrap();
    assert_eq!(fr3["name"], "fr3");
    assert_eq!(fr3["joint_limits"]["velocity"][1], 1.0);
    let (status, body) = problem(server.get("/v1/robot?profile=ur5").await).await;
    assert_eq!(status, 422);
    assert_eq!(
        body["detail"],
        "profile: unknown robot profile \"ur5\" (expected one of panda, fr3)"
    );
    server.stop().await;
}
