//! The Perceiver encoder: obstacle surface points to a small set of latents
//! by one cross-attention, then self-attention among the latents.

use super::blocks::{CrossBlock, SelfBlock};
use burn::module::Param;
use burn::nn::{Linear, LinearConfig};
use burn::prelude::*;
use burn::tensor::Distribution;

/// Perceiver encoder (docs/protocol.md §5: 32 latents of width 64, 4 heads, 2 blocks).
#[derive(Module, Debug)]
pub struct PerceiverEncoder {
    embed: Linear,
    latents: Param<Tensor<2>>,
    cross: CrossBlock,
    blocks: Vec<SelfBlock>,
}

impl PerceiverEncoder {
    /// An encoder over points of `point_dim` coordinates.
    pub fn new(
        point_dim: usize,
        latents: usize,
        width: usize,
        heads: usize,
        blocks: usize,
        device: &Device,
    ) -> Self {
        PerceiverEncoder {
            embed: LinearConfig::new(point_dim, width).init(device),
            latents: Param::from_tensor(Tensor::random(
                [latents, width],
                Distribution::Normal(0.0, 0.5),
                device,
            )),
            cross: CrossBlock::new(width, heads, device),
            blocks: (0..blocks)
                .map(|_| SelfBlock::new(width, heads, device))
                .collect(),
        }
    }

    /// Its layers, for [`super::cpu_encoder::CpuEncoder::of`].
    pub(crate) fn parts(&self) -> (&Linear, &Param<Tensor<2>>, &CrossBlock, &[SelfBlock]) {
        (&self.embed, &self.latents, &self.cross, &self.blocks)
    }

    /// `points: [W, N, point_dim]` to latents `[W, latents, width]`.
    pub fn forward(&self, points: Tensor<3>) -> Tensor<3> {
        let [w, _, _] = points.dims();
        let x = self.embed.forward(points);
        let lat = self.latents.val().unsqueeze::<3>().repeat_dim(0, w);
        let mut z = self.cross.forward(lat, x);
        for b in &self.blocks {
            z = b.forward(z, None);
        }
        z
    }
}
