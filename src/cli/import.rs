//! `silrrt import`: scenes from OMPL.app problems and ROS maps.

use anyhow::{Context, Result};
use silrrt::import::{Imported, omplapp, ros_map};
use silrrt::robot::Robot;
use silrrt::scene::file::RobotSpec;
use std::path::PathBuf;

/// Arguments of `silrrt import`.
#[derive(clap::Args, Debug)]
pub struct ImportArgs {
    #[command(subcommand)]
    source: Source,
}

#[derive(clap::Subcommand, Debug)]
enum Source {
    /// An OMPL.app planar problem: its `.cfg` and the two COLLADA meshes it
    /// names (robot and world), planned at their own scale.
    Omplapp {
        /// The problem file (`resources/2D/*.cfg`).
        cfg: PathBuf,
        /// The scene file to write.
        #[arg(long)]
        out: PathBuf,
    },
    /// A ROS occupancy map: `map.yaml` beside its PGM or PNG; occupied
    /// cells become boxes, exactly.
    RosMap {
        /// The map's YAML file.
        yaml: PathBuf,
        /// The scene file to write.
        #[arg(long)]
        out: PathBuf,
        /// The robot: `point2d`, `rigid2d` or `snake2d` with the protocol's
        /// sizes, or a scene file's robot object, e.g.
        /// `{"kind": "rigid2d", "half_extents": [0.3, 0.2]}`.
        #[arg(long, default_value = "point2d")]
        robot: String,
        /// The start configuration, comma-separated (default: the valid
        /// cell nearest the map's lower-left corner).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        start: Option<Vec<f64>>,
        /// The goal configuration (default: the valid cell farthest from
        /// the start through free cells).
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        goal: Option<Vec<f64>>,
        /// Treat unknown cells as free (they are obstacles by default).
        #[arg(long)]
        unknown_free: bool,
    },
}

pub fn run(a: ImportArgs) -> Result<()> {
    let (imported, out) = match a.source {
        Source::Omplapp { cfg, out } => (omplapp::import(&cfg)?, out),
        Source::RosMap {
            yaml,
            out,
            robot,
            start,
            goal,
            unknown_free,
        } => {
            let options = ros_map::RosMapOptions {
                robot: robot_of(&robot)?,
                start,
                goal,
                unknown_is_free: unknown_free,
            };
            (ros_map::import(&yaml, &options)?, out)
        }
    };
    report(&imported);
    imported.scene.save(&out)?;
    println!(
        "wrote {}: {} ({}, {} obstacles)",
        out.display(),
        imported.scene.name,
        imported.scene.robot.kind_name(),
        imported.scene.obstacles.len()
    );
    Ok(())
}

/// The robot named by `--robot`: a kind with its defaults, or JSON.
fn robot_of(text: &str) -> Result<Robot> {
    let json = if text.trim_start().starts_with('{') {
        text.to_string()
    } else {
        format!(
            "{{\"kind\": {}}}",
            serde_json::Value::String(text.to_string())
        )
    };
    let spec: RobotSpec = serde_json::from_str(&json)
        .with_context(|| format!("--robot {text:?}: not a robot kind or robot object"))?;
    spec.to_robot().map_err(|e| anyhow::anyhow!("--robot: {e}"))
}

fn report(imported: &Imported) {
    for note in &imported.notes {
        eprintln!("note: {note}");
    }
}
