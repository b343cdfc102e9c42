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
//!
//! The arithmetic is in [`super::cpu_kernels`]. Every activation is a flat
//! buffer of rows, kept per thread between draws ([`Work`]), so a draw
//! allocates nothing; keys are kept transposed (`[width][rows]`), so that a
//! head's scores are one more row-times-matrix product.

use super::blocks::{CrossBlock, FeedForward, SelfBlock};
use super::cpu_kernels::{gelu, layer_norm, product, softmax_rows};
use super::sampler_net::SamplerNet;
use burn::module::Param;
use burn::nn::attention::MultiHeadAttention;
use burn::nn::{LayerNorm, Linear};
use burn::tensor::Tensor;
use std::cell::RefCell;

/// The epsilon of burn's `LayerNormConfig` default, which the blocks use.
const LAYER_NORM_EPSILON: f32 = 1e-5;

pub(super) fn values<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data()
        .convert::<f32>()
        .try_to_vec()
        .unwrap_or_default()
}

pub(super) fn param<const D: usize>(p: &Param<Tensor<D>>) -> Vec<f32> {
    values(p.val())
}

/// Resizes `buf` to `n` values (it keeps its capacity between draws).
fn sized(buf: &mut Vec<f32>, n: usize) -> &mut [f32] {
    buf.resize(n, 0.0);
    &mut buf[..n]
}

/// `y = x·W + b`, row by row.
#[derive(Clone, Debug)]
pub(super) struct Dense {
    /// `[d_in][d_out]`, row-major.
    w: Vec<f32>,
    b: Vec<f32>,
    d_in: usize,
}

impl Dense {
    pub(super) fn of(l: &Linear) -> Dense {
        let [d_in, d_out] = l.weight.val().dims();
        Dense {
            w: param(&l.weight),
            b: l.bias.as_ref().map_or(vec![0.0; d_out], param),
            d_in,
        }
    }

    fn d_out(&self) -> usize {
        self.b.len()
    }

    pub(super) fn floats(&self) -> usize {
        self.w.len() + self.b.len()
    }

    /// `y` becomes the rows of `x` (rows of `d_in`) through the layer.
    pub(super) fn rows(&self, x: &[f32], y: &mut Vec<f32>) {
        let n = x.len() / self.d_in.max(1);
        let y = sized(y, n * self.d_out());
        product(x, self.d_in, &self.w, self.d_out(), &self.b, y);
    }
}

/// Layer norm over rows.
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

    fn floats(&self) -> usize {
        self.gamma.len() + self.beta.len()
    }

    fn rows(&self, x: &[f32], y: &mut Vec<f32>) {
        let y = sized(y, x.len());
        layer_norm(x, &self.gamma, &self.beta, LAYER_NORM_EPSILON, y);
    }
}

/// Adds `b` to `a`, value by value.
fn add_into(a: &mut [f32], b: &[f32]) {
    a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
}

/// Writes the transpose of `rows` (`n` rows of `d`) into `out` (`d` rows of `n`).
fn transpose(rows: &[f32], d: usize, out: &mut Vec<f32>) {
    let n = rows.len() / d.max(1);
    let out = sized(out, n * d);
    for (j, r) in rows.chunks_exact(d).enumerate() {
        for (c, &v) in r.iter().enumerate() {
            out[c * n + j] = v;
        }
    }
}

/// Keys and values an attention reads: `kt` is `[width][stride]` (keys
/// transposed), of which the first `n` columns are used; `v` is `n` rows of
/// `width`.
#[derive(Clone, Copy)]
pub(super) struct Keys<'a> {
    kt: &'a [f32],
    stride: usize,
    n: usize,
    v: &'a [f32],
}

/// The buffers an attention needs besides its keys.
#[derive(Default)]
struct AttendWork {
    /// One head's queries, `[rows][d_k]`.
    q_head: Vec<f32>,
    /// One head's scores, then weights, `[rows][keys]`.
    scores: Vec<f32>,
    /// One head's outputs, `[rows][d_k]`.
    out_head: Vec<f32>,
    zeros: Vec<f32>,
}

/// Which keys each query row may read.
#[derive(Clone, Copy)]
pub(super) enum Reach {
    /// All of them.
    All,
    /// Row `r` reads keys `0..=first + r` (the rows of a causal block
    /// from `first` on).
    Causal { first: usize },
}

