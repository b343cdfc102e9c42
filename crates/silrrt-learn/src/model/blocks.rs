//! Transformer building blocks shared by the sampler and the estimator:
//! pre-norm cross-attention and self-attention blocks with a GELU MLP.

use burn::nn::attention::{MhaInput, MultiHeadAttention, MultiHeadAttentionConfig};
use burn::nn::{Gelu, LayerNorm, LayerNormConfig, Linear, LinearConfig};
use burn::prelude::*;

/// A two-layer GELU MLP with a residual connection (applied by the caller).
#[derive(Module, Debug)]
pub struct FeedForward {
    norm: LayerNorm,
    up: Linear,
    down: Linear,
    act: Gelu,
}

impl FeedForward {
    /// A feed-forward block of width `d` and hidden width `2d`.
    pub fn new(d: usize, device: &Device) -> Self {
        FeedForward {
            norm: LayerNormConfig::new(d).init(device),
            up: LinearConfig::new(d, 2 * d).init(device),
            down: LinearConfig::new(2 * d, d).init(device),
            act: Gelu::new(),
        }
    }

    /// Its norm and two layers, for [`super::cpu_decoder`].
    pub(crate) fn parts(&self) -> (&LayerNorm, &Linear, &Linear) {
        (&self.norm, &self.up, &self.down)
    }

    /// `x + MLP(norm(x))`.
    pub fn forward(&self, x: Tensor<3>) -> Tensor<3> {
        let h = self.down.forward(
            self.act
                .forward(self.up.forward(self.norm.forward(x.clone()))),
        );
        x + h
    }
}

fn mha(d: usize, heads: usize, device: &Device) -> MultiHeadAttention {
    MultiHeadAttentionConfig::new(d, heads)
        .with_dropout(0.0)
        .init(device)
}

/// Queries attend to a separate context (latents to points, tokens to latents).
#[derive(Module, Debug)]
pub struct CrossBlock {
    norm_q: LayerNorm,
    norm_kv: LayerNorm,
    attn: MultiHeadAttention,
    ff: FeedForward,
}

impl CrossBlock {
    /// A block of width `d` with `heads` heads.
    pub fn new(d: usize, heads: usize, device: &Device) -> Self {
        CrossBlock {
            norm_q: LayerNormConfig::new(d).init(device),
            norm_kv: LayerNormConfig::new(d).init(device),
            attn: mha(d, heads, device),
            ff: FeedForward::new(d, device),
        }
    }

    /// Its norms, attention and MLP, for [`super::cpu_decoder`].
    pub(crate) fn parts(&self) -> (&LayerNorm, &LayerNorm, &MultiHeadAttention, &FeedForward) {
        (&self.norm_q, &self.norm_kv, &self.attn, &self.ff)
    }

    /// `x: [B, Lq, d]` attends to `context: [B, Lk, d]`.
    pub fn forward(&self, x: Tensor<3>, context: Tensor<3>) -> Tensor<3> {
        let kv = self.norm_kv.forward(context);
        let q = self.norm_q.forward(x.clone());
        let h = self.attn.forward(MhaInput::new(q, kv.clone(), kv)).context;
        self.ff.forward(x + h)
    }
}

/// Self-attention, optionally masked (`true` = masked).
#[derive(Module, Debug)]
pub struct SelfBlock {
    norm: LayerNorm,
    attn: MultiHeadAttention,
    ff: FeedForward,
}

impl SelfBlock {
    /// A block of width `d` with `heads` heads.
    pub fn new(d: usize, heads: usize, device: &Device) -> Self {
        SelfBlock {
            norm: LayerNormConfig::new(d).init(device),
            attn: mha(d, heads, device),
            ff: FeedForward::new(d, device),
        }
    }

    /// Its norm, attention and MLP, for [`super::cpu_decoder`].
    pub(crate) fn parts(&self) -> (&LayerNorm, &MultiHeadAttention, &FeedForward) {
        (&self.norm, &self.attn, &self.ff)
    }

    /// `x: [B, L, d]`; `mask: [B, L, L]` with `true` where a query must not look.
    pub fn forward(&self, x: Tensor<3>, mask: Option<Tensor<3, Bool>>) -> Tensor<3> {
        let h = self.norm.forward(x.clone());
        let mut input = MhaInput::self_attn(h);
        if let Some(m) = mask {
            input = input.mask_attn(m);
        }
        let h = self.attn.forward(input).context;
        self.ff.forward(x + h)
    }
}
