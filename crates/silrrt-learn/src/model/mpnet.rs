//! MPNet (Qureshi et al. 2019), the baseline of the paper's tables: a
//! contractive autoencoder over the obstacles' interior points and a
//! planning MLP whose dropout stays on at inference, so repeated calls give
//! different next states (MPNet's stochastic replanning depends on that).
//!
//! A model folder `assets/models/<env>-mpnet/` holds `mpnet.json` (the
//! environment and the config), `mpnet.bpk` and `provenance.json`.

use super::features::Features;
use super::store::{ModelError, load_module, read_json, save_module};
use burn::nn::{Linear, LinearConfig, PRelu, PReluConfig};
use burn::prelude::*;
use burn::tensor::Distribution;
use serde::{Deserialize, Serialize};
use silrrt_core::generate::Env;
use std::path::{Path, PathBuf};

/// Hyper-parameters of MPNet. The autoencoder is narrower than MPNet's
/// (1000·d → 128 → 64 → 28 instead of 512 → 256 → 128) so that a shipped
/// model stays under 5 MB; its input layer dominates the size.
#[derive(Config, Debug, PartialEq)]
pub struct MpnetConfig {
    /// Coordinates per point (2 or 3).
    pub point_dim: usize,
    /// Interior points fed to the encoder.
    #[config(default = 1000)]
    pub points: usize,
    /// Features per configuration (as the sampler's tokens).
    pub token_dim: usize,
    /// Output size (the offset to the next configuration).
    pub out_dim: usize,
    /// Encoder hidden widths, input side first (the decoder mirrors them).
    #[config(default = "vec![128, 64]")]
    pub cae_hidden: Vec<usize>,
    /// Size of the obstacle encoding.
    #[config(default = 28)]
    pub latent: usize,
    /// Planner hidden widths.
    #[config(default = "vec![512, 384, 256, 128, 64]")]
    pub planner_hidden: Vec<usize>,
    /// Dropout probability in the planner's hidden layers (kept at inference).
    #[config(default = 0.5)]
    pub dropout: f64,
    /// Weight of the contractive penalty.
    #[config(default = 1e-3)]
    pub contractive: f64,
}

/// A stack of linear layers with PReLU between them.
#[derive(Module, Debug)]
pub struct Mlp {
    layers: Vec<Linear>,
    acts: Vec<PRelu>,
}

impl Mlp {
    fn new(sizes: &[usize], device: &Device) -> Self {
        let layers: Vec<Linear> = sizes
            .windows(2)
            .map(|w| LinearConfig::new(w[0], w[1]).init(device))
            .collect();
        let acts = (0..layers.len().saturating_sub(1))
            .map(|_| PReluConfig::new().init(device))
            .collect();
        Mlp { layers, acts }
    }

    /// Forward, with dropout `p` after each hidden activation (0 for none):
    /// from the given `masks` (one per hidden layer, already scaled), or
    /// else drawn on the device.
    fn forward(&self, mut x: Tensor<2>, p: f64, masks: Option<&[Tensor<2>]>) -> Tensor<2> {
        let n = self.layers.len();
        for (i, layer) in self.layers.iter().enumerate() {
            x = layer.forward(x);
            if i + 1 < n {
                x = self.acts[i].forward(x);
                match masks.and_then(|m| m.get(i)) {
                    Some(m) => x = x * m.clone(),
                    None if p > 0.0 => x = always_dropout(x, p),
                    None => {}
                }
            }
        }
        x
    }

    /// Output sizes of the hidden layers.
    fn hidden_sizes(&self) -> Vec<usize> {
        let n = self.layers.len();
        self.layers[..n.saturating_sub(1)]
            .iter()
            .map(|l| l.weight.dims()[1])
            .collect()
    }

    /// The weight of the last layer (the contractive penalty's Jacobian
    /// proxy, as in MPNet's code).
    fn last_weight(&self) -> Option<Tensor<2>> {
        self.layers.last().map(|l| l.weight.val())
    }
}

/// Dropout that is applied in training and inference alike.
fn always_dropout(x: Tensor<2>, p: f64) -> Tensor<2> {
    let keep = x.random_like(Distribution::Bernoulli(1.0 - p));
    x * keep / (1.0 - p)
}

/// The MPNet networks: encoder and decoder of the CAE, and the planner.
#[derive(Module, Debug)]
pub struct MpnetNet {
    encoder: Mlp,
    decoder: Mlp,
    planner: Mlp,
    dropout: f64,
    contractive: f64,
}

impl MpnetConfig {
    /// The config for an environment.
    pub fn for_env(env: Env) -> MpnetConfig {
        let robot = env.robot();
        MpnetConfig::new(
            Features::point_dim(&robot),
            Features::token_dim(&robot),
            Features::out_dim(&robot),
        )
    }

    /// A freshly initialised network.
    pub fn init(&self, device: &Device) -> MpnetNet {
        let input = self.points * self.point_dim;
        let mut enc = vec![input];
        enc.extend(&self.cae_hidden);
        enc.push(self.latent);
        let dec: Vec<usize> = enc.iter().rev().copied().collect();
        let mut plan = vec![self.latent + 2 * self.token_dim];
        plan.extend(&self.planner_hidden);
        plan.push(self.out_dim);
        MpnetNet {
            encoder: Mlp::new(&enc, device),
            decoder: Mlp::new(&dec, device),
            planner: Mlp::new(&plan, device),
            dropout: self.dropout,
            contractive: self.contractive,
        }
    }
}

