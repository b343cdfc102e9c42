//! Saving and loading a model folder, with errors that name the file.

use super::{EstimatorConfig, EstimatorNet, Features, SamplerConfig, SamplerNet};
use burn::module::Module;
use burn::store::ModuleRecord;
use burn::tensor::{Bytes, Device};
use serde::{Deserialize, Serialize};
use silrrt_core::generate::Env;
use silrrt_core::io::write_atomic;
use std::path::{Path, PathBuf};

/// The format tag of `model.json`.
pub const MODEL_FORMAT: &str = "silrrt-model";

/// The most mixture components a `model.json` may ask for.
pub const MAX_COMPONENTS: usize = 32;
/// The most local surface points a `model.json` may ask for.
pub const MAX_LOCAL_POINTS: usize = 256;
/// The most causal blocks a sampler's decoder may have (the paper's has
/// two): a bound that keeps a corrupt `model.json` from asking for a huge
/// network.
pub const MAX_DECODER_BLOCKS: usize = 8;
/// The most branch nodes a sampler's decoder may read (the paper's reads
/// five): the same kind of bound, on the rows of each draw.
pub const MAX_CONTEXT_NODES: usize = 32;

/// The widest sampler a model may have (the paper's is 64): the same kind
/// of bound.
pub const MAX_WIDTH: usize = 512;
/// The most latent tokens an encoder may have (the paper's has 32), and the
/// most blocks of any other stack (encoder, estimator tokens): the same
/// kind of bound.
pub const MAX_LATENTS: usize = 1024;
/// See [`MAX_LATENTS`].
pub const MAX_BLOCKS: usize = 8;

/// `"{name} must be {lo}–{hi}, got {value}"` when `value` is outside
/// `range`: the one wording of a size bound, for `model.json`'s fields
/// (`name` the field) and for `silrrt train`'s flags (`name` the flag).
pub fn range_problem(
    name: &str,
    value: usize,
    range: std::ops::RangeInclusive<usize>,
) -> Option<String> {
    (!range.contains(&value)).then(|| {
        format!(
            "{name} must be {}–{}, got {value}",
            range.start(),
            range.end()
        )
    })
}

/// What is wrong with a sampler width of `width` over `heads` attention
/// heads, if anything: it must be 1–[`MAX_WIDTH`] and split evenly into
/// the heads (burn's attention needs that). The message names the field
/// (`width …`), for `model.json` and for `--width`.
pub fn width_problem(width: usize, heads: usize) -> Option<String> {
    if !(1..=MAX_WIDTH).contains(&width) {
        Some(format!("width must be 1–{MAX_WIDTH}, got {width}"))
    } else if heads == 0 || !width.is_multiple_of(heads) {
        Some(format!(
            "width must be a multiple of the {heads} attention heads, got {width}"
        ))
    } else {
        None
    }
}

/// `model.json`: what a model folder holds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelMeta {
    /// Always [`MODEL_FORMAT`].
    pub format: String,
    /// Layout version.
    pub version: u32,
    /// The environment the model was trained for.
    pub env: Env,
    /// The sampler's hyper-parameters (`components`, `local_points`,
    /// `local_attention` and `late_positions`, added later, read as the
    /// paper's 1, 0 and `false`, and as the first `Separate` design, when
    /// absent).
    #[serde(deserialize_with = "sampler_config_with_defaults")]
    pub sampler: SamplerConfig,
    /// The estimator's hyper-parameters.
    pub estimator: EstimatorConfig,
}

/// Reads a sampler config, filling the fields that models written before
/// them lack with their defaults (burn's `Config` derive has no serde
/// defaults of its own).
fn sampler_config_with_defaults<'de, D>(de: D) -> Result<SamplerConfig, D::Error>
where
    D: serde::Deserializer<'de>,
{
    let mut value = serde_json::Value::deserialize(de)?;
    if let Some(map) = value.as_object_mut() {
        map.entry("components").or_insert(1.into());
        map.entry("local_points").or_insert(0.into());
        // Local-points models from before the joint design had a block of
        // their own for the points.
        map.entry("local_attention").or_insert("Separate".into());
        map.entry("late_positions").or_insert(false.into());
    }
    serde_json::from_value(value).map_err(serde::de::Error::custom)
}

