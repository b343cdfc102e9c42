//! The arithmetic of the CPU decoder ([`super::cpu_decoder`]): a
//! row-times-matrix product, layer norm, GELU and softmax, each compiled
//! for AVX-512, for AVX2 with FMA, for AVX, for SSE4.1 and for NEON beside
//! the portable build, and chosen at run time by `multiversion`.
//!
//! Why: the decoder's layers are 64 wide, so a general matrix library
//! spends more on packing than on arithmetic, and `libm`'s `erff` and
//! `expf` are scalar calls with branches, one per activation. Here a row's
//! accumulators stay in registers while each weight is read once, the sums
//! of a norm run in eight lanes, and `exp` and `erf` are branch-free
//! polynomials that the compiler vectorises. Their accuracy (a few 1e-7)
//! is tested against `libm` below; the decoder as a whole is tested
//! against burn to 1e-5 (`tests/models.rs`).

use multiversion::multiversion;
use multiversion::target::target_cfg_f;

/// Compiles a kernel for AVX-512, AVX2 with FMA, AVX, SSE4.1 and NEON
/// beside the portable build, picked once at run time: the one list of
/// targets every kernel here shares.
macro_rules! kernel {
    ($kernel:item) => {
        #[multiversion(targets(
            "x86_64+avx512f+avx512vl+avx2+fma",
            "x86_64+avx2+fma",
            "x86_64+avx",
            "x86_64+sse4.1",
            "aarch64+neon"
        ))]
        $kernel
    };
}

/// `a·b + c`, fused where the selected target has FMA (one rounding, and
/// one instruction), else a multiply and an add: `f32::mul_add` without
/// hardware FMA is a slow software routine.
#[inline(always)]
fn madd<const FUSED: bool>(a: f32, b: f32, c: f32) -> f32 {
    if FUSED { a.mul_add(b, c) } else { a * b + c }
}

/// One tile of the product: `R` rows by `N` output columns, held in `R·N`
/// accumulators (eight AVX registers for the shapes used), so that each
/// weight is read once for `R` rows.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn tile<const R: usize, const N: usize, const FUSED: bool>(
    x: &[f32],
    d_in: usize,
    w: &[f32],
    stride: usize,
    col: usize,
    bias: &[f32],
    y: &mut [f32],
    d_out: usize,
) {
    let rows: [&[f32]; R] = std::array::from_fn(|r| &x[r * d_in..(r + 1) * d_in]);
    let mut acc = [[0.0f32; N]; R];
    for a in acc.iter_mut() {
        a.copy_from_slice(&bias[col..col + N]);
    }
    for i in 0..d_in {
        let wrow = &w[i * stride + col..i * stride + col + N];
        for (a, xr) in acc.iter_mut().zip(rows) {
            let xi = xr[i];
            for (av, &wv) in a.iter_mut().zip(wrow) {
                *av = madd::<FUSED>(xi, wv, *av);
            }
        }
    }
    for (r, a) in acc.iter().enumerate() {
        y[r * d_out + col..r * d_out + col + N].copy_from_slice(a);
    }
}

/// All output columns of `R` rows: tiles `N` wide, then 32, 16 and 8 (a
/// head's 16 values, or 32 or 48 scores, stay in whole AVX registers),
/// then 4, then 1. Each output's sum runs over `d_in` in the same order
/// whatever the tile, so the width changes no result.
#[inline(always)]
fn row_block<const R: usize, const N: usize, const FUSED: bool>(
    x: &[f32],
    d_in: usize,
    w: &[f32],
    stride: usize,
    bias: &[f32],
    y: &mut [f32],
) {
    let d_out = bias.len();
    let mut col = 0;
    while col + N <= d_out {
        tile::<R, N, FUSED>(x, d_in, w, stride, col, bias, y, d_out);
        col += N;
    }
    if N > 32 {
        while col + 32 <= d_out {
            tile::<R, 32, FUSED>(x, d_in, w, stride, col, bias, y, d_out);
            col += 32;
        }
    }
    if N > 16 {
        while col + 16 <= d_out {
            tile::<R, 16, FUSED>(x, d_in, w, stride, col, bias, y, d_out);
            col += 16;
        }
    }
    if N > 8 {
        while col + 8 <= d_out {
            tile::<R, 8, FUSED>(x, d_in, w, stride, col, bias, y, d_out);
            col += 8;
        }
    }
    while col + 4 <= d_out {
        tile::<R, 4, FUSED>(x, d_in, w, stride, col, bias, y, d_out);
        col += 4;
    }
    while col < d_out {
        tile::<R, 1, FUSED>(x, d_in, w, stride, col, bias, y, d_out);
        col += 1;
    }
}

