//! The OMPL.app importer on a problem drawn for these tests
//! (`tests/data/tiny.cfg`): a pillar, an upright face with no solid under
//! it, and a robot box with a nose; and its errors.

use silrrt_core::config::Config;
use silrrt_core::geometry::Obstacle;
use silrrt_core::robot::Robot;
use silrrt_import::omplapp;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

#[test]
fn the_tiny_problem_imports_at_its_own_scale() {
    let imported = omplapp::import(&data("tiny.cfg")).unwrap();
    let scene = &imported.scene;
    assert_eq!(scene.name, "OMPL.app Tiny");
    assert_eq!(scene.bounds.min[..2], [-16.0, -16.0]);
    assert_eq!(scene.bounds.max[..2], [16.0, 16.0]);
    // The file's plane is x and z; the pillar spans x and z in [4, 8].
    let Obstacle::Polygon2d { vertices } = &scene.obstacles[0] else {
        panic!("{:?}", scene.obstacles[0]);
    };
    let mut corners = vertices.clone();
    corners.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(
        corners,
        vec![[4.0, 4.0], [4.0, 8.0], [8.0, 4.0], [8.0, 8.0]]
    );
    // The upright face at x = -8 became a thin wall that blocks the way.
    assert_eq!(scene.obstacles.len(), 2);
    let mut checker = scene.checker();
    let q = |x: f64, y: f64| Config::from_slice(&[x, y, 0.0]).unwrap();
    assert!(!checker.motion_valid(&q(-12.0, 0.0), &q(-4.0, 0.0)));
    assert!(checker.motion_valid(&q(-12.0, 0.0), &q(-12.0, 12.0)));
    // The robot: the box 2 × 1 and its nose, 2.5 × 1 in all, about the
    // mean of its vertices, which sits left of the rectangle's middle.
    let Robot::Rigid2d(r) = scene.robot else {
        panic!("{:?}", scene.robot)
    };
    assert_eq!(r.half_extents, [1.25, 0.5]);
    assert_eq!(r.angle_weight, omplapp::OMPL_SE2_ANGLE_WEIGHT);
    assert!(
        r.offset[0] > 0.1 && r.offset[1].abs() < 1e-9,
        "{:?}",
        r.offset
    );
    // The notes say what was approximated.
    let notes = imported.notes.join("\n");
    for fragment in [
        "not a rectangle",
        "upright faces",
        "from its centre",
        "heading weighs",
    ] {
        assert!(
            notes.contains(fragment),
            "{fragment:?} missing from\n{notes}"
        );
    }
    // The default lengths follow the 32-wide volume: the protocol's.
    assert_eq!(scene.step_size, 2.0);
}

/// A copy of the tiny problem in a temporary folder, with `edit` applied
/// to one of its files.
fn edited(file: &str, edit: impl Fn(String) -> String) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    for f in ["tiny.cfg", "tiny_env.dae", "tiny_robot.dae"] {
        let text = std::fs::read_to_string(data(f)).unwrap();
        let text = if f == file { edit(text) } else { text };
        std::fs::write(dir.path().join(f), text).unwrap();
    }
    let cfg = dir.path().join("tiny.cfg");
    (dir, cfg)
}

fn error_of(cfg: &Path) -> String {
    omplapp::import(cfg).unwrap_err().to_string()
}

#[test]
fn bad_problems_name_the_file_and_the_field() {
    let (_d, cfg) = edited("tiny_env.dae", |t| t[..t.len() / 2].to_string());
    let e = error_of(&cfg);
    assert!(e.contains("tiny_env.dae: xml:"), "{e}");
    let (_d, cfg) = edited("tiny.cfg", |t| t.replace("start.y = 0.0\n", ""));
    let e = error_of(&cfg);
    assert!(e.contains("tiny.cfg: problem.start.y: is missing"), "{e}");
    let (_d, cfg) = edited("tiny.cfg", |t| {
        t.replace("goal.x = 12.0", "goal.x = twelve")
    });
    assert!(error_of(&cfg).contains("problem.goal.x: \"twelve\" is not a finite number"));
    let (_d, cfg) = edited("tiny.cfg", |t| {
        t.replace("start.x = -12.0", "start.x = -12.0\nstart.z = 1")
    });
    assert!(error_of(&cfg).contains("planar"));
    let (_d, cfg) = edited("tiny.cfg", |t| t.replace("tiny_robot.dae", "nowhere.dae"));
    assert!(error_of(&cfg).contains("nowhere.dae"));
    let (_d, cfg) = edited("tiny_robot.dae", |t| t.replace("<p>0 1 2", "<p>0 1 99"));
    let e = error_of(&cfg);
    assert!(
        e.contains("tiny_robot.dae: geometry g <triangles>: index 99"),
        "{e}"
    );
    let (_d, cfg) = edited("tiny_env.dae", |t| t.replace("Z_UP", "W_UP"));
    assert!(error_of(&cfg).contains("asset.up_axis"));
    // A start on the pillar: the scene loader's error, naming the start.
    let (_d, cfg) = edited("tiny.cfg", |t| {
        t.replace("start.x = -12.0", "start.x = 6.0")
            .replace("start.y = 0.0", "start.y = 6.0")
    });
    let e = error_of(&cfg);
    assert!(
        e.contains("the imported scene: start: in collision with obstacles[0]"),
        "{e}"
    );
}