impl ModelMeta {
    /// The default (docs/protocol.md §5) configuration for an environment.
    pub fn for_env(env: Env) -> ModelMeta {
        let robot = env.robot();
        let pd = Features::point_dim(&robot);
        let td = Features::token_dim(&robot);
        ModelMeta {
            format: MODEL_FORMAT.to_string(),
            version: 1,
            env,
            sampler: SamplerConfig::new(pd, td, Features::out_dim(&robot)),
            estimator: EstimatorConfig::new(pd, td),
        }
    }
}

/// Why a model could not be loaded or saved.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// Reading or writing failed.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: String,
        /// The error.
        error: std::io::Error,
    },
    /// `model.json` is malformed.
    #[error("{path}: {message}")]
    Meta {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// A weights file is truncated, corrupt or does not fit the config.
    #[error("{path}: not a valid {what} record: {message}")]
    Weights {
        /// The file.
        path: String,
        /// "sampler" or "estimator".
        what: &'static str,
        /// burn's message.
        message: String,
    },
    /// The model was trained for another environment.
    #[error(
        "{path}: the model is for the `{model}` environment, the scene's robot needs `{scene}`"
    )]
    WrongEnv {
        /// The model folder.
        path: String,
        /// The model's environment.
        model: &'static str,
        /// The scene's.
        scene: &'static str,
    },
}

impl ModelMeta {
    /// Reads and checks a model folder's `model.json` (format, the sizes of
    /// its environment, the bounds of its hyper-parameters), without its
    /// weights: what a command needs to know what a model is.
    pub fn read(dir: &Path) -> Result<ModelMeta, ModelError> {
        let meta_path = dir.join("model.json");
        let meta: ModelMeta = read_json(&meta_path)?;
        let refuse = |message: String| ModelError::Meta {
            path: meta_path.display().to_string(),
            message,
        };
        if meta.format != MODEL_FORMAT {
            return Err(refuse(format!(
                "format: expected {MODEL_FORMAT:?}, got {:?}",
                meta.format
            )));
        }
        let expected = ModelMeta::for_env(meta.env);
        let dims_ok = meta.sampler.point_dim == expected.sampler.point_dim
            && meta.sampler.token_dim == expected.sampler.token_dim
            && meta.sampler.out_dim == expected.sampler.out_dim
            && meta.estimator.point_dim == expected.estimator.point_dim
            && meta.estimator.token_dim == expected.estimator.token_dim;
        if !dims_ok {
            return Err(refuse(format!(
                "input/output sizes do not match the `{}` environment",
                meta.env.name()
            )));
        }
        let s = &meta.sampler;
        let bad = range_problem("sampler.components", s.components, 1..=MAX_COMPONENTS)
            .or_else(|| range_problem("sampler.local_points", s.local_points, 0..=MAX_LOCAL_POINTS))
            .or_else(|| {
                range_problem(
                    "sampler.decoder_blocks",
                    s.decoder_blocks,
                    1..=MAX_DECODER_BLOCKS,
                )
            })
            .or_else(|| {
                range_problem(
                    "sampler.context_nodes",
                    s.context_nodes,
                    1..=MAX_CONTEXT_NODES,
                )
            })
            .or_else(|| width_problem(s.width, s.heads).map(|m| format!("sampler.{m}")))
            .or_else(|| range_problem("sampler.latents", s.latents, 1..=MAX_LATENTS))
            .or_else(|| {
                range_problem(
                    "sampler.encoder_blocks",
                    s.encoder_blocks,
                    1..=MAX_BLOCKS,
                )
            })
            .or_else(|| {
                let finite = s.log_std_min.is_finite() && s.log_std_max.is_finite();
                (!(finite && s.log_std_min < s.log_std_max)).then(|| {
                    format!(
                        "sampler.log_std_min must be below sampler.log_std_max, both finite, got {} and {}",
                        s.log_std_min, s.log_std_max
                    )
                })
            })
            .or_else(|| {
                let e = &meta.estimator;
                width_problem(e.width, e.heads)
                    .map(|m| format!("estimator.{m}"))
                    .or_else(|| range_problem("estimator.latents", e.latents, 1..=MAX_LATENTS))
                    .or_else(|| {
                        range_problem(
                            "estimator.encoder_blocks",
                            e.encoder_blocks,
                            1..=MAX_BLOCKS,
                        )
                    })
                    .or_else(|| {
                        range_problem("estimator.token_blocks", e.token_blocks, 1..=MAX_BLOCKS)
                    })
            });
        match bad {
            Some(message) => Err(refuse(message)),
            None => Ok(meta),
        }
    }
}

