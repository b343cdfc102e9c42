//! Reading an `.rrd` file back: which entities it holds and how many rows
//! each has. Tests use it, and `silrrt record` uses it to check its output.

use crate::rerun;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Why an `.rrd` file could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ReadbackError {
    /// Opening the file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not a valid recording.
    #[error("{path}: not a valid Rerun recording: {message}")]
    Decode {
        /// The file.
        path: PathBuf,
        /// What the decoder said.
        message: String,
    },
}

/// What an `.rrd` file contains.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RrdStats {
    /// Rows logged per entity path (e.g. `/render/frame`).
    pub rows_per_entity: BTreeMap<String, usize>,
    /// Time points per entity path and timeline: (`/wsil/k`, `iteration`) → {0, 1, …}.
    pub times: BTreeMap<(String, String), BTreeSet<i64>>,
    /// Messages in the file.
    pub messages: usize,
}

impl RrdStats {
    /// Rows logged at `path` (with or without the leading `/`).
    pub fn rows(&self, path: &str) -> usize {
        self.rows_per_entity
            .get(&Self::key(path))
            .copied()
            .unwrap_or(0)
    }

    /// The time points of `path` on `timeline` (empty for static data).
    pub fn times_of(&self, path: &str, timeline: &str) -> Vec<i64> {
        let key = (Self::key(path), timeline.to_string());
        self.times
            .get(&key)
            .map(|s| s.iter().copied().collect())
            .unwrap_or_default()
    }

    fn key(path: &str) -> String {
        if path.starts_with('/') {
            path.to_string()
        } else {
            format!("/{path}")
        }
    }

    /// Whether anything was logged at `path`.
    pub fn has(&self, path: &str) -> bool {
        self.rows(path) > 0
    }
}

/// Decodes the whole file and counts rows per entity.
pub fn read_rrd(path: &Path) -> Result<RrdStats, ReadbackError> {
    use re_log_encoding::DecoderApp;
    let file = std::fs::File::open(path).map_err(|source| ReadbackError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let decode_err = |message: String| ReadbackError::Decode {
        path: path.to_path_buf(),
        message,
    };
    let mut stats = RrdStats::default();
    for msg in DecoderApp::decode_lazy(std::io::BufReader::new(file)) {
        let msg = msg.map_err(|e| decode_err(e.to_string()))?;
        stats.messages += 1;
        if let rerun::log::LogMsg::ArrowMsg(_, arrow) = &msg {
            let chunk =
                rerun::log::Chunk::from_arrow_msg(arrow).map_err(|e| decode_err(e.to_string()))?;
            let entity = chunk.entity_path().to_string();
            // The SDK's own `log_time`/`log_tick` timelines are left out.
            for (name, column) in chunk
                .timelines()
                .iter()
                .filter(|(n, _)| !matches!(n.as_str(), "log_time" | "log_tick"))
            {
                stats
                    .times
                    .entry((entity.clone(), name.to_string()))
                    .or_default()
                    .extend(column.times_raw().iter().copied());
            }
            *stats.rows_per_entity.entry(entity).or_default() += chunk.num_rows();
        }
    }
    if stats.messages == 0 {
        return Err(decode_err("no messages".into()));
    }
    Ok(stats)
}
