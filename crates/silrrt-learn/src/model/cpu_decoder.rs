//! The sampler's decoder for one planner query, in plain Rust on the CPU,
//! with the weights of a [`SamplerNet`] copied out once.
//!
//! Why: a draw's arithmetic is a few hundred thousand multiply-adds, but
//! burn's CPU backend spends about a microsecond of overhead on each of the
//! pass's hundred-odd small operations. This path does the same arithmetic
//! without them, and it computes the latents' keys and values once per
//! scene ([`CpuContext`]) instead of once per draw. burn stays the training
//! path and the wgpu path; `tests/models.rs` checks that both give the same
//! mixture within 1e-5.
//!
//! It follows [`SamplerNet::decode`] for a query whose tokens end at the
//! newest node (no padding, the last token read): burn's `Linear`
//! (`x·W + b`, `W` stored `[in, out]`), `LayerNorm` (biased variance,
//! ε = 1e-5), `Gelu` (the erf form) and multi-head attention (scores over
//! √d_k, masked scores left out, which is what burn's −10⁴ fill gives after
//! the softmax).

use super::blocks::{CrossBlock, FeedForward, SelfBlock};
use super::sampler_net::SamplerNet;
use burn::module::Param;
use burn::nn::attention::MultiHeadAttention;
use burn::nn::{LayerNorm, Linear};
use burn::tensor::Tensor;

/// The epsilon of burn's `LayerNormConfig` default, which the blocks use.
const LAYER_NORM_EPSILON: f32 = 1e-5;

fn values<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data()
        .convert::<f32>()
        .try_to_vec()
        .unwrap_or_default()
}

fn param<const D: usize>(p: &Param<Tensor<D>>) -> Vec<f32> {
    values(p.val())
}

/// `y = x·W + b` for one row.
#[derive(Clone, Debug)]
struct Dense {
    /// `[d_in][d_out]`, row-major.
    w: Vec<f32>,
    b: Vec<f32>,
    d_in: usize,
    d_out: usize,
}

impl Dense {
    fn of(l: &Linear) -> Dense {
        let [d_in, d_out] = l.weight.val().dims();
        Dense {
            w: param(&l.weight),
            b: l.bias.as_ref().map_or(vec![0.0; d_out], param),
            d_in,
            d_out,
        }
    }

    fn apply(&self, x: &[f32], y: &mut Vec<f32>) {
        y.clear();
        y.extend_from_slice(&self.b);
        for (i, &xi) in x.iter().enumerate().take(self.d_in) {
            let row = &self.w[i * self.d_out..(i + 1) * self.d_out];
            for (yo, &w) in y.iter_mut().zip(row) {
                *yo += xi * w;
            }
        }
    }

    fn row(&self, x: &[f32]) -> Vec<f32> {
        let mut y = Vec::with_capacity(self.d_out);
        self.apply(x, &mut y);
        y
    }
}

/// Layer norm over one row.
#[derive(Clone, Debug)]
struct Norm {
    gamma: Vec<f32>,
    beta: Vec<f32>,
}

impl Norm {
    fn of(n: &LayerNorm) -> Norm {
        let gamma = param(&n.gamma);
        let beta = n.beta.as_ref().map_or(vec![0.0; gamma.len()], param);
        Norm { gamma, beta }
    }

    fn row(&self, x: &[f32]) -> Vec<f32> {
        let n = x.len() as f32;
        let mean = x.iter().sum::<f32>() / n;
        let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f32>() / n;
        let inv = 1.0 / (var + LAYER_NORM_EPSILON).sqrt();
        x.iter()
            .zip(self.gamma.iter().zip(&self.beta))
            .map(|(v, (g, b))| (v - mean) * inv * g + b)
            .collect()
    }
}

fn gelu(x: f32) -> f32 {
    0.5 * x * (1.0 + libm::erff(x / std::f32::consts::SQRT_2))
}

/// Multi-head attention's four projections.
#[derive(Clone, Debug)]
struct Attention {
    q: Dense,
    k: Dense,
    v: Dense,
    o: Dense,
    heads: usize,
}

impl Attention {
    fn of(a: &MultiHeadAttention) -> Attention {
        Attention {
            q: Dense::of(&a.query),
            k: Dense::of(&a.key),
            v: Dense::of(&a.value),
            o: Dense::of(&a.output),
            heads: a.n_heads,
        }
    }

