//! The sampler network: the Perceiver encoder, then a Perceiver-IO causal
//! decoder over the target token and the last nodes of the tree's branch,
//! with MLP heads for a mixture of `components` diagonal Gaussians over the
//! (scaled) offset from the newest node to the next configuration.
//!
//! Two options go beyond the paper (docs/learned-sampler.md):
//! - `components > 1`: a mixture head, which can say "left or right of this
//!   obstacle" where one Gaussian would put its mean on the obstacle;
//! - `local_points > 0`: the tokens also attend to the surface points
//!   nearest the node being extended ([`super::local`]), a detail the 32
//!   global latents can lose. [`LocalAttention`] says how: beside the
//!   latents in the one cross-attention (`joint`) or in a cross-attention
//!   block of their own after it (`separate`);
//! - `late_positions`: the position embedding is added after the
//!   cross-attention to the latents, so that a node's row of it does not
//!   depend on where the node sits in the context, and a plan computes it
//!   once per node instead of once per draw (the CPU decoder's row cache).
//!
//! With the defaults (1 component, no local points) the network is the
//! paper's, and the weight files of such models are unchanged.

use super::blocks::{CrossBlock, SelfBlock};
use super::encoder::PerceiverEncoder;
use burn::module::Param;
use burn::nn::attention::generate_autoregressive_mask;
use burn::nn::{Gelu, LayerNorm, LayerNormConfig, Linear, LinearConfig};
use burn::prelude::*;
use burn::tensor::activation::log_softmax;
use burn::tensor::{Distribution, TensorData};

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
    /// Gaussians in the output mixture (1: the paper's single Gaussian).
    #[config(default = 1)]
    pub components: usize,
    /// Surface points nearest the extended node that the decoder attends
    /// to (0: none, the paper's global-only decoder).
    #[config(default = 0)]
    pub local_points: usize,
    /// How the tokens attend to the local points (unused without them).
    #[config(default = "LocalAttention::Joint")]
    pub local_attention: LocalAttention,
    /// Whether the position embedding is added after the cross-attention
    /// to the latents (`true`) or to the token embedding before it (the
    /// paper's order).
    #[config(default = false)]
    pub late_positions: bool,
}

/// How a local-points decoder reads the points near the extended node.
#[derive(Config, Debug, Copy, PartialEq, Eq)]
pub enum LocalAttention {
    /// The embedded points join the latents as keys and values of the one
    /// cross-attention: no extra block, so little extra time per draw.
    Joint,
    /// A second cross-attention block, to the points alone, after the one
    /// to the latents (the first design; it costs a whole block per draw).
    Separate,
}

impl std::str::FromStr for LocalAttention {
    type Err = String;

    /// `joint` or `separate`, as the `--local-attention` flag takes them.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "joint" => Ok(LocalAttention::Joint),
            "separate" => Ok(LocalAttention::Separate),
            _ => Err(format!("expected joint or separate, got {s:?}")),
        }
    }
}

impl SamplerConfig {
    /// A short name of the head and decoder, for tables and provenance:
    /// `gaussian` or `mixture-K`, with `+local-k` when local points are on
    /// (and `-separate` for a block of their own), `+late` with late
    /// positions, and `, N decoder blocks` where that differs from the
    /// paper's two.
    pub fn head_name(&self) -> String {
        let mut name = self.head_and_local_name();
        let paper = SamplerConfig::new(self.point_dim, self.token_dim, self.out_dim);
        match self.decoder_blocks {
            n if n == paper.decoder_blocks => {}
            1 => name.push_str(", 1 decoder block"),
            n => name.push_str(&format!(", {n} decoder blocks")),
        }
        if self.context_nodes != paper.context_nodes {
            name.push_str(&format!(", {} context nodes", self.context_nodes));
        }
        if self.width != paper.width {
            name.push_str(&format!(", width {}", self.width));
        }
        name
    }

    fn head_and_local_name(&self) -> String {
        let late = if self.late_positions { "+late" } else { "" };
        format!("{}{late}", self.head_and_points_name())
    }

    fn head_and_points_name(&self) -> String {
        let head = if self.components <= 1 {
            "gaussian".to_string()
        } else {
            format!("mixture-{}", self.components)
        };
        if self.local_points > 0 {
            let how = match self.local_attention {
                LocalAttention::Joint => "",
                LocalAttention::Separate => "-separate",
            };
            format!("{head}+local-{}{how}", self.local_points)
        } else {
            head
        }
    }

