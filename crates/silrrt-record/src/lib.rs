//! Rerun plumbing, shared by training, `silrrt record` and WSIL.
//!
//! A [`Recorder`] wraps a Rerun `RecordingStream` that is either disabled (it
//! then costs nothing), written to an `.rrd` file, or sent to a viewer over
//! gRPC. File recordings go to a temporary name and are renamed into place by
//! [`Recorder::finish`], after the stream's footer is written, so an
//! interrupted run never leaves a half-written file under the final name.
//!
//! Entity paths used across the crate are listed in [`paths`].

/// Rerun's SDK under the names of its `rerun` facade crate, which silrrt
/// does not depend on (it adds a data-platform client with two TLS stacks):
/// the recording stream, and the archetypes and components we log.
pub mod rerun {
    pub use re_sdk::*;
    pub use re_sdk_types::archetypes::*;
    pub use re_sdk_types::components::{Color, FillMode, MediaType};
    pub use re_sdk_types::datatypes::Quaternion;
}

pub mod readback;
pub mod search;
pub mod session;
pub mod wsil;

use std::path::{Path, PathBuf};

/// Why a recording could not be opened or finished.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The Rerun stream could not be created.
    #[error("{target}: could not open the Rerun recording: {source}")]
    Open {
        /// The file or URL.
        target: String,
        /// Rerun's error.
        #[source]
        source: rerun::RecordingStreamError,
    },
    /// Flushing or renaming the finished file failed.
    #[error("{path}: could not finish the recording: {source}")]
    Finish {
        /// The final file name.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The folder for the file could not be made.
    #[error("{path}: could not create the folder for the recording: {source}")]
    Folder {
        /// The folder.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The file name does not end in `.rrd`.
    #[error("{0}: a Rerun recording must end in .rrd")]
    NotRrd(PathBuf),
}

/// Where a recording goes.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Sink {
    /// An `.rrd` file.
    File(PathBuf),
    /// A running viewer, at Rerun's default local address or at this gRPC URL.
    Connect(Option<String>),
}

/// Well-known entity paths.
pub mod paths {
    /// Training losses: `train/loss/sampler_nll`, `train/loss/estimator_mse`.
    pub const TRAIN_LOSS: &str = "train/loss";
    /// The rendered frame of `silrrt record`.
    pub const FRAME: &str = "render/frame";
    /// The scene: bounds, obstacles, start, goal.
    pub const SCENE: &str = "scene";
    /// The search: trees, sample, Gaussian, path.
    pub const SEARCH: &str = "search";
    /// Per-sample metrics.
    pub const METRICS: &str = "metrics";
}

/// A Rerun recording that may be disabled.
pub struct Recorder {
    stream: rerun::RecordingStream,
    /// (temporary file, final file) for file sinks.
    file: Option<(PathBuf, PathBuf)>,
}

impl Recorder {
    /// A recorder that drops everything.
    pub fn disabled() -> Self {
        Recorder {
            stream: rerun::RecordingStream::disabled(),
            file: None,
        }
    }