    /// One query row against key and value rows, each given as segments
    /// of `[n][d]` rows (flat), read one after the other: the latents'
    /// precomputed rows and the local points' rows need no joining copy.
    fn attend<'a>(&self, q: &[f32], keys: &[&'a [f32]], vals: &[&'a [f32]]) -> Vec<f32> {
        let d = q.len();
        let dk = d / self.heads;
        let rows = |segments: &[&'a [f32]]| -> Vec<&'a [f32]> {
            segments.iter().flat_map(|s| s.chunks(d)).collect()
        };
        let (keys, vals) = (rows(keys), rows(vals));
        let scale = 1.0 / (dk as f32).sqrt();
        let mut ctx = vec![0.0; d];
        let mut w = vec![0.0; keys.len()];
        for h in 0..self.heads {
            let qs = &q[h * dk..(h + 1) * dk];
            let mut top = f32::NEG_INFINITY;
            for (wj, k) in w.iter_mut().zip(&keys) {
                let ks = &k[h * dk..(h + 1) * dk];
                *wj = qs.iter().zip(ks).map(|(a, b)| a * b).sum::<f32>() * scale;
                top = top.max(*wj);
            }
            let mut total = 0.0;
            for wj in w.iter_mut() {
                *wj = (*wj - top).exp();
                total += *wj;
            }
            let out = &mut ctx[h * dk..(h + 1) * dk];
            for (wj, v) in w.iter().zip(&vals) {
                let vs = &v[h * dk..(h + 1) * dk];
                for (o, v) in out.iter_mut().zip(vs) {
                    *o += wj / total * v;
                }
            }
        }
        self.o.row(&ctx)
    }
}

/// `x + MLP(norm(x))`.
#[derive(Clone, Debug)]
struct Mlp {
    norm: Norm,
    up: Dense,
    down: Dense,
}

impl Mlp {
    fn of(f: &FeedForward) -> Mlp {
        let (norm, up, down) = f.parts();
        Mlp {
            norm: Norm::of(norm),
            up: Dense::of(up),
            down: Dense::of(down),
        }
    }

    fn residual(&self, x: &mut [f32]) {
        let mut h = self.up.row(&self.norm.row(x));
        h.iter_mut().for_each(|v| *v = gelu(*v));
        for (xi, d) in x.iter_mut().zip(self.down.row(&h)) {
            *xi += d;
        }
    }
}

/// A cross-attention block: queries attend to context rows.
#[derive(Clone, Debug)]
struct Cross {
    norm_q: Norm,
    norm_kv: Norm,
    attn: Attention,
    ff: Mlp,
}

impl Cross {
    fn of(c: &CrossBlock) -> Cross {
        let (norm_q, norm_kv, attn, ff) = c.parts();
        Cross {
            norm_q: Norm::of(norm_q),
            norm_kv: Norm::of(norm_kv),
            attn: Attention::of(attn),
            ff: Mlp::of(ff),
        }
    }

    /// Appends the keys and values of context rows (`[n][d]`, flat).
    fn push_context(&self, rows: &[f32], d: usize, keys: &mut Vec<f32>, vals: &mut Vec<f32>) {
        for r in rows.chunks(d) {
            let n = self.norm_kv.row(r);
            keys.extend(self.attn.k.row(&n));
            vals.extend(self.attn.v.row(&n));
        }
    }

    fn forward(&self, x: &mut [Vec<f32>], keys: &[&[f32]], vals: &[&[f32]]) {
        for row in x.iter_mut() {
            let h = self
                .attn
                .attend(&self.attn.q.row(&self.norm_q.row(row)), keys, vals);
            row.iter_mut().zip(h).for_each(|(a, b)| *a += b);
            self.ff.residual(row);
        }
    }
}

/// A causal self-attention block.
#[derive(Clone, Debug)]
struct Causal {
    norm: Norm,
    attn: Attention,
    ff: Mlp,
}

impl Causal {
    fn of(s: &SelfBlock) -> Causal {
        let (norm, attn, ff) = s.parts();
        Causal {
            norm: Norm::of(norm),
            attn: Attention::of(attn),
            ff: Mlp::of(ff),
        }
    }

    /// Row `i` attends to rows `0..=i`; only the rows from `first` on are
    /// updated (the last block needs the last row alone).
    fn forward(&self, x: &mut [Vec<f32>], first: usize) {
        let normed: Vec<Vec<f32>> = x.iter().map(|r| self.norm.row(r)).collect();
        let (mut keys, mut vals) = (Vec::new(), Vec::new());
        for n in &normed {
            keys.extend(self.attn.k.row(n));
            vals.extend(self.attn.v.row(n));
        }
        let d = normed.first().map_or(0, Vec::len);
        for i in first..x.len() {
            let q = self.attn.q.row(&normed[i]);
            let h = self
                .attn
                .attend(&q, &[&keys[..(i + 1) * d]], &[&vals[..(i + 1) * d]]);
            x[i].iter_mut().zip(h).for_each(|(a, b)| *a += b);
            self.ff.residual(&mut x[i]);
        }
    }
}

/// A two-layer GELU head.
#[derive(Clone, Debug)]
struct Head(Dense, Dense);

impl Head {
    fn of(a: &Linear, b: &Linear) -> Head {
        Head(Dense::of(a), Dense::of(b))
    }

