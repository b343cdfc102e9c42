//! The sampler network: the Perceiver encoder, then a Perceiver-IO causal
//! decoder over the target token and the last nodes of the tree's branch,
//! with two MLP heads for the mean and log-std of a diagonal Gaussian over
//! the (scaled) offset from the newest node to the next configuration.

use super::blocks::{CrossBlock, SelfBlock};
use super::encoder::PerceiverEncoder;
use burn::module::Param;
use burn::nn::attention::generate_autoregressive_mask;
use burn::nn::{Gelu, LayerNorm, LayerNormConfig, Linear, LinearConfig};
use burn::prelude::*;
use burn::tensor::Distribution;

/// Hyper-parameters of the sampler (defaults from docs/protocol.md §5).
#[derive(Config, Debug, PartialEq)]
pub struct SamplerConfig {
    /// Coordinates per workspace point (2 or 3).
    pub point_dim: usize,
    /// Features per configuration token.
    pub token_dim: usize,
    /// Configuration dimension of the output Gaussian.
    pub out_dim: usize,
    /// Encoder latents.
    #[config(default = 32)]
    pub latents: usize,
    /// Model width.
    #[config(default = 64)]
    pub width: usize,
    /// Attention heads.
    #[config(default = 4)]
    pub heads: usize,
    /// Self-attention blocks in the encoder.
    #[config(default = 2)]
    pub encoder_blocks: usize,
    /// Causal self-attention blocks in the decoder.
    #[config(default = 2)]
    pub decoder_blocks: usize,
    /// Branch nodes in the context (plus one target token).
    #[config(default = 5)]
    pub context_nodes: usize,
    /// Lower clamp of the log-std.
    #[config(default = -5.0)]
    pub log_std_min: f64,
    /// Upper clamp of the log-std.
    #[config(default = 1.0)]
    pub log_std_max: f64,
}

impl SamplerConfig {
    /// A freshly initialised network.
    pub fn init(&self, device: &Device) -> SamplerNet {
        let w = self.width;
        let head = |out| {
            (
                LinearConfig::new(w, w).init(device),
                LinearConfig::new(w, out).init(device),
            )
        };
        let (mean1, mean2) = head(self.out_dim);
        let (std1, std2) = head(self.out_dim);
        SamplerNet {
            encoder: PerceiverEncoder::new(
                self.point_dim,
                self.latents,
                w,
                self.heads,
                self.encoder_blocks,
                device,
            ),
            token_embed: LinearConfig::new(self.token_dim, w).init(device),
            position: Param::from_tensor(Tensor::random(
                [self.context_nodes + 1, w],
                Distribution::Normal(0.0, 0.1),
                device,
            )),
            cross: CrossBlock::new(w, self.heads, device),
            blocks: (0..self.decoder_blocks)
                .map(|_| SelfBlock::new(w, self.heads, device))
                .collect(),
            norm: LayerNormConfig::new(w).init(device),
            mean1,
            mean2,
            std1,
            std2,
            act: Gelu::new(),
            log_std_min: self.log_std_min,
            log_std_max: self.log_std_max,
        }
    }
}

/// The sampler network.
#[derive(Module, Debug)]
pub struct SamplerNet {
    encoder: PerceiverEncoder,
    token_embed: Linear,
    position: Param<Tensor<2>>,
    cross: CrossBlock,
    blocks: Vec<SelfBlock>,
    norm: LayerNorm,
    mean1: Linear,
    mean2: Linear,
    std1: Linear,
    std2: Linear,
    act: Gelu,
    log_std_min: f64,
    log_std_max: f64,
}

impl SamplerNet {
    /// Encodes point clouds `[W, N, point_dim]` into latents `[W, L, width]`.
    pub fn encode(&self, points: Tensor<3>) -> Tensor<3> {
        self.encoder.forward(points)
    }

    /// Decodes a batch. `latents: [B, L, width]`; `tokens: [B, T, token_dim]`
    /// with the target first and the branch nodes after it (oldest first,
    /// padded at the end); `readout: [B, T, 1]` one-hot at the newest node.
    /// Returns the mean and log-std, each `[B, out_dim]`.
    pub fn decode(
        &self,
        latents: Tensor<3>,
        tokens: Tensor<3>,
        readout: Tensor<3>,
    ) -> (Tensor<2>, Tensor<2>) {
        let [b, t, _] = tokens.dims();
        let pos = self.position.val().narrow(0, 0, t).unsqueeze::<3>();
        let mut x = self.token_embed.forward(tokens) + pos;
        x = self.cross.forward(x, latents);
        let mask = generate_autoregressive_mask(b, t, &x.device());
        for blk in &self.blocks {
            x = blk.forward(x, Some(mask.clone()));
        }
        let x = self.norm.forward(x);
        let h = (x * readout).sum_dim(1).squeeze_dim::<2>(1);
        let mean = self
            .mean2
            .forward(self.act.forward(self.mean1.forward(h.clone())));
        let log_std = self
            .std2
            .forward(self.act.forward(self.std1.forward(h)))
            .clamp(self.log_std_min, self.log_std_max);
        (mean, log_std)
    }
}

/// The negative log-likelihood of `target` under the diagonal Gaussian,
/// per batch element: `0.5 Σ ((x-μ)/σ)² + Σ log σ + d/2 log 2π`. Shape `[B]`.
pub fn gaussian_nll(mean: Tensor<2>, log_std: Tensor<2>, target: Tensor<2>) -> Tensor<1> {
    let [_, d] = mean.dims();
    let z = (target - mean) / log_std.clone().exp();
    let per = z.powf_scalar(2.0).mul_scalar(0.5) + log_std;
    per.sum_dim(1)
        .squeeze_dim::<1>(1)
        .add_scalar(0.5 * d as f64 * (2.0 * std::f64::consts::PI).ln())
}

/// The entropy of the diagonal Gaussian per batch element: `Σ log σ + d/2 (1 + log 2π)`.
pub fn gaussian_entropy(log_std: Tensor<2>) -> Tensor<1> {
    let [_, d] = log_std.dims();
    log_std
        .sum_dim(1)
        .squeeze_dim::<1>(1)
        .add_scalar(0.5 * d as f64 * (1.0 + (2.0 * std::f64::consts::PI).ln()))
}