/// The keys and values of two key sets one after the other (the latents'
/// and the local points', in a joint decoder, `width` wide), in `kt` and
/// `v`.
fn join_keys<'a>(
    a: Keys,
    b: Keys,
    width: usize,
    kt: &'a mut Vec<f32>,
    v: &'a mut Vec<f32>,
) -> Keys<'a> {
    let n = a.n + b.n;
    kt.clear();
    for c in 0..width {
        kt.extend_from_slice(&a.kt[c * a.stride..c * a.stride + a.n]);
        kt.extend_from_slice(&b.kt[c * b.stride..c * b.stride + b.n]);
    }
    v.clear();
    v.extend_from_slice(&a.v[..a.n * width]);
    v.extend_from_slice(&b.v[..b.n * width]);
    Keys {
        kt,
        stride: n,
        n,
        v,
    }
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

    fn floats(&self) -> usize {
        [&self.q, &self.k, &self.v, &self.o]
            .map(Dense::floats)
            .iter()
            .sum()
    }

    /// Every query row of `q` (rows of the width) against `keys`, head by
    /// head: a head's scores for all rows are one product, and so are its
    /// outputs, so each key and value is read once per head, not once per
    /// row. The heads' outputs, before the output projection, go to `out`.
    ///
    /// A causal row's keys beyond its reach get weight 0 after the softmax
    /// over those it reaches, and add exact zeros to its output: the same
    /// sums, in the same order, as a product over its reach alone.
    fn attend(&self, q: &[f32], keys: Keys, reach: Reach, w: &mut AttendWork, out: &mut [f32]) {
        let AttendWork {
            q_head,
            scores,
            out_head,
            zeros,
        } = w;
        let d = self.q.d_out();
        let rows = q.len() / d.max(1);
        let dk = d / self.heads.max(1);
        let n = keys.n;
        if zeros.len() < n.max(dk) {
            zeros.resize(n.max(dk), 0.0);
        }
        let scale = 1.0 / (dk as f32).sqrt();
        for h in 0..self.heads {
            let qh = sized(q_head, rows * dk);
            for (qr, src) in qh.chunks_exact_mut(dk).zip(q.chunks_exact(d)) {
                qr.copy_from_slice(&src[h * dk..(h + 1) * dk]);
            }
            let sc = sized(scores, rows * n);
            product(
                qh,
                dk,
                &keys.kt[h * dk * keys.stride..],
                keys.stride,
                &zeros[..n],
                sc,
            );
            let first = match reach {
                Reach::All => n,
                Reach::Causal { first } => first,
            };
            softmax_rows(sc, n, first, scale);
            let oh = sized(out_head, rows * dk);
            product(sc, n, &keys.v[h * dk..], d, &zeros[..dk], oh);
            for (dst, src) in out.chunks_exact_mut(d).zip(oh.chunks_exact(dk)) {
                dst[h * dk..(h + 1) * dk].copy_from_slice(src);
            }
        }
    }
}

/// The buffers of one draw, kept per thread so that a draw allocates
/// nothing once the first has sized them.
#[derive(Default)]
pub(super) struct Work {
    /// The residual stream, `[tokens][width]`.
    pub(super) x: Vec<f32>,
    pub(super) normed: Vec<f32>,
    q: Vec<f32>,
    heads: Vec<f32>,
    projected: Vec<f32>,
    hidden: Vec<f32>,
    /// A draw's own keys (the local points', or the tokens' in a causal
    /// block), as rows, transposed, and their values.
    pub(super) k_rows: Vec<f32>,
    kt: Vec<f32>,
    v: Vec<f32>,
    /// The local points (or an encoder's cloud): their embedding, and their
    /// keys and values.
    pub(super) points: Vec<f32>,
    pub(super) points_kt: Vec<f32>,
    pub(super) points_v: Vec<f32>,
    attend: AttendWork,
    /// The rows of a draw that a [`RowCache`] did not hold, gathered, and
    /// where they go.
    gathered: Vec<f32>,
    missing: Vec<usize>,
}

/// The most rows a [`RowCache`] keeps; past it, it starts again empty.
const ROW_CACHE_ROWS: usize = 4096;