    /// A freshly initialised network.
    pub fn init(&self, device: &Device) -> SamplerNet {
        let w = self.width;
        let k = self.components.max(1);
        let linear = |i, o| LinearConfig::new(i, o).init(device);
        let local = self.local_points > 0;
        let own_block = local && self.local_attention != LocalAttention::Joint;
        SamplerNet {
            encoder: PerceiverEncoder::new(
                self.point_dim,
                self.latents,
                w,
                self.heads,
                self.encoder_blocks,
                device,
            ),
            token_embed: linear(self.token_dim, w),
            position: Param::from_tensor(Tensor::random(
                [self.context_nodes + 1, w],
                Distribution::Normal(0.0, 0.1),
                device,
            )),
            cross: CrossBlock::new(w, self.heads, device),
            local_embed1: local.then(|| linear(self.point_dim + 1, w)),
            local_embed2: local.then(|| linear(w, w)),
            local_cross: own_block.then(|| CrossBlock::new(w, self.heads, device)),
            blocks: (0..self.decoder_blocks)
                .map(|_| SelfBlock::new(w, self.heads, device))
                .collect(),
            norm: LayerNormConfig::new(w).init(device),
            mean1: linear(w, w),
            mean2: linear(w, k * self.out_dim),
            std1: linear(w, w),
            std2: linear(w, k * self.out_dim),
            weight1: (k > 1).then(|| linear(w, w)),
            weight2: (k > 1).then(|| linear(w, k)),
            act: Gelu::new(),
            log_std_min: self.log_std_min,
            log_std_max: self.log_std_max,
            components: k,
            local_points: self.local_points,
            late_positions: self.late_positions,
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
    local_embed1: Option<Linear>,
    local_embed2: Option<Linear>,
    local_cross: Option<CrossBlock>,
    blocks: Vec<SelfBlock>,
    norm: LayerNorm,
    mean1: Linear,
    mean2: Linear,
    std1: Linear,
    std2: Linear,
    weight1: Option<Linear>,
    weight2: Option<Linear>,
    act: Gelu,
    log_std_min: f64,
    log_std_max: f64,
    components: usize,
    local_points: usize,
    /// The positions are added after the cross-attention to the latents.
    late_positions: bool,
}

/// What the decoder reads for a batch of `B` queries.
#[derive(Clone, Debug)]
pub struct DecoderInput {
    /// `[B, T, token_dim]`: the target first, then the branch nodes (oldest
    /// first, padded at the end).
    pub tokens: Tensor<3>,
    /// `[B, T, 1]`: one-hot at the newest node; `None` when the tokens end
    /// at the newest node (a planner's query, unpadded), so the last token
    /// is read. The decoder is causal, so both read the same output.
    pub readout: Option<Tensor<3>>,
    /// `[B, k, point_dim + 1]`: the nearest surface points, relative to the
    /// newest node (see [`super::local`]); `None` for a global-only decoder.
    pub local: Option<Tensor<3>>,
}

impl DecoderInput {
    /// Builds the tensors from flat rows of `queries` queries with `t` tokens
    /// of `token_dim` and, when `local` is not empty, `local_points` rows of
    /// `point_dim + 1` each. An empty `readout` reads each query's last token.
    #[allow(clippy::too_many_arguments)]
    pub fn from_rows(
        tokens: Vec<f32>,
        readout: Vec<f32>,
        local: Vec<f32>,
        queries: usize,
        t: usize,
        token_dim: usize,
        local_points: usize,
        point_dim: usize,
        device: &Device,
    ) -> DecoderInput {
        let local = (local_points > 0 && !local.is_empty()).then(|| {
            Tensor::from_data(
                TensorData::new(local, [queries, local_points, point_dim + 1]),
                device,
            )
        });
        DecoderInput {
            tokens: Tensor::from_data(TensorData::new(tokens, [queries, t, token_dim]), device),
            readout: (!readout.is_empty())
                .then(|| Tensor::from_data(TensorData::new(readout, [queries, t, 1]), device)),
            local,
        }
    }
}

/// The decoder's output: a mixture of `K` diagonal Gaussians per query.
#[derive(Clone, Debug)]
pub struct Mixture {
    /// `[B, K]`: unnormalised log weights (zeros when `K = 1`).
    pub logits: Tensor<2>,
    /// `[B, K, D]`: the means.
    pub mean: Tensor<3>,
    /// `[B, K, D]`: the log-stds, clamped.
    pub log_std: Tensor<3>,
}

impl Mixture {
    /// The negative log-likelihood of `target: [B, D]` under the mixture,
    /// per query: `−log Σ_k π_k N(x; μ_k, σ_k)`, computed with a stable
    /// log-sum-exp. With one component it equals [`gaussian_nll`].
    pub fn nll(&self, target: Tensor<2>) -> Tensor<1> {
        let [_, _, d] = self.mean.dims();
        let z = (target.unsqueeze_dim::<3>(1) - self.mean.clone()) / self.log_std.clone().exp();
        let log_n = (z.powf_scalar(2.0).mul_scalar(-0.5) - self.log_std.clone())
            .sum_dim(2)
            .squeeze_dim::<2>(2)
            .sub_scalar(0.5 * d as f64 * (2.0 * std::f64::consts::PI).ln());
        let joint = log_softmax(self.logits.clone(), 1) + log_n;
        let top = joint.clone().max_dim(1).detach();
        let lse = (joint - top.clone()).exp().sum_dim(1).log() + top;
        lse.squeeze_dim::<1>(1).neg()
    }

    /// An entropy bonus for WSIL, per query: `Σ_k π_k H(N_k) + H(π)`, the
    /// mixture's entropy bound (a mixture's entropy has no closed form).
    /// With one component it equals [`gaussian_entropy`].
    pub fn entropy_bound(&self) -> Tensor<1> {
        let [_, _, d] = self.mean.dims();
        let log_w = log_softmax(self.logits.clone(), 1);
        let w = log_w.clone().exp();
        let h_k = self
            .log_std
            .clone()
            .sum_dim(2)
            .squeeze_dim::<2>(2)
            .add_scalar(0.5 * d as f64 * (1.0 + (2.0 * std::f64::consts::PI).ln()));
        let h_w = (w.clone() * log_w).sum_dim(1).neg();
        ((w * h_k).sum_dim(1) + h_w).squeeze_dim::<1>(1)
    }

    /// Component `k`'s mean and log-std, each `[B, D]`.
    pub fn component(&self, k: usize) -> (Tensor<2>, Tensor<2>) {
        let [b, _, d] = self.mean.dims();
        let pick = |t: &Tensor<3>| t.clone().narrow(1, k, 1).reshape([b, d]);
        (pick(&self.mean), pick(&self.log_std))
    }
}

/// The decoder's layers, borrowed for [`super::cpu_decoder`].
pub(crate) struct DecoderParts<'a> {
    pub token_embed: &'a Linear,
    pub position: &'a Param<Tensor<2>>,
    pub cross: &'a CrossBlock,
    pub local_embed: Option<(&'a Linear, &'a Linear)>,
    pub local_cross: Option<&'a CrossBlock>,
    pub blocks: &'a [SelfBlock],
    pub norm: &'a LayerNorm,
    pub mean: (&'a Linear, &'a Linear),
    pub std: (&'a Linear, &'a Linear),
    pub weight: Option<(&'a Linear, &'a Linear)>,
    pub log_std_range: (f64, f64),
    pub components: usize,
    pub late_positions: bool,
}

impl SamplerNet {
    /// How many causal decoder blocks the network runs.
    pub fn decoder_blocks(&self) -> usize {
        self.blocks.len()
    }

