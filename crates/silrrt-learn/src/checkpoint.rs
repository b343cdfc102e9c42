//! Checkpoints of a training run, shared by `train`, `wsil` and
//! `train-mpnet`, so that a killed run resumes where it stopped.
//!
//! A checkpoint is the folder `<out>/checkpoint`:
//! - one burnpack file per network and per Adam state ([`Checkpoint::save_module`],
//!   [`Checkpoint::save_optimizer`]), and any JSON the run needs (WSIL's
//!   buffer, [`Checkpoint::save_json`]);
//! - `state.json`, a [`RunState`]: the iteration, the random stream's
//!   position, the options and the data's checksum. It is written last
//!   ([`Checkpoint::commit`]), so a folder without it is incomplete and is
//!   not resumed.
//!
//! Every file is written to a temporary name and renamed into place.

use crate::model::ModelError;
use crate::model::store::{load_module, save_module};
use burn::module::Module;
use burn::optim::ModuleOptimizer;
use burn::tensor::Bytes;
use rand_chacha::ChaCha8Rng;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where a run stands, with its options `O` and the run's own fields `X`
/// (flattened into the same JSON object).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunState<O, X> {
    /// Iterations done.
    pub iteration: usize,
    /// The random stream's word position (a `u128`, as text).
    pub rng_word_pos: String,
    /// The run's options; a resume needs the same.
    pub options: O,
    /// SHA-256 of the data set folder; a resume needs the same.
    pub data_checksum: String,
    /// Wall time spent before this checkpoint, seconds.
    pub elapsed_s: f64,
    /// What else the run keeps.
    #[serde(flatten)]
    pub extra: X,
}

impl<O, X> RunState<O, X> {
    /// The state after `iteration` iterations, with `rng`'s position.
    pub fn new(
        iteration: usize,
        rng: &ChaCha8Rng,
        options: O,
        data_checksum: String,
        elapsed_s: f64,
        extra: X,
    ) -> RunState<O, X> {
        RunState {
            iteration,
            rng_word_pos: rng.get_word_pos().to_string(),
            options,
            data_checksum,
            elapsed_s,
            extra,
        }
    }

    /// Moves `rng` to the saved position (left alone if the text is bad).
    pub fn restore_rng(&self, rng: &mut ChaCha8Rng) {
        if let Ok(pos) = self.rng_word_pos.parse::<u128>() {
            rng.set_word_pos(pos);
        }
    }
}

/// The checkpoint folder of one run.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    dir: PathBuf,
}