/// A token row's key in a [`RowCache`]: its position, then the bits of its
/// features (at most 8; longer tokens are not cached).
type RowKey = [u32; 9];

/// The rows that the decoder's first block gave in one plan, by position
/// and token. Why: where that block attends to the latents alone (a
/// global-only decoder, or one whose local points have their own block),
/// it treats each row by itself, so a row seen at the same position before
/// (the target, and the older nodes of a branch shorter than the context)
/// is copied instead of computed, to the bit. A plan owns one, empty at its
/// start, because the rows depend on its scene's latents.
#[derive(Debug, Default)]
pub struct RowCache {
    /// Where each key's row starts in `rows`.
    at: std::collections::HashMap<RowKey, usize>,
    /// The rows held, one after the other (no allocation per row).
    rows: Vec<f32>,
    /// Rows copied from the cache since it was made or cleared.
    pub hits: u64,
}

impl RowCache {
    /// Empties the cache and its count (a new plan).
    pub fn clear(&mut self) {
        self.at.clear();
        self.rows.clear();
        self.hits = 0;
    }

    /// Whether it holds no row.
    pub fn is_empty(&self) -> bool {
        self.at.is_empty()
    }

    /// The row held for `key`, `d` values.
    fn get(&self, key: &RowKey, d: usize) -> Option<&[f32]> {
        self.at.get(key).map(|&i| &self.rows[i..i + d])
    }

    /// Holds `row` for `key`; past [`ROW_CACHE_ROWS`] rows, it starts
    /// again empty.
    fn insert(&mut self, key: RowKey, row: &[f32]) {
        if self.at.len() >= ROW_CACHE_ROWS {
            self.at.clear();
            self.rows.clear();
        }
        self.at.insert(key, self.rows.len());
        self.rows.extend_from_slice(row);
    }

    fn key(position: usize, token: &[f32]) -> Option<RowKey> {
        let mut key = [0u32; 9];
        if token.len() >= key.len() {
            return None;
        }
        key[0] = position as u32;
        for (k, v) in key[1..].iter_mut().zip(token) {
            *k = v.to_bits();
        }
        Some(key)
    }
}

thread_local! {
    static WORK: RefCell<Work> = RefCell::new(Work::default());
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

    fn floats(&self) -> usize {
        self.norm.floats() + self.up.floats() + self.down.floats()
    }

    /// Adds the MLP of every row of `x` to it.
    fn residual(
        &self,
        x: &mut [f32],
        normed: &mut Vec<f32>,
        hidden: &mut Vec<f32>,
        out: &mut Vec<f32>,
    ) {
        self.norm.rows(x, normed);
        self.up.rows(normed, hidden);
        gelu(hidden);
        self.down.rows(hidden, out);
        add_into(x, out);
    }
}

/// A two-layer GELU head.
#[derive(Clone, Debug)]
struct Head(Dense, Dense);

impl Head {
    fn of(a: &Linear, b: &Linear) -> Head {
        Head(Dense::of(a), Dense::of(b))
    }

    fn floats(&self) -> usize {
        self.0.floats() + self.1.floats()
    }

    fn rows(&self, x: &[f32], hidden: &mut Vec<f32>, y: &mut Vec<f32>) {
        self.0.rows(x, hidden);
        gelu(hidden);
        self.1.rows(hidden, y);
    }
}

/// A cross-attention block: queries attend to context rows.
#[derive(Clone, Debug)]
pub(super) struct Cross {
    norm_q: Norm,
    norm_kv: Norm,
    attn: Attention,
    ff: Mlp,
}

impl Cross {
    pub(super) fn of(c: &CrossBlock) -> Cross {
        let (norm_q, norm_kv, attn, ff) = c.parts();
        Cross {
            norm_q: Norm::of(norm_q),
            norm_kv: Norm::of(norm_kv),
            attn: Attention::of(attn),
            ff: Mlp::of(ff),
        }
    }

    pub(super) fn floats(&self) -> usize {
        self.norm_q.floats() + self.norm_kv.floats() + self.attn.floats() + self.ff.floats()
    }

    /// The weights [`Cross::context`] applies to the context rows: read
    /// once per scene when those rows are the latents alone.
    fn context_floats(&self) -> usize {
        self.norm_kv.floats() + self.attn.k.floats() + self.attn.v.floats()
    }