    /// The decoder's layers, for [`super::cpu_decoder::CpuDecoder::of`].
    pub(crate) fn parts(&self) -> DecoderParts<'_> {
        DecoderParts {
            token_embed: &self.token_embed,
            position: &self.position,
            cross: &self.cross,
            local_embed: self.local_embed1.as_ref().zip(self.local_embed2.as_ref()),
            local_cross: self.local_cross.as_ref(),
            blocks: &self.blocks,
            norm: &self.norm,
            mean: (&self.mean1, &self.mean2),
            std: (&self.std1, &self.std2),
            weight: self.weight1.as_ref().zip(self.weight2.as_ref()),
            log_std_range: (self.log_std_min, self.log_std_max),
            components: self.components,
            late_positions: self.late_positions,
        }
    }

    /// The encoder, for [`super::cpu_encoder::CpuEncoder::of`].
    pub(crate) fn encoder(&self) -> &PerceiverEncoder {
        &self.encoder
    }

    /// Encodes point clouds `[W, N, point_dim]` into latents `[W, L, width]`.
    pub fn encode(&self, points: Tensor<3>) -> Tensor<3> {
        self.encoder.forward(points)
    }

    /// Gaussians in the output mixture.
    pub fn components(&self) -> usize {
        self.components
    }

    /// Whether the decoder attends to local surface points.
    pub fn uses_local_points(&self) -> bool {
        self.local_points > 0
    }