/// A loaded sampler and estimator.
#[derive(Debug)]
pub struct Models {
    /// What they are.
    pub meta: ModelMeta,
    /// The sampler.
    pub sampler: SamplerNet,
    /// The estimator.
    pub estimator: EstimatorNet,
    /// The folder they came from.
    pub dir: PathBuf,
}

/// Reads a JSON file of a model folder, naming the file and, on a bad
/// value, its JSON path: `model.json` and `mpnet.json` both.
pub(crate) fn read_json<T: serde::de::DeserializeOwned>(path: &Path) -> Result<T, ModelError> {
    let text = std::fs::read_to_string(path).map_err(io(path))?;
    let de = &mut serde_json::Deserializer::from_str(&text);
    serde_path_to_error::deserialize(de).map_err(|e| ModelError::Meta {
        path: path.display().to_string(),
        message: format!("{}: {}", e.path(), e.inner()),
    })
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ModelError + '_ {
    move |error| ModelError::Io {
        path: path.display().to_string(),
        error,
    }
}

/// Serialises a module's record to burnpack bytes and writes them atomically.
pub fn save_module<M: Module>(module: M, path: &Path) -> Result<(), ModelError> {
    let bytes = module
        .into_record()
        .into_bytes()
        .map_err(|e| ModelError::Weights {
            path: path.display().to_string(),
            what: "module",
            message: e.to_string(),
        })?;
    write_atomic(path, &bytes).map_err(io(path))
}

/// Reads a module's weights from a burnpack file into `module`.
pub fn load_module<M: Module>(module: M, path: &Path, what: &'static str) -> Result<M, ModelError> {
    let bytes = std::fs::read(path).map_err(io(path))?;
    let bad = |message: String| ModelError::Weights {
        path: path.display().to_string(),
        what,
        message,
    };
    // burnpack parsing of hostile bytes is not guaranteed to be panic-free;
    // a panic there is turned into the same error as a parse failure.
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        let record = ModuleRecord::from_bytes(Bytes::from_bytes_vec(bytes))?;
        module.try_load_record(record)
    }));
    match result {
        Ok(Ok(m)) => Ok(m),
        Ok(Err(e)) => Err(bad(e.to_string())),
        Err(_) => Err(bad("the file could not be parsed".to_string())),
    }
}

impl Models {
    /// Fresh, untrained models for `meta`.
    pub fn init(meta: ModelMeta, device: &Device) -> Models {
        Models {
            sampler: meta.sampler.init(device),
            estimator: meta.estimator.init(device),
            meta,
            dir: PathBuf::new(),
        }
    }

    /// Loads a model folder onto `device`.
    pub fn load(dir: impl AsRef<Path>, device: &Device) -> Result<Models, ModelError> {
        let meta = ModelMeta::read(dir.as_ref())?;
        Models::load_as(dir, meta, device)
    }

    /// Loads a model folder's weights into the networks of `meta` instead of
    /// its own `model.json`: for fine-tuning with a setting that leaves the
    /// weights' shapes alone (how many local points the decoder reads). A
    /// `meta` whose shapes differ fails as a corrupt weight file would.
    pub fn load_as(
        dir: impl AsRef<Path>,
        meta: ModelMeta,
        device: &Device,
    ) -> Result<Models, ModelError> {
        let dir = dir.as_ref().to_path_buf();
        let sampler = load_module(
            meta.sampler.init(device),
            &dir.join("sampler.bpk"),
            "sampler",
        )?;
        let estimator = load_module(
            meta.estimator.init(device),
            &dir.join("estimator.bpk"),
            "estimator",
        )?;
        Ok(Models {
            meta,
            sampler,
            estimator,
            dir,
        })
    }

