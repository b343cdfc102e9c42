//! A problem set on disk: the manifest, the workspace folders, sharding, and
//! writing a set in parallel with a progress bar.

use super::{Env, GenerateError, PointCloud, SetKind, SetSpec, Workspace, generate_workspace};
use crate::io::{write_atomic, write_json_atomic};
use crate::scene::{Scene, SceneError};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The manifest's format tag.
pub const SET_FORMAT: &str = "silrrt-problem-set";

/// `DIR/manifest.json`: what the set is. Identical in every shard.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// Always [`SET_FORMAT`].
    pub format: String,
    /// Layout version.
    pub version: u32,
    /// The environment.
    pub env: Env,
    /// The set.
    pub set: SetKind,
    /// Sizes and seed.
    pub spec: SetSpec,
    /// Points per cloud.
    pub cloud_points: usize,
}

/// One share of a set: workspaces whose index `i` has `i % count == index`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 0-based.
    pub index: usize,
    /// Number of shards, at least 1.
    pub count: usize,
}

impl Shard {
    /// The whole set.
    pub const ALL: Shard = Shard { index: 0, count: 1 };

    /// Whether workspace `i` belongs to this shard.
    pub fn contains(&self, i: usize) -> bool {
        i % self.count == self.index
    }
}

impl std::str::FromStr for Shard {
    type Err = String;
    /// Parses `K/N` with `1 <= K <= N` (1-based, as Slurm array indices).
    fn from_str(s: &str) -> Result<Self, String> {
        let err = || format!("expected K/N with 1 <= K <= N, got {s:?}");
        let (k, n) = s.split_once('/').ok_or_else(err)?;
        let k: usize = k.trim().parse().map_err(|_| err())?;
        let n: usize = n.trim().parse().map_err(|_| err())?;
        if n == 0 || k == 0 || k > n {
            return Err(err());
        }
        Ok(Shard {
            index: k - 1,
            count: n,
        })
    }
}

/// Why a set could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum SetError {
    /// File I/O failed.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: String,
        /// The error.
        error: std::io::Error,
    },
    /// A JSON file is malformed.
    #[error("{path}: {message}")]
    Format {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A scene file failed to load.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// Generation failed.
    #[error(transparent)]
    Generate(#[from] GenerateError),
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> SetError + '_ {
    move |error| SetError::Io {
        path: path.display().to_string(),
        error,
    }
}

/// Reads and parses a JSON file, naming the file and JSON path on error.
pub fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, SetError> {
    let text = std::fs::read_to_string(path).map_err(io_err(path))?;
    let de = &mut serde_json::Deserializer::from_str(&text);
    serde_path_to_error::deserialize(de).map_err(|e| SetError::Format {
        path: path.display().to_string(),
        message: format!("{}: {}", e.path(), e.inner()),
    })
}

/// An opened problem set.
#[derive(Clone, Debug)]
pub struct ProblemSet {
    /// Its folder.
    pub dir: PathBuf,
    /// Its manifest.
    pub manifest: Manifest,
}

impl ProblemSet {
    /// Opens the set in `dir` by reading its manifest.
    pub fn open(dir: impl AsRef<Path>) -> Result<ProblemSet, SetError> {
        let dir = dir.as_ref().to_path_buf();
        let manifest: Manifest = read_json(&dir.join("manifest.json"))?;
        if manifest.format != SET_FORMAT {
            return Err(SetError::Format {
                path: dir.join("manifest.json").display().to_string(),
                message: format!("format: expected {SET_FORMAT:?}, got {:?}", manifest.format),
            });
        }
        Ok(ProblemSet { dir, manifest })
    }

    /// The folder of workspace `i`.
    pub fn workspace_dir(&self, i: usize) -> PathBuf {
        workspace_dir(&self.dir, i)
    }

    /// The scene file of scenario `j` of workspace `i`.
    pub fn scene_path(&self, i: usize, j: usize) -> PathBuf {
        self.workspace_dir(i).join(format!("scene-{j:02}.json"))
    }

    /// Loads scenario `j` of workspace `i`.
    pub fn scene(&self, i: usize, j: usize) -> Result<Scene, SetError> {
        Ok(Scene::load(self.scene_path(i, j))?)
    }

    /// Loads the point clouds of workspace `i`.
    pub fn points(&self, i: usize) -> Result<PointCloud, SetError> {
        read_json(&self.workspace_dir(i).join("points.json"))
    }

    /// The workspace indices present on disk (this machine's shards).
    pub fn present_workspaces(&self) -> Vec<usize> {
        (0..self.manifest.spec.workspaces)
            .filter(|&i| self.workspace_dir(i).join("points.json").is_file())
            .collect()
    }
}

fn workspace_dir(dir: &Path, i: usize) -> PathBuf {
    dir.join(format!("ws-{i:04}"))
}

/// Opens the set in `dir`, first generating the whole set there (docs/protocol.md
/// §2's sizes and seed) when it has no manifest; says whether it did.
pub fn open_or_generate(
    dir: &Path,
    env: Env,
    kind: SetKind,
) -> Result<(ProblemSet, bool), SetError> {
    let generate = !dir.join("manifest.json").is_file();
    if generate {
        generate_set(dir, env, kind, kind.spec(), Shard::ALL)?;
    }
    Ok((ProblemSet::open(dir)?, generate))
}

/// Writes one workspace's files atomically (points last, which marks the
/// workspace complete).
pub fn write_workspace(dir: &Path, ws: &Workspace) -> Result<(), SetError> {
    let wdir = workspace_dir(dir, ws.index);
    for (j, scene) in ws.scenes.iter().enumerate() {
        let p = wdir.join(format!("scene-{j:02}.json"));
        write_atomic(&p, scene.to_json().as_bytes()).map_err(io_err(&p))?;
    }
    let p = wdir.join("points.json");
    let mut text = serde_json::to_vec(&ws.points)
        .map_err(std::io::Error::other)
        .map_err(io_err(&p))?;
    text.push(b'\n');
    write_atomic(&p, &text).map_err(io_err(&p))
}

/// Generates this shard's workspaces of a set into `dir`, in parallel, and
/// writes the manifest. Returns the workspace indices written.
pub fn generate_set(
    dir: &Path,
    env: Env,
    set: SetKind,
    spec: SetSpec,
    shard: Shard,
) -> Result<Vec<usize>, SetError> {
    let manifest = Manifest {
        format: SET_FORMAT.to_string(),
        version: 1,
        env,
        set,
        spec,
        cloud_points: super::CLOUD_POINTS,
    };
    let mp = dir.join("manifest.json");
    write_json_atomic(&mp, &manifest).map_err(io_err(&mp))?;
    let mine: Vec<usize> = (0..spec.workspaces)
        .filter(|&i| shard.contains(i))
        .collect();
    let progress = crate::progress::start("generate", mine.len());
    mine.par_iter().try_for_each(|&i| {
        let ws = generate_workspace(env, set, &spec, i)?;
        write_workspace(dir, &ws)?;
        progress.inc();
        Ok::<(), SetError>(())
    })?;
    Ok(mine)
}
