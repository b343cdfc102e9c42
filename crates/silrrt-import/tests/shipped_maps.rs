//! The maps shipped under `scenes/maps/` are their imports: the commands in
//! `scenes/maps/README.md` make the scene files beside them, obstacle for
//! obstacle, and RRT-Connect plans them with paths the validator accepts.

use silrrt_core::Scene;
use silrrt_core::planner::registry::{PlannerKind, plan_classic};
use silrrt_core::planner::validate::{planner_resolution, validate_path};
use silrrt_core::robot::{Rigid2d, Robot};
use silrrt_import::ros_map::{self, RosMapOptions};
use std::path::Path;

fn maps() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/maps")
}

#[test]
fn the_shipped_maps_are_their_imports_and_plan() {
    let robot = Robot::Rigid2d(Rigid2d {
        half_extents: [0.4, 0.25],
        ..Rigid2d::default()
    });
    for (name, start, goal) in [
        ("office", vec![4.0, 5.0, 0.0], vec![36.0, 19.0, 1.57]),
        ("warehouse", vec![9.5, 1.5, 1.57], vec![50.0, 34.3, 0.0]),
    ] {
        let options = RosMapOptions {
            robot,
            start: Some(start),
            goal: Some(goal),
            unknown_is_free: false,
        };
        let imported = ros_map::import(&maps().join(name).join("map.yaml"), &options).unwrap();
        let shipped = Scene::load(maps().join(format!("{name}.json"))).unwrap();
        // Through the file format on both sides (its numbers are read back
        // to the nearest few bits).
        let again = Scene::from_json("again", &imported.scene.to_json()).unwrap();
        assert_eq!(again.to_json(), shipped.to_json(), "{name}");
        assert_eq!(again.obstacles.len(), shipped.obstacles.len(), "{name}");
        let settings = silrrt_core::planner::PlanSettings {
            max_samples: 100_000,
            ..Default::default()
        };
        let out =
            plan_classic(&shipped, &PlannerKind::RrtConnect.combination(), &settings).unwrap();
        assert!(out.solved, "{name}");
        validate_path(&shipped, &out.path, planner_resolution(&shipped)).unwrap();
    }
}
