//! The ROS map importer on maps drawn by the tests: exactness (every cell
//! reads as the map says), the thresholds, unknown cells, the endpoints it
//! picks, and the errors for bad maps.

use silrrt_core::config::Config;
use silrrt_core::robot::{Rigid2d, Robot};
use silrrt_import::ros_map::{self, RosMapOptions};
use std::path::{Path, PathBuf};

/// A 24 × 16 map: a border, a pillar, a wall with a door, and a patch of
/// unknown grey; the pixel value of each cell.
fn pixels() -> (u32, u32, Vec<u8>) {
    let (w, h) = (24u32, 16u32);
    let mut v = vec![254u8; (w * h) as usize];
    for r in 0..h {
        for c in 0..w {
            let i = (r * w + c) as usize;
            let border = r == 0 || c == 0 || r == h - 1 || c == w - 1;
            let pillar = (4..7).contains(&c) && (3..5).contains(&r);
            let wall = c == 14 && !(7..10).contains(&r);
            if border || pillar || wall {
                v[i] = 0;
            }
            if (18..21).contains(&c) && (11..13).contains(&r) {
                v[i] = 205;
            }
        }
    }
    (w, h, v)
}

/// Writes the map as `map.pgm` and `map.yaml` into `dir`; `yaml` edits the
/// YAML text.
fn write_map(dir: &Path, yaml: impl Fn(String) -> String) -> PathBuf {
    let (w, h, v) = pixels();
    image::GrayImage::from_raw(w, h, v)
        .unwrap()
        .save(dir.join("map.pgm"))
        .unwrap();
    let text = "image: map.pgm\nresolution: 0.5\norigin: [-2.0, -3.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let path = dir.join("map.yaml");
    std::fs::write(&path, yaml(text.to_string())).unwrap();
    path
}

fn point_robot() -> RosMapOptions {
    RosMapOptions {
        robot: Robot::Point2d,
        start: None,
        goal: None,
        unknown_is_free: false,
    }
}

#[test]
fn every_cell_reads_as_the_map_says() {
    let dir = tempfile::tempdir().unwrap();
    let yaml = write_map(dir.path(), |t| t);
    for unknown_is_free in [false, true] {
        let options = RosMapOptions {
            unknown_is_free,
            ..point_robot()
        };
        let imported = ros_map::import(&yaml, &options).unwrap();
        let scene = &imported.scene;
        assert_eq!(scene.bounds.min[..2], [-2.0, -3.0]);
        assert_eq!(scene.bounds.max[..2], [10.0, 5.0]);
        let (w, h, v) = pixels();
        let mut checker = scene.checker();
        for r in 0..h {
            for c in 0..w {
                let value = v[(r * w + c) as usize];
                let occupied = value == 0 || (value == 205 && !unknown_is_free);
                // Points well inside the cell, and the cell's centre: row 0
                // is the map's top.
                for (fx, fy) in [(0.5, 0.5), (0.02, 0.02), (0.98, 0.98), (0.02, 0.98)] {
                    let x = -2.0 + (c as f64 + fx) * 0.5;
                    let y = -3.0 + ((h - 1 - r) as f64 + fy) * 0.5;
                    let q = Config::from_slice(&[x, y]).unwrap();
                    assert_eq!(
                        !checker.config_valid(&q),
                        occupied,
                        "cell ({c}, {r}) at ({x}, {y})"
                    );
                }
            }
        }
        // A border, a pillar, a wall in two pieces and the grey patch:
        // few boxes, each said in the notes.
        assert!(scene.obstacles.len() <= 10, "{}", scene.obstacles.len());
        let notes = imported.notes.join("\n");
        assert!(notes.contains("6 unknown cells"), "{notes}");
        assert!(notes.contains("merged exactly"), "{notes}");
        // The picked endpoints are free, and through the door the goal is
        // in the far room.
        assert!(
            scene.start[0] < 0.0 && scene.goal[0] > 5.0,
            "{:?} {:?}",
            scene.start,
            scene.goal
        );
    }
}

#[test]
fn a_rigid_body_gets_endpoints_it_fits_and_given_ones_are_kept() {
    let dir = tempfile::tempdir().unwrap();
    let yaml = write_map(dir.path(), |t| t);
    let small = Robot::Rigid2d(Rigid2d {
        half_extents: [0.4, 0.2],
        ..Rigid2d::default()
    });
    let options = RosMapOptions {
        robot: small,
        ..point_robot()
    };
    let scene = ros_map::import(&yaml, &options).unwrap().scene;
    assert!(scene.diagnose(&scene.start).is_ok() && scene.diagnose(&scene.goal).is_ok());
    let options = RosMapOptions {
        robot: small,
        start: Some(vec![0.0, 0.0, 0.5]),
        goal: Some(vec![8.0, 1.0, -0.5]),
        unknown_is_free: false,
    };
    let scene = ros_map::import(&yaml, &options).unwrap().scene;
    assert_eq!(scene.start.as_slice(), &[0.0, 0.0, 0.5]);
    // A given start in a wall is the scene loader's error, naming it.
    let options = RosMapOptions {
        start: Some(vec![5.0, -2.9, 0.0]),
        ..options
    };
    let e = ros_map::import(&yaml, &options).unwrap_err().to_string();
    assert!(e.contains("map.yaml: the imported scene: start"), "{e}");
}

#[test]
fn bad_maps_name_the_file_and_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let check = |yaml: &dyn Fn(String) -> String, fragment: &str| {
        let path = write_map(dir.path(), yaml);
        let e = ros_map::import(&path, &point_robot())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("map.yaml: ") && e.contains(fragment),
            "{e:?} lacks {fragment:?}"
        );
    };
    check(
        &|t| t.replace("map.pgm", "missing.pgm"),
        "image: cannot read",
    );
    check(
        &|t| t.replace("resolution: 0.5", "resolution: -1"),
        "resolution: must be a positive number",
    );
    check(
        &|t| t.replace("[-2.0, -3.0, 0.0]", "[-2.0, -3.0]"),
        "origin: must be three",
    );
    check(
        &|t| t.replace("free_thresh: 0.196", "free_thresh: 0.9"),
        "free_thresh: must not exceed",
    );
    check(&|t| t + "mode: fancy\n", "mode: must be trinary");
    check(
        &|t| t.replace("resolution: 0.5", "resolution: [1"),
        "map.yaml",
    );
    // An image that is not one.
    std::fs::write(dir.path().join("junk.pgm"), b"P5 not really").unwrap();
    check(
        &|t| t.replace("map.pgm", "junk.pgm"),
        "is not a readable image",
    );
    // A 3D robot.
    let path = write_map(dir.path(), |t| t);
    let options = RosMapOptions {
        robot: Robot::Point3d,
        ..point_robot()
    };
    assert!(
        ros_map::import(&path, &options)
            .unwrap_err()
            .to_string()
            .contains("robot")
    );
}
