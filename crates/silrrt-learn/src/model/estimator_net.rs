//! The path-length estimator: its own Perceiver encoder, then start and goal
//! tokens attending to the latents, pooled into an MLP that predicts the cost.

use super::blocks::{CrossBlock, SelfBlock};
use super::encoder::PerceiverEncoder;
use burn::module::Param;
use burn::nn::{Gelu, LayerNorm, LayerNormConfig, Linear, LinearConfig};
use burn::prelude::*;
use burn::tensor::Distribution;

/// Costs are predicted in units of this many distance units.
pub const COST_SCALE: f64 = 32.0;

/// Hyper-parameters of the estimator.
#[derive(Config, Debug, PartialEq)]
pub struct EstimatorConfig {
    /// Coordinates per workspace point.
    pub point_dim: usize,
    /// Features per configuration token.
    pub token_dim: usize,
    /// Encoder latents.
    #[config(default = 32)]
    pub latents: usize,
    /// Model width.
    #[config(default = 64)]
    pub width: usize,
    /// Attention heads.
    #[config(default = 4)]
    pub heads: usize,
    /// Encoder self-attention blocks.
    #[config(default = 2)]
    pub encoder_blocks: usize,
    /// Token self-attention blocks.
    #[config(default = 1)]
    pub token_blocks: usize,
}

impl EstimatorConfig {
    /// A freshly initialised network.
    pub fn init(&self, device: &Device) -> EstimatorNet {
        let w = self.width;
        EstimatorNet {
            encoder: PerceiverEncoder::new(
                self.point_dim,
                self.latents,
                w,
                self.heads,
                self.encoder_blocks,
                device,
            ),
            token_embed: LinearConfig::new(self.token_dim, w).init(device),
            role: Param::from_tensor(Tensor::random(
                [2, w],
                Distribution::Normal(0.0, 0.1),
                device,
            )),
            cross: CrossBlock::new(w, self.heads, device),
            blocks: (0..self.token_blocks)
                .map(|_| SelfBlock::new(w, self.heads, device))
                .collect(),
            norm: LayerNormConfig::new(w).init(device),
            head1: LinearConfig::new(w, w).init(device),
            head2: LinearConfig::new(w, 1).init(device),
            act: Gelu::new(),
        }
    }
}

/// The estimator network.
#[derive(Module, Debug)]
pub struct EstimatorNet {
    encoder: PerceiverEncoder,
    token_embed: Linear,
    role: Param<Tensor<2>>,
    cross: CrossBlock,
    blocks: Vec<SelfBlock>,
    norm: LayerNorm,
    head1: Linear,
    head2: Linear,
    act: Gelu,
}

impl EstimatorNet {
    /// Encodes point clouds `[W, N, point_dim]` into latents.
    pub fn encode(&self, points: Tensor<3>) -> Tensor<3> {
        self.encoder.forward(points)
    }

    /// `latents: [B, L, width]`, `tokens: [B, 2, token_dim]` (start, goal) to
    /// the predicted cost `[B]`, in distance units.
    pub fn predict(&self, latents: Tensor<3>, tokens: Tensor<3>) -> Tensor<1> {
        let mut x = self.token_embed.forward(tokens) + self.role.val().unsqueeze::<3>();
        x = self.cross.forward(x, latents);
        for b in &self.blocks {
            x = b.forward(x, None);
        }
        let h = self.norm.forward(x).mean_dim(1).squeeze_dim::<2>(1);
        self.head2
            .forward(self.act.forward(self.head1.forward(h)))
            .squeeze_dim::<1>(1)
            .mul_scalar(COST_SCALE)
    }
}