impl MpnetNet {
    /// Encodes interior clouds `[W, points·dims]` to `[W, latent]`.
    pub fn encode(&self, cloud: Tensor<2>) -> Tensor<2> {
        self.encoder.forward(cloud, 0.0, None)
    }

    /// The CAE loss of clouds `[W, points·dims]`: reconstruction MSE plus the
    /// contractive penalty.
    pub fn cae_loss(&self, cloud: Tensor<2>) -> Tensor<1> {
        let z = self.encode(cloud.clone());
        let back = self.decoder.forward(z, 0.0, None);
        let mse = (back - cloud).powf_scalar(2.0).mean();
        match self.encoder.last_weight() {
            Some(w) => mse + w.powf_scalar(2.0).sum().mul_scalar(self.contractive),
            None => mse,
        }
    }

    /// The next-step offsets `[B, out_dim]` from encodings `[B, latent]`,
    /// current tokens and goal tokens `[B, token_dim]`. Dropout is on, with
    /// masks drawn on the device.
    pub fn step(&self, z: Tensor<2>, current: Tensor<2>, goal: Tensor<2>) -> Tensor<2> {
        self.step_masked(z, current, goal, None)
    }

    /// [`step`](Self::step) with given dropout masks (see
    /// [`dropout_masks`](Self::dropout_masks)), so that a plan's randomness
    /// comes from its own seeded generator.
    pub fn step_masked(
        &self,
        z: Tensor<2>,
        current: Tensor<2>,
        goal: Tensor<2>,
        masks: Option<Vec<Tensor<2>>>,
    ) -> Tensor<2> {
        self.planner.forward(
            Tensor::cat(vec![z, current, goal], 1),
            self.dropout,
            masks.as_deref(),
        )
    }

    /// Dropout masks for a batch of `batch` planner calls: 0 with
    /// probability p, else 1/(1−p), drawn from `rng`.
    pub fn dropout_masks(
        &self,
        batch: usize,
        rng: &mut rand_chacha::ChaCha8Rng,
        device: &Device,
    ) -> Vec<Tensor<2>> {
        use rand::RngExt;
        let keep = 1.0 - self.dropout;
        self.planner
            .hidden_sizes()
            .into_iter()
            .map(|n| {
                let v: Vec<f32> = (0..batch * n)
                    .map(|_| {
                        if rng.random::<f64>() < keep {
                            (1.0 / keep) as f32
                        } else {
                            0.0
                        }
                    })
                    .collect();
                Tensor::from_data(TensorData::new(v, [batch, n]), device)
            })
            .collect()
    }
}

/// `mpnet.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MpnetMeta {
    /// Always `"silrrt-mpnet"`.
    pub format: String,
    /// The environment.
    pub env: Env,
    /// The networks' config.
    pub config: MpnetConfig,
}

/// The format tag of `mpnet.json`.
pub const MPNET_FORMAT: &str = "silrrt-mpnet";

/// A loaded MPNet model.
#[derive(Debug)]
pub struct Mpnet {
    /// What the folder says.
    pub meta: MpnetMeta,
    /// The networks.
    pub net: MpnetNet,
    /// Where it was loaded from.
    pub dir: PathBuf,
}

impl Mpnet {
    /// A fresh model for `env`.
    pub fn init(env: Env, device: &Device) -> Mpnet {
        let config = MpnetConfig::for_env(env);
        Mpnet {
            net: config.init(device),
            meta: MpnetMeta {
                format: MPNET_FORMAT.into(),
                env,
                config,
            },
            dir: PathBuf::new(),
        }
    }

    /// Loads a model folder.
    pub fn load(dir: impl AsRef<Path>, device: &Device) -> Result<Mpnet, ModelError> {
        let dir = dir.as_ref().to_path_buf();
        let p = dir.join("mpnet.json");
        let meta: MpnetMeta = read_json(&p)?;
        let expected = MpnetConfig::for_env(meta.env);
        if meta.format != MPNET_FORMAT
            || meta.config.point_dim != expected.point_dim
            || meta.config.token_dim != expected.token_dim
            || meta.config.out_dim != expected.out_dim
        {
            return Err(ModelError::Meta {
                path: p.display().to_string(),
                message: format!(
                    "not an MPNet model for `{}` (format or sizes differ)",
                    meta.env.name()
                ),
            });
        }
        let net = load_module(meta.config.init(device), &dir.join("mpnet.bpk"), "mpnet")?;
        Ok(Mpnet { meta, net, dir })
    }

    /// Saves `mpnet.json` and `mpnet.bpk` into `dir`, each atomically.
    pub fn save(&self, dir: impl AsRef<Path>) -> Result<(), ModelError> {
        let dir = dir.as_ref();
        let p = dir.join("mpnet.json");
        silrrt_core::io::write_json_atomic(&p, &self.meta).map_err(|error| ModelError::Io {
            path: p.display().to_string(),
            error,
        })?;
        save_module(self.net.clone(), &dir.join("mpnet.bpk"))
    }
}