    /// The transposed keys and the values of context rows (`[n][width]`).
    pub(super) fn context(
        &self,
        rows: &[f32],
        d: usize,
        normed: &mut Vec<f32>,
        k_rows: &mut Vec<f32>,
        kt: &mut Vec<f32>,
        v: &mut Vec<f32>,
    ) {
        self.norm_kv.rows(rows, normed);
        self.attn.k.rows(normed, k_rows);
        transpose(k_rows, d, kt);
        self.attn.v.rows(normed, v);
    }

    /// Every row of `w.x` attends to `keys`, then through the MLP.
    pub(super) fn forward(&self, keys: Keys, w: &mut WorkRows) {
        self.norm_q.rows(w.x, w.normed);
        self.attn.q.rows(w.normed, w.q);
        let heads = sized(w.heads, w.x.len());
        self.attn.attend(w.q, keys, Reach::All, w.attend, heads);
        self.attn.o.rows(heads, w.projected);
        add_into(w.x, w.projected);
        self.ff.residual(w.x, w.normed, w.hidden, w.projected);
    }
}

/// The parts of [`Work`] a block's forward pass writes (the rest hold the
/// keys it reads).
pub(super) struct WorkRows<'a> {
    x: &'a mut [f32],
    normed: &'a mut Vec<f32>,
    q: &'a mut Vec<f32>,
    heads: &'a mut Vec<f32>,
    projected: &'a mut Vec<f32>,
    hidden: &'a mut Vec<f32>,
    attend: &'a mut AttendWork,
}

/// A [`Work`] taken apart for a pass: the rows from `first` on, which a
/// block writes, the local points' keys and values, which it reads, and the
/// buffers the first block may also use.
pub(super) struct Split<'a> {
    pub(super) rows: WorkRows<'a>,
    pub(super) points: Keys<'a>,
    kt: &'a mut Vec<f32>,
    v: &'a mut Vec<f32>,
    gathered: &'a mut Vec<f32>,
    missing: &'a mut Vec<usize>,
}

impl Work {
    /// This draw's buffers as a [`Split`], its rows of `width` from row
    /// `first` on.
    pub(super) fn split(&mut self, width: usize, first: usize) -> Split<'_> {
        let n = self.points_v.len() / width.max(1);
        Split {
            rows: WorkRows {
                x: &mut self.x[first * width..],
                normed: &mut self.normed,
                q: &mut self.q,
                heads: &mut self.heads,
                projected: &mut self.projected,
                hidden: &mut self.hidden,
                attend: &mut self.attend,
            },
            points: Keys {
                kt: &self.points_kt,
                stride: n,
                n,
                v: &self.points_v,
            },
            kt: &mut self.kt,
            v: &mut self.v,
            gathered: &mut self.gathered,
            missing: &mut self.missing,
        }
    }
}

/// A causal self-attention block.
#[derive(Clone, Debug)]
pub(super) struct Causal {
    norm: Norm,
    attn: Attention,
    ff: Mlp,
}

impl Causal {
    pub(super) fn of(s: &SelfBlock) -> Causal {
        let (norm, attn, ff) = s.parts();
        Causal {
            norm: Norm::of(norm),
            attn: Attention::of(attn),
            ff: Mlp::of(ff),
        }
    }

    fn floats(&self) -> usize {
        self.norm.floats() + self.attn.floats() + self.ff.floats()
    }

    /// Row `i` attends to rows `0..=i`; only the rows from `first` on are
    /// updated (the last block needs the last row alone).
    fn forward(&self, work: &mut Work, first: usize) {
        self.forward_reaching(work, first, Reach::Causal { first });
    }

    /// Every row of `work.x` attends to every row: the encoder's
    /// self-attention among its latents.
    pub(super) fn forward_unmasked(&self, work: &mut Work) {
        self.forward_reaching(work, 0, Reach::All);
    }