impl Checkpoint {
    /// The checkpoint of the run writing the model folder `out`.
    pub fn of_run(out: &Path) -> Checkpoint {
        Checkpoint {
            dir: out.join("checkpoint"),
        }
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn file(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    /// The complete checkpoint's state, if there is one that parses as `S`.
    pub fn state<S: DeserializeOwned>(&self) -> Option<S> {
        let text = std::fs::read_to_string(self.file("state.json")).ok()?;
        serde_json::from_str(&text).ok()
    }

    /// Writes a network's weights as `<name>.bpk`.
    pub fn save_module<M: Module>(&self, name: &str, module: &M) -> Result<(), ModelError> {
        save_module(module.clone(), &self.file(&format!("{name}.bpk")))
    }

    /// Reads `<name>.bpk` into `module`.
    pub fn load_module<M: Module>(&self, name: &'static str, module: M) -> Result<M, ModelError> {
        load_module(module, &self.file(&format!("{name}.bpk")), name)
    }

    /// Writes an optimiser's state (Adam moments) as `<name>-adam.bpk`.
    pub fn save_optimizer(&self, name: &str, opt: &ModuleOptimizer) -> Result<(), ModelError> {
        let path = self.file(&format!("{name}-adam.bpk"));
        let bytes = opt.into_bytes().map_err(|e| ModelError::Weights {
            path: path.display().to_string(),
            what: "optimizer",
            message: e.to_string(),
        })?;
        silrrt_core::io::write_atomic(&path, &bytes).map_err(|error| io_error(&path, error))
    }

    /// Reads `<name>-adam.bpk` into `opt`.
    pub fn load_optimizer(
        &self,
        name: &str,
        opt: ModuleOptimizer,
    ) -> Result<ModuleOptimizer, ModelError> {
        let path = self.file(&format!("{name}-adam.bpk"));
        let bytes = std::fs::read(&path).map_err(|error| io_error(&path, error))?;
        opt.from_bytes(Bytes::from_bytes_vec(bytes))
            .map_err(|e| ModelError::Weights {
                path: path.display().to_string(),
                what: "optimizer",
                message: e.to_string(),
            })
    }

    /// Writes `value` as `<name>.json`.
    pub fn save_json<T: Serialize>(&self, name: &str, value: &T) -> Result<(), ModelError> {
        let path = self.file(&format!("{name}.json"));
        silrrt_core::io::write_json_atomic(&path, value).map_err(|error| io_error(&path, error))
    }

    /// Reads `<name>.json`.
    pub fn load_json<T: DeserializeOwned>(&self, name: &str) -> Result<T, ModelError> {
        let path = self.file(&format!("{name}.json"));
        let text = std::fs::read_to_string(&path).map_err(|error| io_error(&path, error))?;
        serde_json::from_str(&text).map_err(|e| ModelError::Meta {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }

    /// Marks the checkpoint complete by writing its state, after every
    /// other file.
    pub fn commit<S: Serialize>(&self, state: &S) -> Result<(), ModelError> {
        self.save_json("state", state)
    }

    /// Removes the checkpoint once the run has written its model.
    pub fn remove(&self) {
        // A checkpoint that cannot be removed only costs disk space; the
        // finished model is already in place.
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn io_error(path: &Path, error: std::io::Error) -> ModelError {
    ModelError::Io {
        path: path.display().to_string(),
        error,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
    struct Extra {
        loss: f64,
    }

    #[test]
    fn a_committed_state_round_trips_with_the_rng_position() {
        let dir = tempfile::tempdir().unwrap();
        let ck = Checkpoint::of_run(dir.path());
        assert!(ck.state::<RunState<u32, Extra>>().is_none());
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let _ = rng.next_u64();
        let state = RunState::new(7, &rng, 42u32, "abc".into(), 1.5, Extra { loss: 0.25 });
        ck.commit(&state).unwrap();
        let back: RunState<u32, Extra> = ck.state().unwrap();
        assert_eq!(back, state);
        let mut other = ChaCha8Rng::seed_from_u64(3);
        back.restore_rng(&mut other);
        assert_eq!(other.next_u64(), rng.next_u64());
        // The run's own fields sit beside the common ones.
        let text = std::fs::read_to_string(ck.dir().join("state.json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["loss"], 0.25);
        assert_eq!(v["iteration"], 7);
        ck.remove();
        assert!(!ck.dir().exists());
    }

    #[test]
    fn a_missing_or_corrupt_file_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let ck = Checkpoint::of_run(dir.path());
        let e = ck.load_json::<Vec<u8>>("buffer").unwrap_err().to_string();
        assert!(e.contains("buffer.json"), "{e}");
        std::fs::create_dir_all(ck.dir()).unwrap();
        std::fs::write(ck.dir().join("buffer.json"), "{not json").unwrap();
        let e = ck.load_json::<Vec<u8>>("buffer").unwrap_err().to_string();
        assert!(e.contains("buffer.json"), "{e}");
        std::fs::write(ck.dir().join("sampler-adam.bpk"), b"garbage").unwrap();
        let opt = burn::optim::AdamConfig::new().init();
        let Err(e) = ck.load_optimizer("sampler", opt) else {
            panic!("a corrupt optimizer state loaded");
        };
        let e = e.to_string();
        assert!(e.contains("sampler-adam.bpk"), "{e}");
    }
}