/// [`product`] with tiles `N6` wide for blocks of six and four rows, `N2`
/// for two and `N1` for one: twelve, eight and four 256-bit accumulators
/// at 16, 32 and 64, as many 512-bit ones at twice that (64 at most).
#[inline(always)]
fn product_rows<const FUSED: bool, const N6: usize, const N2: usize, const N1: usize>(
    x: &[f32],
    d_in: usize,
    w: &[f32],
    stride: usize,
    bias: &[f32],
    y: &mut [f32],
) {
    let d_out = bias.len();
    if d_in == 0 || d_out == 0 {
        return;
    }
    let n = (x.len() / d_in).min(y.len() / d_out);
    let mut r = 0;
    // Six rows (a full decoder query: the target and five nodes) in twelve
    // accumulators read each weight once, where four then two read it
    // twice.
    while r + 6 <= n {
        let (xs, ys) = (&x[r * d_in..], &mut y[r * d_out..]);
        row_block::<6, N6, FUSED>(xs, d_in, w, stride, bias, ys);
        r += 6;
    }
    while r + 4 <= n {
        let (xs, ys) = (&x[r * d_in..], &mut y[r * d_out..]);
        row_block::<4, N6, FUSED>(xs, d_in, w, stride, bias, ys);
        r += 4;
    }
    while r + 2 <= n {
        let (xs, ys) = (&x[r * d_in..], &mut y[r * d_out..]);
        row_block::<2, N2, FUSED>(xs, d_in, w, stride, bias, ys);
        r += 2;
    }
    if r < n {
        let (xs, ys) = (&x[r * d_in..], &mut y[r * d_out..]);
        row_block::<1, N1, FUSED>(xs, d_in, w, stride, bias, ys);
    }
}

kernel! {
    /// `y[r] = x[r]·W + bias` for every row `r`.
    ///
    /// `x` holds rows of `d_in` and `y` rows of `bias.len()`; row `i` of `W`
    /// starts at `w[i * stride]` and its first `bias.len()` values are used
    /// (so a slice of `W`'s columns is passed by offsetting `w`). Every target
    /// gives the same values to the bit: each output's sum runs over `d_in` in
    /// the same order whatever the tile.
    pub fn product(x: &[f32], d_in: usize, w: &[f32], stride: usize, bias: &[f32], y: &mut [f32]) {
        let wide = target_cfg_f!(target_feature = "avx512f");
        let fused = target_cfg_f!(target_feature = "fma");
        match (wide, fused) {
            (true, _) => product_rows::<true, 32, 64, 64>(x, d_in, w, stride, bias, y),
            (false, true) => product_rows::<true, 16, 32, 64>(x, d_in, w, stride, bias, y),
            (false, false) => product_rows::<false, 16, 32, 64>(x, d_in, w, stride, bias, y),
        }
    }
}