    /// Surface points near the extended node the decoder reads (0: none).
    pub fn local_points(&self) -> usize {
        self.local_points
    }

    /// Decodes a batch against `latents: [B, L, width]` (see
    /// [`DecoderInput`]); a local-points decoder given no local points
    /// attends to the latents only.
    pub fn decode(&self, latents: Tensor<3>, input: DecoderInput) -> Mixture {
        let [b, t, _] = input.tokens.dims();
        let pos = self.position.val().narrow(0, 0, t).unsqueeze::<3>();
        let mut x = self.token_embed.forward(input.tokens);
        if !self.late_positions {
            x = x + pos.clone();
        }
        let points = match (&self.local_embed1, &self.local_embed2, input.local) {
            (Some(e1), Some(e2), Some(local)) => {
                Some(e2.forward(self.act.forward(e1.forward(local))))
            }
            _ => None,
        };
        // Late positions join right after the cross-attention to the latents.
        let late = |x: Tensor<3>| match self.late_positions {
            true => x + pos.clone(),
            false => x,
        };
        match (points, &self.local_cross) {
            (Some(points), Some(cross)) => {
                x = late(self.cross.forward(x, latents));
                x = cross.forward(x, points);
            }
            (Some(points), None) => {
                x = late(self.cross.forward(x, Tensor::cat(vec![latents, points], 1)))
            }
            (None, _) => x = late(self.cross.forward(x, latents)),
        }
        let mask = generate_autoregressive_mask(b, t, &x.device());
        for blk in &self.blocks {
            x = blk.forward(x, Some(mask.clone()));
        }
        let [_, _, w] = x.dims();
        let h = match input.readout {
            Some(r) => (self.norm.forward(x) * r).sum_dim(1).squeeze_dim::<2>(1),
            None => self.norm.forward(x.narrow(1, t - 1, 1)).reshape([b, w]),
        };
        let k = self.components;
        let mean = self
            .mean2
            .forward(self.act.forward(self.mean1.forward(h.clone())));
        let [_, kd] = mean.dims();
        let d = kd / k;
        let log_std = self
            .std2
            .forward(self.act.forward(self.std1.forward(h.clone())))
            .clamp(self.log_std_min, self.log_std_max);
        let logits = match (&self.weight1, &self.weight2) {
            (Some(w1), Some(w2)) => w2.forward(self.act.forward(w1.forward(h))),
            _ => Tensor::zeros([b, 1], &mean.device()),
        };
        Mixture {
            logits,
            mean: mean.reshape([b, k, d]),
            log_std: log_std.reshape([b, k, d]),
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn t2(v: Vec<f32>, s: [usize; 2], d: &Device) -> Tensor<2> {
        Tensor::from_data(TensorData::new(v, s), d)
    }
    fn t3(v: Vec<f32>, s: [usize; 3], d: &Device) -> Tensor<3> {
        Tensor::from_data(TensorData::new(v, s), d)
    }
    fn values(t: Tensor<1>) -> Vec<f32> {
        t.into_data().try_to_vec().unwrap()
    }

    #[test]
    fn one_component_is_the_single_gaussian() {
        let d = Device::flex();
        let mean = vec![0.1f32, -0.2, 0.3, 0.0];
        let ls = vec![-1.0f32, 0.5, 0.0, -2.0];
        let x = vec![0.0f32, 0.1, 0.5, 0.2];
        let m = Mixture {
            logits: Tensor::zeros([2, 1], &d),
            mean: t3(mean.clone(), [2, 1, 2], &d),
            log_std: t3(ls.clone(), [2, 1, 2], &d),
        };
        let a = values(m.nll(t2(x.clone(), [2, 2], &d)));
        let b = values(gaussian_nll(
            t2(mean, [2, 2], &d),
            t2(ls.clone(), [2, 2], &d),
            t2(x, [2, 2], &d),
        ));
        let (ea, eb) = (
            values(m.entropy_bound()),
            values(gaussian_entropy(t2(ls, [2, 2], &d))),
        );
        for i in 0..2 {
            assert!((a[i] - b[i]).abs() < 1e-5, "{a:?} {b:?}");
            assert!((ea[i] - eb[i]).abs() < 1e-5, "{ea:?} {eb:?}");
        }
    }

    #[test]
    fn a_two_mode_mixture_explains_two_modes_better_than_their_mean() {
        // Targets at ±1 in 1D. Two narrow components at ±1 with equal
        // weights beat one Gaussian at 0, whose best std is 1.
        let d = Device::flex();
        let x = t2(vec![1.0, -1.0], [2, 1], &d);
        let mix = Mixture {
            logits: Tensor::zeros([2, 2], &d),
            mean: t3(vec![1.0, -1.0, 1.0, -1.0], [2, 2, 1], &d),
            log_std: t3(vec![-2.0; 4], [2, 2, 1], &d),
        };
        let one = Mixture {
            logits: Tensor::zeros([2, 1], &d),
            mean: t3(vec![0.0, 0.0], [2, 1, 1], &d),
            log_std: t3(vec![0.0, 0.0], [2, 1, 1], &d),
        };
        let (m, o) = (values(mix.nll(x.clone())), values(one.nll(x)));
        assert!(m[0] < o[0] - 1.0 && m[1] < o[1] - 1.0, "{m:?} {o:?}");
        // log 2 of the weight plus the narrow Gaussian's NLL at its mean.
        let expected = 2.0f32.ln() + (-2.0) + 0.5 * (2.0 * std::f32::consts::PI).ln();
        assert!((m[0] - expected).abs() < 1e-4, "{m:?} vs {expected}");
        // A far-off component of tiny weight barely matters, and the
        // log-sum-exp stays finite where a direct sum would underflow.
        let far = Mixture {
            logits: t2(vec![0.0, -30.0], [1, 2], &d),
            mean: t3(vec![1.0, 500.0], [1, 2, 1], &d),
            log_std: t3(vec![-5.0, -5.0], [1, 2, 1], &d),
        };
        let f = values(far.nll(t2(vec![1.0], [1, 1], &d)));
        assert!(
            f[0].is_finite() && (f[0] - (-5.0 + 0.9189)).abs() < 1e-3,
            "{f:?}"
        );
    }

    #[test]
    fn options_build_the_extra_heads_and_name_them() {
        let d = Device::flex();
        let plain = SamplerConfig::new(2, 2, 2);
        assert_eq!(plain.head_name(), "gaussian");
        let net = plain.init(&d);
        assert_eq!(net.components(), 1);
        assert!(!net.uses_local_points());
        let rich = SamplerConfig::new(2, 2, 2)
            .with_components(4)
            .with_local_points(16);
        assert_eq!(rich.head_name(), "mixture-4+local-16");
        let separate = rich.clone().with_local_attention(LocalAttention::Separate);
        assert_eq!(separate.head_name(), "mixture-4+local-16-separate");
        let late = separate.clone().with_late_positions(true);
        assert_eq!(late.head_name(), "mixture-4+local-16-separate+late");
        let lean = separate.clone().with_decoder_blocks(1);
        assert_eq!(
            lean.head_name(),
            "mixture-4+local-16-separate, 1 decoder block"
        );
        for config in [rich, separate, late] {
            let net = config.init(&d);
            assert!(net.uses_local_points());
            let lat = net.encode(Tensor::random([1, 30, 2], Distribution::Default, &d));
            let input = |local: f32| {
                DecoderInput::from_rows(
                    vec![0.1; 12],
                    vec![0.0, 1.0, 0.0, 0.0, 0.0, 0.0],
                    vec![local; 16 * 3],
                    1,
                    6,
                    2,
                    16,
                    2,
                    &d,
                )
            };
            let out = net.decode(lat.clone(), input(0.2));
            assert_eq!(out.logits.dims(), [1, 4]);
            assert_eq!(out.mean.dims(), [1, 4, 2]);
            assert_eq!(out.component(3).0.dims(), [1, 2]);
            // The local points reach the output.
            let other = net.decode(lat, input(-0.7));
            let (a, b) = (out.mean.into_data(), other.mean.into_data());
            assert_ne!(a, b, "{:?}", config.local_attention);
        }
    }
}