    /// Opens `sink` for application `app_id`; disabled when `sink` is `None`.
    pub fn open(app_id: &'static str, sink: Option<&Sink>) -> Result<Self, RecordError> {
        let Some(sink) = sink else {
            return Ok(Recorder::disabled());
        };
        let builder = rerun::RecordingStreamBuilder::new(app_id);
        match sink {
            Sink::File(path) => {
                if path.extension().and_then(|e| e.to_str()) != Some("rrd") {
                    return Err(RecordError::NotRrd(path.clone()));
                }
                if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
                    std::fs::create_dir_all(dir).map_err(|source| RecordError::Folder {
                        path: dir.to_path_buf(),
                        source,
                    })?;
                }
                let tmp = temporary_name(path);
                let stream = builder.save(&tmp).map_err(|source| RecordError::Open {
                    target: path.display().to_string(),
                    source,
                })?;
                Ok(Recorder {
                    stream,
                    file: Some((tmp, path.clone())),
                })
            }
            Sink::Connect(url) => {
                let stream = match url {
                    Some(u) => builder.connect_grpc_opts(u.clone()),
                    None => builder.connect_grpc(),
                }
                .map_err(|source| RecordError::Open {
                    target: url.clone().unwrap_or_else(|| "the default viewer".into()),
                    source,
                })?;
                Ok(Recorder { stream, file: None })
            }
        }
    }

    /// Whether anything is recorded; check before expensive work such as a
    /// GPU readback.
    pub fn is_enabled(&self) -> bool {
        self.stream.is_enabled()
    }

    /// The underlying stream, for logging archetypes directly.
    pub fn stream(&self) -> &rerun::RecordingStream {
        &self.stream
    }

    /// Sets the position on a sequence timeline (`iteration`, `sample`).
    pub fn set_step(&self, timeline: &'static str, step: u64) {
        self.stream
            .set_time_sequence(timeline, i64::try_from(step).unwrap_or(i64::MAX));
    }

    /// Logs one scalar. Like every logging call here, a Rerun error is
    /// printed as a warning and otherwise ignored: a lost plot point must not
    /// stop a training run.
    pub fn scalar(&self, path: &str, value: f64) {
        if self.is_enabled() {
            self.log(path, &rerun::Scalars::single(value));
        }
    }

    /// Logs an archetype at `path`.
    pub fn log(&self, path: &str, what: &impl rerun::AsComponents) {
        if let Err(e) = self.stream.log(path, what) {
            eprintln!("warning: rerun: {path}: {e}");
        }
    }

    /// Logs an archetype at `path`, on no timeline.
    pub fn log_static(&self, path: &str, what: &impl rerun::AsComponents) {
        if let Err(e) = self.stream.log_static(path, what) {
            eprintln!("warning: rerun: {path}: {e}");
        }
    }

    /// The final file name, for file sinks.
    pub fn file(&self) -> Option<&Path> {
        self.file.as_ref().map(|(_, f)| f.as_path())
    }

    /// Flushes the stream, writes the file footer and renames the file into place.
    pub fn finish(self) -> Result<Option<PathBuf>, RecordError> {
        let Recorder { stream, file } = self;
        // Dropping the last handle writes the footer and closes the file.
        let flushed = stream.flush_blocking();
        drop(stream);
        let Some((tmp, path)) = file else {
            return Ok(None);
        };
        if let Err(e) = flushed {
            return Err(RecordError::Finish {
                path,
                source: std::io::Error::other(e.to_string()),
            });
        }
        std::fs::rename(&tmp, &path).map_err(|source| RecordError::Finish {
            path: path.clone(),
            source,
        })?;
        Ok(Some(path))
    }
}

fn temporary_name(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "recording.rrd".into());
    path.with_file_name(format!(".{name}.partial-{}", std::process::id()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_recording_appears_only_when_finished() {
        let dir = tempfile::tempdir().unwrap();
        // The folder does not exist yet: it is made.
        let path = dir.path().join("new/run.rrd");
        let rec = Recorder::open("silrrt-test", Some(&Sink::File(path.clone()))).unwrap();
        assert!(rec.is_enabled());
        rec.set_step("iteration", 1);
        rec.scalar("train/loss/x", 1.5);
        assert!(!path.exists(), "written under a temporary name first");
        assert_eq!(rec.finish().unwrap().as_deref(), Some(path.as_path()));
        let stats = readback::read_rrd(&path).unwrap();
        assert_eq!(stats.rows("train/loss/x"), 1);
        let leftovers: Vec<_> = std::fs::read_dir(dir.path().join("new")).unwrap().collect();
        assert_eq!(leftovers.len(), 1, "no temporary file left behind");
    }

    #[test]
    fn non_rrd_names_are_refused() {
        let err = Recorder::open("t", Some(&Sink::File("x.png".into())))
            .err()
            .unwrap();
        assert!(err.to_string().contains("x.png"));
    }

    #[test]
    fn disabled_recorder_is_free() {
        let rec = Recorder::disabled();
        assert!(!rec.is_enabled());
        rec.scalar("a", 1.0);
        assert_eq!(rec.finish().unwrap(), None);
    }
}