/// `v` reduced by `op` in eight lanes after mapping each value by `f`: the
/// lanes vectorise, and the order differs from a left-to-right reduction by
/// rounding only (a sum) or not at all (a maximum).
#[inline(always)]
fn lanes(v: &[f32], init: f32, f: impl Fn(f32) -> f32, op: impl Fn(f32, f32) -> f32) -> f32 {
    let mut l = [init; 8];
    let chunks = v.chunks_exact(8);
    let tail = chunks.remainder().iter().fold(init, |a, &x| op(a, f(x)));
    for c in chunks {
        for (a, &x) in l.iter_mut().zip(c) {
            *a = op(*a, f(x));
        }
    }
    let all = op(
        op(op(l[0], l[4]), op(l[1], l[5])),
        op(op(l[2], l[6]), op(l[3], l[7])),
    );
    op(all, tail)
}

kernel! {
    /// Layer norm of every row of `x` (rows of `gamma.len()`) into `y`, with
    /// burn's biased variance and `epsilon`.
    pub fn layer_norm(x: &[f32], gamma: &[f32], beta: &[f32], epsilon: f32, y: &mut [f32]) {
        let d = gamma.len();
        if d == 0 {
            return;
        }
        let add = |a: f32, b: f32| a + b;
        for (xr, yr) in x.chunks_exact(d).zip(y.chunks_exact_mut(d)) {
            let mean = lanes(xr, 0.0, |v| v, add) / d as f32;
            let var = lanes(xr, 0.0, |v| (v - mean) * (v - mean), add) / d as f32;
            let inv = 1.0 / (var + epsilon).sqrt();
            for (o, (&v, (&g, &b))) in yr.iter_mut().zip(xr.iter().zip(gamma.iter().zip(beta))) {
                *o = (v - mean) * inv * g + b;
            }
        }
    }
}

/// `eˣ` for `x ≤ 0` (larger arguments are clamped to 0): `2ⁿ·p(r)` with
/// `n = round(x·log₂e)`, `r = x − n·ln 2` in two parts, and `p` the Taylor
/// polynomial of degree 6 (truncation error under 1.3e-7 of the value on
/// `|r| ≤ ln2/2`).
/// Below −87 it returns about 1.6e-38, not 0, which no caller can tell
/// apart.
#[inline(always)]
fn exp_nonpositive(x: f32) -> f32 {
    const LOG2E: f32 = std::f32::consts::LOG2_E;
    const LN2_HI: f32 = 0.693_359_4;
    const LN2_LO: f32 = -2.121_944_4e-4;
    // 1.5·2²³: adding and subtracting it rounds to the nearest integer.
    const ROUND: f32 = 12_582_912.0;
    let x = x.clamp(-87.0, 0.0);
    let biased = x * LOG2E + ROUND;
    let n = biased - ROUND;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let mut p = 1.0 / 720.0;
    for c in [1.0 / 120.0, 1.0 / 24.0, 1.0 / 6.0, 0.5, 1.0, 1.0] {
        p = p * r + c;
    }
    // `n` as an integer, read from the bits of `biased` (whose unit in the
    // last place is 1, so its low bits count `n` up from ROUND's): integer
    // lanes, where `n as i32` is a scalar conversion per value with
    // saturation checks that keeps the loop from vectorising.
    let n_int = biased.to_bits() as i32 - ROUND.to_bits() as i32;
    let scale = f32::from_bits(((n_int + 127) as u32) << 23);
    p * scale
}

/// `erf(x)` by Abramowitz and Stegun's 7.1.26 (absolute error under
/// 1.5e-7), branch-free.
#[inline(always)]
fn erf(x: f32) -> f32 {
    const P: f32 = 0.327_591_1;
    const A: [f32; 5] = [
        0.254_829_6,
        -0.284_496_74,
        1.421_413_8,
        -1.453_152,
        1.061_405_4,
    ];
    let ax = x.abs();
    let t = 1.0 / (1.0 + P * ax);
    let mut poly = A[4];
    for &a in A[..4].iter().rev() {
        poly = poly * t + a;
    }
    let y = 1.0 - poly * t * exp_nonpositive(-ax * ax);
    y.copysign(x)
}

