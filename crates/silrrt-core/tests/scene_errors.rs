//! Every kind of malformed scene gets one clear error naming the file, the
//! JSON path and the problem.

use silrrt_core::Scene;
use silrrt_core::scene::SceneError;

const GOOD: &str = r#"{
  "version": 1,
  "name": "t",
  "robot": { "kind": "point2d" },
  "bounds": { "min": [0, 0], "max": [32, 32] },
  "obstacles": [
    { "box":  { "center": [10, 12], "half_extents": [2, 3], "angle": 0.3 } },
    { "ball": { "center": [20, 5], "radius": 1.5 } }
  ],
  "start": [2, 2],
  "goal": [30, 30]
}"#;

fn edit(f: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v: serde_json::Value = serde_json::from_str(GOOD).unwrap();
    f(&mut v);
    serde_json::to_string_pretty(&v).unwrap()
}

/// Loads `text` as `bad.json` and returns the error's full message and JSON path.
fn error_of(text: &str) -> (String, String) {
    match Scene::from_json("scenes/bad.json", text) {
        Ok(_) => panic!("scene was accepted:\n{text}"),
        Err(e) => {
            let path = e.json_path().unwrap_or("").to_string();
            let msg = e.to_string();
            assert!(msg.starts_with("scenes/bad.json: "), "{msg}");
            (msg, path)
        }
    }
}

fn expect(text: &str, path: &str, fragment: &str) {
    let (msg, got_path) = error_of(text);
    assert_eq!(got_path, path, "{msg}");
    assert!(
        msg.contains(fragment),
        "{msg:?} should mention {fragment:?}"
    );
}

#[test]
fn the_good_scene_loads() {
    let s = Scene::from_json("good.json", GOOD).unwrap();
    assert_eq!(s.obstacles.len(), 2);
    assert_eq!(s.goal_radius, 1.0);
    assert_eq!(s.collision_resolution, 0.1);
}

