//! The `objects` and `collision_objects` map forms through the real router: plans among
//! oriented boxes, cylinders and spheres, diagnostics naming object ids, a MoveIt document
//! and its `objects` twin answering the same plan bit for bit, and every bad object refused
//! with a problem document naming the object, the field and the rule.

use super::util::{MAP3_GOAL, MAP3_START, TestServer, problem, timeless};
use panda_planner::config::ServeConfig;
use serde_json::{Value, json};

/// sin and cos of 15°: the shelf is turned 30° about z.
const TURN: [f64; 4] = [0.0, 0.0, 0.258_819_045_102_520_8, 0.965_925_826_289_068_3];

/// The object pose of the MoveIt document: a translation only.
const OBJECT: [f64; 3] = [0.5, 0.0, 0.25];

/// One primitive in the object's frame: type, dimensions, position, orientation.
type Primitive = (&'static str, Vec<f64>, [f64; 3], [f64; 4]);

/// The primitives in the object's frame.
fn primitives() -> Vec<Primitive> {
    vec![
        ("BOX", vec![0.3, 0.2, 0.3], [-0.08, 0.0, -0.05], TURN),
        (
            "CYLINDER",
            vec![0.2, 0.04],
            [0.26, 0.0, 0.2],
            [0.0, 0.0, 0.0, 1.0],
        ),
        (
            "SPHERE",
            vec![0.05],
            [-0.9, 0.0, 0.35],
            [0.0, 0.0, 0.0, 1.0],
        ),
    ]
}

fn moveit_document() -> Value {
    let (kinds, poses): (Vec<Value>, Vec<Value>) = primitives()
        .into_iter()
        .enumerate()
        .map(|(k, (kind, dimensions, p, q))| {
            // The type as the constant's number once, as its name otherwise.
            let kind = if k == 1 { json!(3) } else { json!(kind) };
            (
                json!({ "type": kind, "dimensions": dimensions }),
                json!({ "position": { "x": p[0], "y": p[1], "z": p[2] },
                        "orientation": { "x": q[0], "y": q[1], "z": q[2], "w": q[3] } }),
            )
        })
        .unzip();
    json!({ "collision_objects": [{
        "header": { "frame_id": "panda_link0", "stamp": { "sec": 0, "nanosec": 0 } },
        "id": "cell",
        "pose": { "position": { "x": OBJECT[0], "y": OBJECT[1], "z": OBJECT[2] },
                  "orientation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0 } },
        "primitives": kinds,
        "primitive_poses": poses,
        "meshes": [], "mesh_poses": [], "planes": [], "plane_poses": [],
        "subframe_names": [], "subframe_poses": [],
        "operation": 0
    }]})
}

/// The same scene as `objects`: the composed positions, the same quaternions.
fn objects_document() -> Value {
    let objects: Vec<Value> = primitives()
        .into_iter()
        .map(|(kind, d, p, q)| {
            let position = [OBJECT[0] + p[0], OBJECT[1] + p[1], OBJECT[2] + p[2]];
            match kind {
                "BOX" => json!({ "id": "cell", "type": "box", "size": d, "position": position, "orientation": q }),
                "CYLINDER" => json!({ "id": "cell", "type": "cylinder", "height": d[0], "radius": d[1],
                                      "position": position, "orientation": q }),
                _ => json!({ "id": "cell", "type": "sphere", "radius": d[0], "position": position }),
            }
        })
        .collect();
    json!({ "objects": objects })
}

fn request(map: Value) -> Value {
    json!({ "map": map, "start": MAP3_START, "goal": MAP3_GOAL, "seed": 4 })
}

#[tokio::test(flavor = "multi_thread")]
async fn a_moveit_document_and_its_objects_twin_give_the_same_plan() {
    let server = TestServer::start().await;
    let moveit = server.plan_ok(&request(moveit_document())).await;
    let objects = server.plan_ok(&request(objects_document())).await;
    assert_eq!(moveit["status"], "reached", "{}", moveit["message"]);
    assert_eq!(timeless(moveit.clone()), timeless(objects));
    // Clearances name the object's id as well as the obstacle's index.
    let nearest = &moveit["diagnostics"]["final_check"]["min_clearance"];
    assert_eq!(nearest["id"], "cell", "{nearest}");
    assert!(nearest["box"].as_u64().unwrap() < 3);
    assert_eq!(moveit["diagnostics"]["min_clearance"]["id"], "cell");
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn a_turned_object_pose_carries_its_primitives_as_moveit_composes_them() {
    let server = TestServer::start().await;
    // A ball 0.1 m along the object's x, the object turned 90° about z at the goal's hand:
    // the ball lands 0.1 m along the base's y from the object's origin.
    let hand = [0.54, 0.38, 0.38];
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let ball_at = |offset: [f64; 3]| {
        json!({ "collision_objects": [{
            "id": "ball",
            "pose": { "position": { "x": hand[0] - offset[0], "y": hand[1] - offset[1], "z": hand[2] - offset[2] },
                      "orientation": { "x": 0.0, "y": 0.0, "z": s, "w": s } },
            "primitives": [{ "type": "SPHERE", "dimensions": [0.03] }],
            "primitive_poses": [{ "position": { "x": 0.1, "y": 0.0, "z": 0.0 } }]
        }]})
    };
    // The capsule model, whose hand capsule spans the gap between the open fingers (the
    // meshes leave a ball there free).
    let with_capsules = |map: Value| {
        let mut body = request(map);
        body["link_model"] = json!("capsules");
        body
    };
    // Composed correctly the ball sits on the goal's hand.
    let (code, body) = problem(
        server
            .post_plan(&with_capsules(ball_at([0.0, 0.1, 0.0])))
            .await,
    )
    .await;
    assert_eq!(code, 422);
    let detail = body["detail"].as_str().unwrap();
    assert!(
        detail.starts_with("goal is in collision with object \"ball\" (link "),
        "{detail}"
    );
    // Composed the wrong way round (offset along the base's x) it would sit 0.1 m away
    // along x; there the goal is free.
    server
        .plan_ok(&with_capsules(ball_at([0.1, 0.0, 0.0])))
        .await;
    server.stop().await;
}

fn object(fields: Value) -> Value {
    let mut shelf = json!({ "id": "shelf", "type": "box", "size": [0.2, 0.2, 0.2], "position": [-0.5, 0.5, 0.5] });
    for (key, value) in fields.as_object().unwrap() {
        if value.is_null() {
            shelf.as_object_mut().unwrap().remove(key);
        } else {
            shelf[key] = value.clone();
        }
    }
    let free = json!({ "type": "sphere", "radius": 0.05, "position": [-0.5, -0.5, 0.5] });
    request(json!({ "objects": [free.clone(), free, shelf] }))
}

fn collision_object(fields: Value) -> Value {
    let mut cell = json!({
        "id": "cell",
        "header": { "frame_id": "world" },
        "primitives": [{ "type": 1, "dimensions": [0.2, 0.2, 0.2] }],
        "primitive_poses": [{ "position": { "x": -0.5, "y": 0.5, "z": 0.5 } }]
    });
    for (key, value) in fields.as_object().unwrap() {
        cell[key] = value.clone();
    }
    request(json!({ "collision_objects": [cell] }))
}

/// (request, text the 422's detail must equal)
fn bad_objects() -> Vec<(Value, &'static str)> {
    vec![
        (
            object(json!({ "orientation": [0.0, 0.0, 0.0, 0.5] })),
            "map.objects[2] (\"shelf\").orientation: quaternion norm 0.5 is not within 1e-3 of 1",
        ),
        (
            object(json!({ "orientation": [0.0, 0.0, 0.0, 0.0] })),
            "map.objects[2] (\"shelf\").orientation: the zero quaternion is not a rotation",
        ),
        (
            object(json!({ "orientation": [0.0, 0.0, 1.0] })),
            "map.objects[2] (\"shelf\").orientation: expected 4 values [x, y, z, w], got 3",
        ),
        (
            object(json!({ "size": [0.2, 0.0, 0.2] })),
            "map.objects[2] (\"shelf\").size[1] = 0: must be > 0",
        ),
        (
            object(json!({ "size": [0.2, 0.2] })),
            "map.objects[2] (\"shelf\").size: expected 3 values [x, y, z], got 2",
        ),
        (
            object(json!({ "id": null, "size": [0.2, -1.0, 0.2] })),
            "map.objects[2].size[1] = -1: must be > 0",
        ),
        (
            object(json!({ "type": "cylinder", "size": null, "height": 0.2 })),
            "map.objects[2] (\"shelf\").radius: a cylinder needs radius",
        ),
        (
            object(json!({ "type": "cylinder", "height": 0.2, "radius": 0.1 })),
            "map.objects[2] (\"shelf\").size: a cylinder takes height and radius, not size",
        ),
        (
            object(json!({ "type": "sphere", "size": null, "radius": -0.1 })),
            "map.objects[2] (\"shelf\").radius = -0.1: must be > 0",
        ),
        (
            object(json!({ "type": "cone" })),
            "map.objects[2] (\"shelf\").type: unknown type \"cone\" (expected one of box, cylinder, sphere)",
        ),
        (
            object(json!({ "position": [0.0, 0.0] })),
            "map.objects[2] (\"shelf\").position: expected 3 values [x, y, z], got 2",
        ),
        (
            object(json!({ "position": [0.4, 0.0, 0.3], "size": [0.6, 0.6, 0.6] })),
            "start is in collision with object \"shelf\" (link ",
        ),
        (
            collision_object(json!({ "header": { "frame_id": "camera" } })),
            "map.collision_objects[0] (\"cell\").header.frame_id: frame \"camera\" is not the robot's base (expected \"\", \"world\" or \"panda_link0\")",
        ),
        (
            collision_object(json!({ "meshes": [{ "triangles": [], "vertices": [] }] })),
            "map.collision_objects[0] (\"cell\").meshes: meshes are not supported; approximate with primitives",
        ),
        (
            collision_object(json!({ "planes": [{ "coef": [0.0, 0.0, 1.0, 0.0] }] })),
            "map.collision_objects[0] (\"cell\").planes: meshes are not supported; approximate with primitives",
        ),
        (
            collision_object(
                json!({ "primitives": [{ "type": "CONE", "dimensions": [0.2, 0.1] }] }),
            ),
            "map.collision_objects[0] (\"cell\").primitives[0].type: CONE is not supported; approximate with primitives (box, sphere, cylinder)",
        ),
        (
            collision_object(json!({ "primitives": [{ "type": 3, "dimensions": [0.2] }] })),
            "map.collision_objects[0] (\"cell\").primitives[0].dimensions: a CYLINDER takes 2 dimensions [height, radius], got 1",
        ),
        (
            collision_object(json!({ "primitives": [{ "type": 9, "dimensions": [0.2] }] })),
            "map.collision_objects[0] (\"cell\").primitives[0].type: unknown SolidPrimitive type 9 (expected 1 BOX, 2 SPHERE or 3 CYLINDER)",
        ),
        (
            collision_object(json!({ "primitive_poses": [] })),
            "map.collision_objects[0] (\"cell\").primitive_poses: 0 poses for 1 primitives (MoveIt needs one pose per primitive)",
        ),
        (
            collision_object(
                json!({ "pose": { "orientation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 2.0 } } }),
            ),
            "map.collision_objects[0] (\"cell\").pose.orientation: quaternion norm 2 is not within 1e-3 of 1",
        ),
        (
            collision_object(json!({ "operation": 1 })),
            "map.collision_objects[0] (\"cell\").operation: 1 is not ADD (0); a scene lists the objects to add",
        ),
        (
            collision_object(
                json!({ "primitives": [{ "type": 1, "dimensions": [0.2, 0.0, 0.2] }] }),
            ),
            "map.collision_objects[0] (\"cell\").primitives[0].dimensions: size[1] = 0: must be > 0",
        ),
    ]
}

#[tokio::test(flavor = "multi_thread")]
async fn every_bad_object_is_refused_naming_the_object_field_and_rule() {
    let server = TestServer::start().await;
    for (request, detail) in bad_objects() {
        let (code, body) = problem(server.post_plan(&request).await).await;
        assert_eq!(code, 422, "{request}: {body}");
        let text = body["detail"].as_str().unwrap();
        if detail.ends_with("(link ") {
            assert!(text.starts_with(detail), "{text}");
        } else {
            assert_eq!(text, detail, "{request}");
        }
    }
    // A near-unit quaternion is normalised, an all-zero MoveIt quaternion is the identity
    // (as MoveIt reads it), and a malformed object is a 400.
    let near_unit = object(json!({ "orientation": [0.0, 0.0, 0.0, 1.0009] }));
    server.plan_ok(&near_unit).await;
    let zero = collision_object(
        json!({ "pose": { "orientation": { "x": 0.0, "y": 0.0, "z": 0.0, "w": 0.0 } } }),
    );
    server.plan_ok(&zero).await;
    // A value of the wrong type is a 400 naming its path inside the map.
    let malformed = object(json!({ "size": "big" }));
    let (code, body) = problem(server.post_plan(&malformed).await).await;
    assert_eq!(code, 400, "{body}");
    let detail = body["detail"].as_str().unwrap();
    assert!(
        detail.starts_with("map: objects[2].size: invalid type: string \"big\""),
        "{detail}"
    );
    let ros1_stamp = collision_object(json!({ "header": { "stamp": { "secs": 7, "nsecs": 9 } } }));
    server.plan_ok(&ros1_stamp).await;
    let (code, body) = problem(
        server
            .post_plan(&collision_object(json!({ "header": { "stamp": 3 } })))
            .await,
    )
    .await;
    assert_eq!(code, 400, "{body}");
    let detail = body["detail"].as_str().unwrap();
    assert!(
        detail.starts_with("map: collision_objects[0].header.stamp: invalid type: integer `3`"),
        "{detail}"
    );
    let mistyped = collision_object(json!({ "primitives": [{ "type": 1, "dimensions": "wide" }] }));
    let (code, body) = problem(server.post_plan(&mistyped).await).await;
    assert_eq!(code, 400, "{body}");
    let detail = body["detail"].as_str().unwrap();
    assert!(
        detail.starts_with("map: collision_objects[0].primitives[0].dimensions: invalid type"),
        "{detail}"
    );
    server.stop().await;
}

#[tokio::test(flavor = "multi_thread")]
async fn objects_and_primitives_share_the_box_limit() {
    let mut config = ServeConfig::for_tests();
    config.max_boxes = 3;
    let server = TestServer::with_config(config).await;
    let ball = json!({ "type": "sphere", "radius": 0.05, "position": [-0.5, -0.5, 0.5] });
    let (code, body) = problem(
        server
            .post_plan(&request(json!({ "objects": vec![ball; 4] })))
            .await,
    )
    .await;
    assert_eq!(
        (code, body["detail"].as_str()),
        (422, Some("map: 4 objects is more than the limit of 3"))
    );
    let four = collision_object(json!({
        "primitives": vec![json!({ "type": 2, "dimensions": [0.05] }); 4],
        "primitive_poses": vec![json!({ "position": { "x": -0.5, "y": 0.5, "z": 0.5 } }); 4]
    }));
    let (code, body) = problem(server.post_plan(&four).await).await;
    assert_eq!(
        (code, body["detail"].as_str()),
        (422, Some("map: 4 primitives is more than the limit of 3"))
    );
    server.stop().await;
}