kernel! {
    /// GELU in the erf form, `x·(1 + erf(x/√2))/2`, in place.
    pub fn gelu(x: &mut [f32]) {
        for v in x.iter_mut() {
            *v = 0.5 * *v * (1.0 + erf(*v * std::f32::consts::FRAC_1_SQRT_2));
        }
    }
}

/// The softmax of `x` in place, `x` first multiplied by `scale`.
#[inline(always)]
fn softmax_in(x: &mut [f32], scale: f32) {
    // In lanes: a left-to-right fold would be a chain of dependent steps.
    let top = lanes(x, f32::NEG_INFINITY, |v| v, f32::max);
    for v in x.iter_mut() {
        *v = exp_nonpositive((*v - top) * scale);
    }
    let inv = 1.0 / lanes(x, 0.0, |v| v, |a, b| a + b);
    for v in x.iter_mut() {
        *v *= inv;
    }
}

kernel! {
    /// The softmax of each row of `x` (rows of `n`) in place, the values first
    /// multiplied by `scale`. Row `r` takes the softmax of its first
    /// `min(first + r + 1, n)` values and the rest become 0: the rows of a
    /// causal attention from row `first` on (`first = n` for whole rows). One
    /// call for all the rows of a head, where a call per row spent more on the
    /// call than on its 16 or 32 values.
    pub fn softmax_rows(x: &mut [f32], n: usize, first: usize, scale: f32) {
        if n == 0 {
            return;
        }
        for (r, row) in x.chunks_exact_mut(n).enumerate() {
            let reach = first.saturating_add(r + 1).min(n);
            let (live, masked) = row.split_at_mut(reach);
            softmax_in(live, scale);
            masked.fill(0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(lo: f32, hi: f32, n: usize) -> impl Iterator<Item = f32> {
        (0..=n).map(move |i| lo + (hi - lo) * i as f32 / n as f32)
    }

    #[test]
    fn exp_matches_libm_in_relative_error() {
        for x in grid(-87.0, 0.0, 20_000) {
            let (a, b) = (exp_nonpositive(x), libm::expf(x));
            assert!((a - b).abs() <= 3e-7 * b, "exp({x}): {a} vs {b}");
        }
        assert_eq!(exp_nonpositive(0.0), 1.0);
        assert!(exp_nonpositive(-1e4) < 1e-37);
    }

    #[test]
    fn gelu_matches_the_libm_erf_form() {
        let xs: Vec<f32> = grid(-12.0, 12.0, 24_001).collect();
        let mut ours = xs.clone();
        gelu(&mut ours);
        for (&x, &g) in xs.iter().zip(&ours) {
            let want = 0.5 * x * (1.0 + libm::erff(x / std::f32::consts::SQRT_2));
            assert!(
                (g - want).abs() <= 3e-7 * (1.0 + x.abs()),
                "gelu({x}): {g} vs {want}"
            );
        }
    }

    #[test]
    fn the_product_matches_a_plain_loop_for_every_tile_shape() {
        // 64 + 16 + 8 + 4 + 3 output columns, taken from a wider matrix:
        // every tile width of every row block.
        let (d_in, d_out, stride) = (5, 95, 98);
        let w: Vec<f32> = (0..d_in * stride)
            .map(|i| ((i * 7 % 13) as f32 - 6.0) / 5.0)
            .collect();
        let bias: Vec<f32> = (0..d_out).map(|j| j as f32 / 10.0).collect();
        // 1 to 13 rows: every row block (six, four, two, one) and their
        // sequences.
        for rows in 1..=13 {
            let x: Vec<f32> = (0..rows * d_in).map(|i| (i % 9) as f32 - 3.5).collect();
            let mut y = vec![0.0; rows * d_out];
            product(&x, d_in, &w[2..], stride, &bias, &mut y);
            for r in 0..rows {
                // The row alone gives the same values to the bit: the row
                // blocks change no result, so neither does a query's length.
                let mut alone = vec![0.0; d_out];
                let xr = &x[r * d_in..(r + 1) * d_in];
                product(xr, d_in, &w[2..], stride, &bias, &mut alone);
                assert_eq!(
                    &y[r * d_out..(r + 1) * d_out],
                    &alone[..],
                    "{rows} rows, row {r}"
                );
                for j in 0..d_out {
                    let want: f32 = bias[j]
                        + (0..d_in)
                            .map(|i| x[r * d_in + i] * w[2 + i * stride + j])
                            .sum::<f32>();
                    assert!((y[r * d_out + j] - want).abs() < 1e-4, "row {r} col {j}");
                }
            }
        }
    }

    #[test]
    fn the_wide_tiles_give_the_narrow_tiles_values_to_the_bit() {
        // What lets the AVX-512 build plan as the AVX2 build does: the
        // 512-bit tile widths change no value, for any column count.
        let d_in = 37;
        for d_out in [1, 5, 16, 31, 48, 64, 95, 130, 256] {
            let w: Vec<f32> = (0..d_in * d_out)
                .map(|i| ((i * 31 % 97) as f32 - 48.0) / 17.0)
                .collect();
            let bias: Vec<f32> = (0..d_out).map(|j| (j as f32).sin()).collect();
            for rows in [1, 2, 3, 4, 6, 7, 11] {
                let x: Vec<f32> = (0..rows * d_in)
                    .map(|i| ((i as f32) * 0.713).cos())
                    .collect();
                let mut narrow = vec![0.0; rows * d_out];
                let mut wide = vec![0.0; rows * d_out];
                product_rows::<true, 16, 32, 64>(&x, d_in, &w, d_out, &bias, &mut narrow);
                product_rows::<true, 32, 64, 64>(&x, d_in, &w, d_out, &bias, &mut wide);
                assert_eq!(narrow, wide, "{rows} rows of {d_out}");
                let mut chosen = vec![0.0; rows * d_out];
                product(&x, d_in, &w, d_out, &bias, &mut chosen);
                assert_eq!(narrow, chosen, "{rows} rows of {d_out}, dispatched");
            }
        }
    }

    #[test]
    fn layer_norm_and_softmax_match_their_definitions() {
        let x: Vec<f32> = (0..2 * 19).map(|i| (i as f32 * 0.37).sin() * 3.0).collect();
        let gamma: Vec<f32> = (0..19).map(|i| 1.0 + i as f32 / 19.0).collect();
        let beta = vec![0.25; 19];
        let mut y = vec![0.0; x.len()];
        layer_norm(&x, &gamma, &beta, 1e-5, &mut y);
        for (xr, yr) in x.chunks(19).zip(y.chunks(19)) {
            let mean = xr.iter().sum::<f32>() / 19.0;
            let var = xr.iter().map(|v| (v - mean).powi(2)).sum::<f32>() / 19.0;
            for j in 0..19 {
                let want = (xr[j] - mean) / (var + 1e-5).sqrt() * gamma[j] + beta[j];
                assert!((yr[j] - want).abs() < 1e-5);
            }
        }
        // Two rows of four: whole rows, then a causal reach from row 1
        // (row 0 reads two values, row 1 three).
        let row = [1.0f32, 3.0, -2.0, 0.5];
        for (first, reach) in [(4, [4, 4]), (1, [2, 3])] {
            let mut s: Vec<f32> = row.iter().chain(&row).copied().collect();
            softmax_rows(&mut s, 4, first, 0.5);
            for (got, len) in s.chunks(4).zip(reach) {
                let e: Vec<f32> = row[..len].iter().map(|v| (v * 0.5).exp()).collect();
                let total: f32 = e.iter().sum();
                for (a, b) in got.iter().zip(&e) {
                    assert!((a - b / total).abs() < 1e-6, "{got:?}");
                }
                assert!(got[len..].iter().all(|&v| v == 0.0), "{got:?}");
            }
        }
    }
}