#[test]
fn syntax_error_names_line_and_column() {
    let (msg, _) = error_of(r#"{"version": 1,, }"#);
    assert!(msg.contains("line 1"), "{msg}");
}

#[test]
fn unknown_fields_are_rejected() {
    expect(
        &edit(|v| v["colour"] = "red".into()),
        "colour",
        "unknown field `colour`",
    );
    expect(
        &edit(|v| v["obstacles"][1]["ball"]["mass"] = 3.into()),
        "obstacles[1].ball.mass",
        "unknown field `mass`",
    );
    expect(
        &edit(|v| v["robot"]["wheels"] = 4.into()),
        "robot",
        "unknown field `wheels`",
    );
    expect(
        &edit(|v| v["obstacles"][0] = serde_json::json!({"cone": {"center": [1, 1]}})),
        "obstacles[0]",
        "unknown variant `cone`",
    );
}

#[test]
fn missing_fields_are_rejected() {
    expect(
        &edit(|v| {
            v.as_object_mut().unwrap().remove("goal");
        }),
        "",
        "missing field `goal`",
    );
    expect(
        &edit(|v| {
            v["obstacles"][0]["box"]
                .as_object_mut()
                .unwrap()
                .remove("half_extents");
        }),
        "obstacles[0].box",
        "missing field `half_extents`",
    );
}

#[test]
fn wrong_types_and_versions() {
    expect(
        &edit(|v| v["start"] = "here".into()),
        "start",
        "invalid type",
    );
    expect(
        &edit(|v| v["version"] = 2.into()),
        "version",
        "unsupported version 2",
    );
    expect(
        &edit(|v| v["robot"]["kind"] = "hexapod".into()),
        "robot.kind",
        "unknown variant `hexapod`",
    );
}

#[test]
fn wrong_dimensions() {
    expect(
        &edit(|v| v["bounds"]["min"] = serde_json::json!([0, 0, 0])),
        "bounds.min",
        "must have 2 numbers, got 3",
    );
    expect(
        &edit(|v| v["obstacles"][0]["box"]["center"] = serde_json::json!([1])),
        "obstacles[0].box.center",
        "must have 2 numbers, got 1",
    );
    expect(
        &edit(|v| v["start"] = serde_json::json!([1, 2, 3])),
        "start",
        "must have 2 numbers, got 3",
    );
    expect(
        &edit(|v| {
            v["robot"] = serde_json::json!({"kind": "rigid2d"});
            v["goal"] = serde_json::json!([30, 30]);
            v["start"] = serde_json::json!([2, 2, 0]);
        }),
        "goal",
        "must have 3 numbers, got 2",
    );
    expect(
        &edit(|v| v["obstacles"][0]["box"]["rotation"] = serde_json::json!([0, 0, 1])),
        "obstacles[0].box.rotation",
        "is for 3D boxes",
    );
}

#[test]
fn non_finite_and_huge_numbers() {
    // JSON has no NaN literal: it is a syntax error with a position.
    let text = GOOD.replace("\"start\": [2, 2]", "\"start\": [NaN, 2]");
    let (msg, _) = error_of(&text);
    assert!(msg.contains("line"), "{msg}");
    // A number too large for f64 is rejected by the parser with its path.
    let text = GOOD.replace("\"radius\": 1.5", "\"radius\": 1e999");
    let (msg, _) = error_of(&text);
    assert!(msg.contains("obstacles[1].ball.radius"), "{msg}");
    expect(
        &edit(|v| v["obstacles"][0]["box"]["angle"] = 1e300.into()),
        "obstacles[0].box.angle",
        "must be within",
    );
}

#[test]
fn nan_in_parts_is_rejected_with_its_path() {
    let s = Scene::from_json("good.json", GOOD).unwrap();
    let mut parts = s.parts();
    parts.start[1] = f64::NAN;
    let e = Scene::new(parts).unwrap_err();
    assert_eq!(e.path, "start[1]");
    assert!(e.message.contains("finite"));
}

#[test]
fn negative_and_zero_sizes() {
    expect(
        &edit(|v| v["obstacles"][0]["box"]["half_extents"][1] = (-2).into()),
        "obstacles[0].box.half_extents[1]",
        "must be > 0, got -2",
    );
    expect(
        &edit(|v| v["obstacles"][1]["ball"]["radius"] = 0.into()),
        "obstacles[1].ball.radius",
        "must be > 0, got 0",
    );
    expect(
        &edit(|v| v["goal_radius"] = (-1).into()),
        "goal_radius",
        "must be > 0",
    );
    expect(
        &edit(|v| v["bounds"]["max"] = serde_json::json!([32, -1])),
        "bounds.max[1]",
        "must be > bounds.min[1]",
    );
    expect(
        &edit(|v| v["robot"] = serde_json::json!({"kind": "snake2d", "link_width": -0.4})),
        "robot.link_width",
        "must be > 0",
    );
}

#[test]
fn start_and_goal_must_be_valid() {
    expect(
        &edit(|v| v["start"] = serde_json::json!([-1, 2])),
        "start",
        "out of bounds",
    );
    expect(
        &edit(|v| v["goal"] = serde_json::json!([20, 5.5])),
        "goal",
        "in collision with obstacles[1]",
    );
    // A rigid body whose corner pokes out of the bounds.
    expect(
        &edit(|v| {
            v["robot"] = serde_json::json!({"kind": "rigid2d"});
            v["start"] = serde_json::json!([1.0, 5, 0]);
            v["goal"] = serde_json::json!([30, 30, 0]);
        }),
        "start",
        "out of bounds",
    );
    // A snake joint past its limit names the coordinate.
    expect(
        &edit(|v| {
            v["robot"] = serde_json::json!({"kind": "snake2d"});
            v["start"] = serde_json::json!([2, 16, 0, 0, 1.0]);
            v["goal"] = serde_json::json!([24, 28, 0, 0, 0]);
        }),
        "start[4]",
        "joint q2 = 1 is past the joint limit",
    );
}

#[test]
fn io_errors_name_the_file() {
    let e = Scene::load("no/such/scene.json").unwrap_err();
    assert!(matches!(e, SceneError::Io { .. }));
    assert!(e.to_string().starts_with("no/such/scene.json: "), "{e}");
}

#[test]
fn save_and_load_round_trip() {
    let s = Scene::from_json("good.json", GOOD).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("x.json");
    s.save(&p).unwrap();
    let back = Scene::load(&p).unwrap();
    assert_eq!(back.obstacles, s.obstacles);
    assert_eq!(back.start, s.start);
    assert_eq!(back.to_json(), s.to_json());
}

#[test]
fn every_shipped_scene_loads_and_round_trips() {
    for entry in std::fs::read_dir(concat!(
        concat!(env!("CARGO_MANIFEST_DIR"), "/../.."),
        "/scenes"
    ))
    .unwrap()
    {
        let p = entry.unwrap().path();
        if p.extension().is_none_or(|x| x != "json") {
            continue;
        }
        let s = Scene::load(&p).unwrap_or_else(|e| panic!("{e}"));
        let again = Scene::from_json("again", &s.to_json()).unwrap();
        assert_eq!(again.obstacles, s.obstacles, "{}", p.display());
    }
}

#[test]
fn polygons_load_and_bad_ones_name_their_field() {
    let with = |vertices: serde_json::Value| {
        edit(|v| {
            v["obstacles"]
                .as_array_mut()
                .unwrap()
                .push(serde_json::json!({ "polygon": { "vertices": vertices } }))
        })
    };
    let s = Scene::from_json(
        "good.json",
        &with(serde_json::json!([[25, 20], [29, 21], [27, 26]])),
    )
    .unwrap();
    assert_eq!(s.obstacles.len(), 3);
    // Planning respects it: a point inside the triangle is in collision.
    let mut checker = s.checker();
    let inside = silrrt_core::config::Config::from_slice(&[27.0, 22.0]).unwrap();
    assert!(!checker.config_valid(&inside));
    let path = "obstacles[2].polygon.vertices";
    expect(
        &with(serde_json::json!([[25, 20], [29, 21]])),
        path,
        "at least 3 vertices, got 2",
    );
    expect(
        &with(serde_json::json!([[27, 26], [29, 21], [25, 20]])),
        path,
        "counter-clockwise",
    );
    expect(
        &with(serde_json::json!([[20, 20], [28, 20], [21, 21], [20, 28]])),
        path,
        "does not turn left at vertex 2",
    );
    expect(
        &with(serde_json::json!([[25, 20], [29, 21], [29, 21], [27, 26]])),
        path,
        "vertices 1 and 2 coincide",
    );
    expect(
        &with(serde_json::json!([[25, 20], [29], [27, 26]])),
        "obstacles[2].polygon.vertices[1]",
        "must have 2 numbers",
    );
    expect(
        &with(serde_json::json!([[25, 20], [29, 1e300], [27, 26]])),
        "obstacles[2].polygon.vertices[1][1]",
        "within",
    );
    // Polygons are 2D obstacles.
    let three_d = edit(|v| {
        v["robot"] = serde_json::json!({"kind": "point3d"});
        v["bounds"] = serde_json::json!({"min": [0, 0, 0], "max": [32, 32, 32]});
        v["obstacles"] =
            serde_json::json!([{ "polygon": { "vertices": [[1, 1], [2, 1], [1, 2]] } }]);
        v["start"] = serde_json::json!([5, 5, 5]);
        v["goal"] = serde_json::json!([30, 30, 30]);
    });
    expect(&three_d, "obstacles[0].polygon", "2D workspaces");
}