    /// Saves `model.json` and both weight files into `dir`, atomically each.
    pub fn save(&self, dir: impl AsRef<Path>) -> Result<(), ModelError> {
        let dir = dir.as_ref();
        let meta_path = dir.join("model.json");
        silrrt_core::io::write_json_atomic(&meta_path, &self.meta).map_err(io(&meta_path))?;
        save_module(self.sampler.clone(), &dir.join("sampler.bpk"))?;
        save_module(self.estimator.clone(), &dir.join("estimator.bpk"))
    }

    /// Checks that the model fits a scene's robot.
    pub fn check_env(&self, robot: &silrrt_core::robot::Robot) -> Result<(), ModelError> {
        let scene = Env::of_robot(robot);
        if scene == self.meta.env {
            Ok(())
        } else {
            Err(ModelError::WrongEnv {
                path: self.dir.display().to_string(),
                model: self.meta.env.name(),
                scene: scene.name(),
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_json_written_before_the_head_options_reads_as_the_papers_network() {
        let mut v = serde_json::to_value(ModelMeta::for_env(Env::TwoD)).unwrap();
        let sampler = v["sampler"].as_object_mut().unwrap();
        assert!(sampler.remove("components").is_some());
        assert!(sampler.remove("local_points").is_some());
        assert!(sampler.remove("local_attention").is_some());
        let meta: ModelMeta = serde_json::from_value(v).unwrap();
        assert_eq!(meta.sampler.components, 1);
        assert_eq!(meta.sampler.local_points, 0);
        assert_eq!(meta.sampler.head_name(), "gaussian");
        assert_eq!(
            meta.sampler.local_attention,
            crate::model::sampler_net::LocalAttention::Separate
        );
    }

    #[test]
    fn absurd_head_options_are_refused_by_name() {
        let dev = Device::flex();
        let dir = tempfile::tempdir().unwrap();
        let meta = ModelMeta::for_env(Env::TwoD);
        Models::init(meta.clone(), &dev).save(dir.path()).unwrap();
        /// The field a spoiled config names, and how it is spoiled.
        type Case = (&'static str, fn(&mut SamplerConfig));
        let cases: [Case; 9] = [
            ("sampler.components", |s| s.components = 0),
            ("sampler.width", |s| s.width = 0),
            ("sampler.width", |s| s.width = 66),
            ("sampler.width", |s| s.width = MAX_WIDTH + 4),
            ("sampler.local_points", |s| {
                s.local_points = MAX_LOCAL_POINTS + 1
            }),
            ("sampler.decoder_blocks", |s| s.decoder_blocks = 0),
            ("sampler.decoder_blocks", |s| {
                s.decoder_blocks = MAX_DECODER_BLOCKS + 1
            }),
            ("sampler.context_nodes", |s| s.context_nodes = 0),
            ("sampler.context_nodes", |s| {
                s.context_nodes = MAX_CONTEXT_NODES + 1
            }),
        ];
        for (field, spoil) in cases {
            let mut bad = meta.clone();
            spoil(&mut bad.sampler);
            silrrt_core::io::write_json_atomic(&dir.path().join("model.json"), &bad).unwrap();
            let e = Models::load(dir.path(), &dev).unwrap_err().to_string();
            assert!(e.contains("model.json") && e.contains(field), "{e}");
        }
    }

    #[test]
    fn weights_load_into_another_count_of_local_points_but_not_another_width() {
        let dev = Device::flex();
        let dir = tempfile::tempdir().unwrap();
        let mut meta = ModelMeta::for_env(Env::TwoD);
        meta.sampler.local_points = 16;
        Models::init(meta.clone(), &dev).save(dir.path()).unwrap();
        let mut fewer = meta.clone();
        fewer.sampler.local_points = 4;
        let m = Models::load_as(dir.path(), fewer, &dev).unwrap();
        assert_eq!(m.sampler.local_points(), 4);
        let mut narrower = meta;
        narrower.sampler.width = 32;
        let e = Models::load_as(dir.path(), narrower, &dev)
            .map(|_| ())
            .expect_err("a width the weights do not have")
            .to_string();
        assert!(e.contains("sampler.bpk"), "{e}");
    }
}