    fn forward_reaching(&self, work: &mut Work, first: usize, reach: Reach) {
        let d = self.norm.gamma.len();
        let t = work.x.len() / d.max(1);
        self.norm.rows(&work.x, &mut work.normed);
        self.attn.k.rows(&work.normed, &mut work.k_rows);
        transpose(&work.k_rows, d, &mut work.kt);
        self.attn.v.rows(&work.normed, &mut work.v);
        self.attn.q.rows(&work.normed[first * d..], &mut work.q);
        let heads = sized(&mut work.heads, (t - first) * d);
        let keys = Keys {
            kt: &work.kt,
            stride: t,
            n: t,
            v: &work.v,
        };
        self.attn
            .attend(&work.q, keys, reach, &mut work.attend, heads);
        self.attn.o.rows(heads, &mut work.projected);
        let rows = &mut work.x[first * d..];
        add_into(rows, &work.projected);
        self.ff.residual(
            rows,
            &mut work.normed,
            &mut work.hidden,
            &mut work.projected,
        );
    }
}

/// What the decoder reads of one scene's latents: their keys (transposed)
/// and values in the first cross-attention, computed once per scene.
#[derive(Clone, Debug)]
pub struct CpuContext {
    kt: Vec<f32>,
    v: Vec<f32>,
    n: usize,
}