    fn row(&self, x: &[f32]) -> Vec<f32> {
        let mut h = self.0.row(x);
        h.iter_mut().for_each(|v| *v = gelu(*v));
        self.1.row(&h)
    }
}

/// What the decoder reads of one scene's latents: their keys and values in
/// the first cross-attention, computed once per scene.
#[derive(Clone, Debug)]
pub struct CpuContext {
    keys: Vec<f32>,
    vals: Vec<f32>,
}

/// The decoder of one network, copied out of burn.
#[derive(Clone, Debug)]
pub struct CpuDecoder {
    width: usize,
    token_embed: Dense,
    /// `[context_nodes + 1][width]`.
    position: Vec<f32>,
    cross: Cross,
    local_embed: Option<Head>,
    local_cross: Option<Cross>,
    blocks: Vec<Causal>,
    norm: Norm,
    mean: Head,
    log_std: Head,
    weight: Option<Head>,
    log_std_range: (f32, f32),
    components: usize,
}

impl CpuDecoder {
    /// Copies the decoder's weights out of `net` (a few hundred kilobytes,
    /// read back once).
    pub fn of(net: &SamplerNet) -> CpuDecoder {
        let p = net.parts();
        CpuDecoder {
            width: p.position.val().dims()[1],
            token_embed: Dense::of(p.token_embed),
            position: param(p.position),
            cross: Cross::of(p.cross),
            local_embed: p.local_embed.map(|(a, b)| Head::of(a, b)),
            local_cross: p.local_cross.map(Cross::of),
            blocks: p.blocks.iter().map(Causal::of).collect(),
            norm: Norm::of(p.norm),
            mean: Head::of(p.mean.0, p.mean.1),
            log_std: Head::of(p.std.0, p.std.1),
            weight: p.weight.map(|(a, b)| Head::of(a, b)),
            log_std_range: (p.log_std_range.0 as f32, p.log_std_range.1 as f32),
            components: p.components,
        }
    }

    /// The latents' keys and values (`latents`: `[1, L, width]`).
    pub fn context(&self, latents: &Tensor<3>) -> CpuContext {
        let rows = values(latents.clone());
        let (mut keys, mut vals) = (Vec::new(), Vec::new());
        self.cross
            .push_context(&rows, self.width, &mut keys, &mut vals);
        CpuContext { keys, vals }
    }

    /// The mixture for one query: `tokens` (`t` rows of the token width,
    /// the target first and the newest node last) and, for a local-points
    /// decoder, `local` (rows of `point_dim + 1`). Returns the logits (`[0]`
    /// for one component), the means and the log-stds, flat as
    /// [`super::learned_sampler::read_mixture`] gives them.
    pub fn decode(
        &self,
        ctx: &CpuContext,
        tokens: &[f32],
        local: &[f32],
    ) -> (Vec<f32>, Vec<f32>, Vec<f32>) {
        let w = self.width;
        let td = self.token_embed.d_in;
        let mut x: Vec<Vec<f32>> = tokens
            .chunks(td)
            .enumerate()
            .map(|(t, tok)| {
                let mut r = self.token_embed.row(tok);
                let pos = &self.position[t * w..(t + 1) * w];
                r.iter_mut().zip(pos).for_each(|(a, b)| *a += b);
                r
            })
            .collect();
        let points: Option<Vec<f32>> = self.local_embed.as_ref().and_then(|e| {
            (!local.is_empty()).then(|| local.chunks(e.0.d_in).flat_map(|p| e.row(p)).collect())
        });
        match (&points, &self.local_cross) {
            (Some(points), Some(local_cross)) => {
                self.cross.forward(&mut x, &[&ctx.keys], &[&ctx.vals]);
                let (mut k, mut v) = (Vec::new(), Vec::new());
                local_cross.push_context(points, w, &mut k, &mut v);
                local_cross.forward(&mut x, &[&k], &[&v]);
            }
            (Some(points), None) => {
                let (mut k, mut v) = (Vec::new(), Vec::new());
                self.cross.push_context(points, w, &mut k, &mut v);
                self.cross
                    .forward(&mut x, &[&ctx.keys, &k], &[&ctx.vals, &v]);
            }
            (None, _) => self.cross.forward(&mut x, &[&ctx.keys], &[&ctx.vals]),
        }
        let last = x.len().saturating_sub(1);
        let n = self.blocks.len();
        for (b, blk) in self.blocks.iter().enumerate() {
            blk.forward(&mut x, if b + 1 == n { last } else { 0 });
        }
        let h = self.norm.row(&x[last]);
        let (lo, hi) = self.log_std_range;
        let mean = self.mean.row(&h);
        let log_std = self
            .log_std
            .row(&h)
            .into_iter()
            .map(|v| v.clamp(lo, hi))
            .collect();
        let logits = match &self.weight {
            Some(head) if self.components > 1 => head.row(&h),
            _ => vec![0.0],
        };
        (logits, mean, log_std)
    }
}