impl CpuContext {
    fn keys(&self) -> Keys<'_> {
        Keys {
            kt: &self.kt,
            stride: self.n,
            n: self.n,
            v: &self.v,
        }
    }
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
    /// The positions are added after the first cross-attention.
    late_positions: bool,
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
            late_positions: p.late_positions,
        }
    }

    /// The bytes of weights one draw reads: every layer but, unless the
    /// local points join the latents, the first block's key and value
    /// projections, which [`CpuDecoder::context`] applied once per scene.
    /// Why: whether they stay in the cache between draws is what separates
    /// a draw's time in a plan from its time in a loop (`cargo bench
    /// --bench models`, docs/experiments/speed.md).
    pub fn weight_bytes(&self) -> usize {
        let heads = [Some(&self.mean), Some(&self.log_std), self.weight.as_ref()];
        let joint = self.local_embed.is_some() && self.local_cross.is_none();
        let once_per_scene = if joint {
            0
        } else {
            self.cross.context_floats()
        };
        let floats = self.token_embed.floats() + self.position.len() + self.cross.floats()
            - once_per_scene
            + self.local_embed.as_ref().map_or(0, Head::floats)
            + self.local_cross.as_ref().map_or(0, Cross::floats)
            + self.blocks.iter().map(Causal::floats).sum::<usize>()
            + self.norm.floats()
            + heads.iter().flatten().map(|h| h.floats()).sum::<usize>();
        floats * std::mem::size_of::<f32>()
    }

    /// The latents' keys and values (`latents`: `[1, L, width]`).
    pub fn context(&self, latents: &Tensor<3>) -> CpuContext {
        self.context_of_rows(&values(latents.clone()))
    }

    /// The latents' keys and values, from their rows (`[L][width]`, as
    /// [`super::cpu_encoder::CpuEncoder::encode`] gives them).
    pub fn context_of_rows(&self, rows: &[f32]) -> CpuContext {
        let (mut normed, mut k_rows, mut kt, mut v) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        self.cross
            .context(rows, self.width, &mut normed, &mut k_rows, &mut kt, &mut v);
        CpuContext {
            kt,
            v,
            n: rows.len() / self.width.max(1),
        }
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
        self.decode_reusing(ctx, tokens, local, None)
    }

    /// [`CpuDecoder::decode`], taking the first block's rows from `rows`
    /// where it holds them and adding those it computes (`rows` belongs to
    /// one plan on `ctx`'s scene). The same mixture to the bit.
    pub fn decode_reusing(
        &self,
        ctx: &CpuContext,
        tokens: &[f32],
        local: &[f32],
        rows: Option<&mut RowCache>,
    ) -> (Vec<f32>, Vec<f32>, Vec<f32>) {
        WORK.with(|work| match work.try_borrow_mut() {
            Ok(mut work) => self.decode_with(ctx, tokens, local, rows, &mut work),
            // Only a decode inside a decode on one thread could get here.
            Err(_) => self.decode_with(ctx, tokens, local, rows, &mut Work::default()),
        })
    }

    /// The first cross-attention (to the latents alone) of `w.x`'s rows,
    /// through `cache`: rows it holds are copied, the others computed
    /// together and added to it.
    #[allow(clippy::too_many_arguments)]
    fn cross_reusing(
        &self,
        ctx: &CpuContext,
        tokens: &[f32],
        cache: &mut RowCache,
        w: &mut WorkRows,
        gathered: &mut Vec<f32>,
        missing: &mut Vec<usize>,
    ) {
        let d = self.width;
        let t = w.x.len() / d.max(1);
        let td = tokens.len() / t.max(1);
        // With the positions added after this block, a row depends on its
        // token alone, wherever it sits.
        let late = self.late_positions;
        let key = |r: usize| RowCache::key(if late { 0 } else { r }, &tokens[r * td..(r + 1) * td]);
        gathered.clear();
        missing.clear();
        for r in 0..t {
            match key(r).and_then(|k| cache.get(&k, d)) {
                Some(row) => {
                    w.x[r * d..(r + 1) * d].copy_from_slice(row);
                    cache.hits += 1;
                }
                None => {
                    gathered.extend_from_slice(&w.x[r * d..(r + 1) * d]);
                    missing.push(r);
                }
            }
        }
        if missing.is_empty() {
            return;
        }
        let mut sub = WorkRows {
            x: &mut gathered[..],
            normed: w.normed,
            q: w.q,
            heads: w.heads,
            projected: w.projected,
            hidden: w.hidden,
            attend: w.attend,
        };
        self.cross.forward(ctx.keys(), &mut sub);
        for (j, &r) in missing.iter().enumerate() {
            let row = &gathered[j * d..(j + 1) * d];
            w.x[r * d..(r + 1) * d].copy_from_slice(row);
            if let Some(k) = key(r) {
                cache.insert(k, row);
            }
        }
    }

    fn decode_with(
        &self,
        ctx: &CpuContext,
        tokens: &[f32],
        local: &[f32],
        row_cache: Option<&mut RowCache>,
        work: &mut Work,
    ) -> (Vec<f32>, Vec<f32>, Vec<f32>) {
        let w = self.width;
        self.token_embed.rows(tokens, &mut work.x);
        let t = work.x.len() / w.max(1);
        if !self.late_positions {
            add_into(&mut work.x, &self.position);
        }
        let has_points = match &self.local_embed {
            Some(embed) if !local.is_empty() => {
                embed.rows(local, &mut work.hidden, &mut work.points);
                let cross = self.local_cross.as_ref().unwrap_or(&self.cross);
                cross.context(
                    &work.points,
                    w,
                    &mut work.normed,
                    &mut work.k_rows,
                    &mut work.points_kt,
                    &mut work.points_v,
                );
                true
            }
            _ => false,
        };
        let Split {
            mut rows,
            points,
            kt,
            v,
            gathered,
            missing,
        } = work.split(w, 0);
        // The first block attends to the latents alone unless the local
        // points join them.
        if has_points && self.local_cross.is_none() {
            // The causal blocks' key buffers are free until they run.
            let joined = join_keys(ctx.keys(), points, w, kt, v);
            self.cross.forward(joined, &mut rows);
        } else if let Some(cache) = row_cache {
            self.cross_reusing(ctx, tokens, cache, &mut rows, gathered, missing);
        } else {
            self.cross.forward(ctx.keys(), &mut rows);
        }
        if self.late_positions {
            add_into(rows.x, &self.position);
        }
        let local_cross = self.local_cross.as_ref().filter(|_| has_points);
        if let Some(local_cross) = local_cross {
            local_cross.forward(points, &mut rows);
        }
        let last = t.saturating_sub(1);
        let n = self.blocks.len();
        for (b, blk) in self.blocks.iter().enumerate() {
            blk.forward(work, if b + 1 == n { last } else { 0 });
        }
        let row = &work.x[last * w..(last + 1) * w];
        self.norm.rows(row, &mut work.normed);
        let (lo, hi) = self.log_std_range;
        let head = |h: &Head, hidden: &mut Vec<f32>| {
            let mut out = Vec::new();
            h.rows(&work.normed, hidden, &mut out);
            out
        };
        let mean = head(&self.mean, &mut work.hidden);
        let mut log_std = head(&self.log_std, &mut work.hidden);
        log_std.iter_mut().for_each(|v| *v = v.clamp(lo, hi));
        let logits = match &self.weight {
            Some(h) if self.components > 1 => head(h, &mut work.hidden),
            _ => vec![0.0],
        };
        (logits, mean, log_std)
    }
}
