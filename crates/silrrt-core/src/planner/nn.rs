//! Nearest-neighbour search over configurations: an incremental k-d tree
//! that understands the project's metric (weighted coordinates, and a heading
//! that wraps around the circle).
//!
//! No crate on the allowed list offers a k-d tree with a circular coordinate,
//! so this one is written here. Queries are sub-linear on trees of random
//! samples; the search uses an explicit stack and reusable buffers, so after
//! warm-up neither insertion nor queries allocate.

use crate::config::{Config, MAX_DIMS};
use crate::geometry::angle::shortest_diff;
use crate::robot::{CoordKind, coord_delta};
use std::f64::consts::PI;

const NONE: u32 = u32::MAX;

/// An incremental k-d tree; point `i` is the `i`-th inserted.
#[derive(Clone, Debug)]
pub struct KdTree {
    kinds: [CoordKind; MAX_DIMS],
    /// Each coordinate's weight in the metric (1 for positions).
    weights: [f64; MAX_DIMS],
    /// Whether some coordinate is a heading, whose difference wraps.
    wraps: bool,
    dims: usize,
    points: Vec<Config>,
    left: Vec<u32>,
    right: Vec<u32>,
    axis: Vec<u8>,
    /// The tree's own search buffers ([`KdTree::nearest`], [`KdTree::k_nearest`]).
    scratch: SearchScratch,
}

/// A search's buffers, kept by a reader that searches a tree it holds
/// shared ([`KdTree::nearest_shared`]), so that its searches allocate
/// nothing after the first ones.
#[derive(Clone, Debug, Default)]
pub struct SearchScratch {
    stack: Vec<Frame>,
    scan: Vec<(f64, u32)>,
}

#[derive(Clone, Copy, Debug)]
struct Frame {
    node: u32,
    /// A lower bound on the squared distance from the query to the region.
    bound: f64,
    lo: [f64; MAX_DIMS],
    hi: [f64; MAX_DIMS],
}

/// Below this many points a linear scan beats the tree walk.
const LINEAR_SCAN_BELOW: usize = 96;

impl KdTree {
    /// An empty tree for configurations of `dims` coordinates of these kinds,
    /// with room for `capacity` points before it reallocates.
    pub fn new(kinds: [CoordKind; MAX_DIMS], dims: usize, capacity: usize) -> Self {
        let weights = std::array::from_fn(|i| match kinds[i] {
            CoordKind::Linear => 1.0,
            CoordKind::Circular(w) | CoordKind::Joint(w) => w,
        });
        let wraps = kinds[..dims]
            .iter()
            .any(|k| matches!(k, CoordKind::Circular(_)));
        KdTree {
            kinds,
            weights,
            wraps,
            dims,
            points: Vec::with_capacity(capacity),
            left: Vec::with_capacity(capacity),
            right: Vec::with_capacity(capacity),
            axis: Vec::with_capacity(capacity),
            scratch: SearchScratch {
                stack: Vec::with_capacity(64),
                scan: Vec::with_capacity(LINEAR_SCAN_BELOW),
            },
        }
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the tree is empty.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// Point `i`.
    pub fn point(&self, i: u32) -> &Config {
        &self.points[i as usize]
    }

    /// Squared metric distance.
    #[inline]
    pub fn distance_sq(&self, a: &Config, b: &Config) -> f64 {
        let mut s = 0.0;
        if self.wraps {
            for i in 0..self.dims {
                let d = coord_delta(self.kinds[i], a[i], b[i]);
                s += d * d;
            }
        } else {
            s = weighted_sq(&self.weights, a, b, self.dims);
        }
        s
    }

    /// The nearest of a few points (at least one) by one pass, the first
    /// of equals. Without a heading the distance is a fixed-size loop per
    /// dimension count, which the compiler unrolls.
    fn nearest_by_scan(&self, q: &Config) -> (f64, u32) {
        match (self.wraps, self.dims) {
            (false, 2) => self.scan_with(q, |w, a, b| weighted_sq(w, a, b, 2)),
            (false, 3) => self.scan_with(q, |w, a, b| weighted_sq(w, a, b, 3)),
            (false, 5) => self.scan_with(q, |w, a, b| weighted_sq(w, a, b, 5)),
            _ => self.scan_with(q, |_, a, b| self.distance_sq(a, b)),
        }
    }

    #[inline(always)]
    fn scan_with(
        &self,
        q: &Config,
        dist: impl Fn(&[f64; MAX_DIMS], &Config, &Config) -> f64,
    ) -> (f64, u32) {
        let w = &self.weights;
        let mut best = (dist(w, q, &self.points[0]), 0);
        for (i, p) in self.points.iter().enumerate().skip(1) {
            let d = dist(w, q, p);
            if d < best.0 {
                best = (d, i as u32);
            }
        }
        best
    }

    /// Inserts a point and returns its index. Circular coordinates must be
    /// wrapped to `[-pi, pi)` already.
    pub fn insert(&mut self, q: Config) -> u32 {
        let id = self.points.len() as u32;
        self.points.push(q);
        self.left.push(NONE);
        self.right.push(NONE);
        if id == 0 {
            self.axis.push(0);
            return id;
        }
        let mut node = 0usize;
        loop {
            let a = self.axis[node] as usize;
            let slot = if q[a] < self.points[node][a] {
                &mut self.left[node]
            } else {
                &mut self.right[node]
            };
            if *slot == NONE {
                *slot = id;
                let next_axis = (a + 1) % self.dims;
                self.axis.push(next_axis as u8);
                return id;
            }
            node = *slot as usize;
        }
    }

    /// The index and squared distance of the nearest point; `None` when empty.
    pub fn nearest(&mut self, q: &Config) -> Option<(u32, f64)> {
        self.with_own_scratch(|tree, scratch| tree.nearest_shared(q, scratch))
    }

    /// [`nearest`](Self::nearest) with the caller's scratch buffers instead
    /// of the tree's, for a reader that holds the tree shared (a sampler
    /// asking where an extension would start): the same search, so the same
    /// point, and no allocation once `scratch` has grown.
    pub fn nearest_shared(&self, q: &Config, scratch: &mut SearchScratch) -> Option<(u32, f64)> {
        let mut best = [(f64::INFINITY, NONE)];
        let mut len = 0;
        self.search_in(q, &mut best, &mut len, scratch);
        (len == 1).then_some((best[0].1, best[0].0))
    }

    /// The `k` nearest points as `(squared distance, index)`, closest first,
    /// written into `out` (cleared first).
    pub fn k_nearest(&mut self, q: &Config, k: usize, out: &mut Vec<(f64, u32)>) {
        out.clear();
        if k == 0 {
            return;
        }
        out.resize(k.min(self.points.len()), (f64::INFINITY, NONE));
        let mut len = 0;
        let cap = out.len();
        self.with_own_scratch(|tree, scratch| {
            tree.search_in(q, &mut out[..cap], &mut len, scratch)
        });
        out.truncate(len);
    }

    /// Runs `f` on the tree with the tree's own search buffers, lent out for
    /// the call (the searches read the tree shared and write the buffers).
    fn with_own_scratch<R>(&mut self, f: impl FnOnce(&KdTree, &mut SearchScratch) -> R) -> R {
        let mut scratch = std::mem::take(&mut self.scratch);
        let result = f(self, &mut scratch);
        self.scratch = scratch;
        result
    }

    /// Branch-and-bound search filling `best` (sorted, `len` used entries),
    /// in the buffers of `scratch`.
    fn search_in(
        &self,
        q: &Config,
        best: &mut [(f64, u32)],
        len: &mut usize,
        scratch: &mut SearchScratch,
    ) {
        let SearchScratch { stack, scan: all } = scratch;
        if self.points.is_empty() || best.is_empty() {
            return;
        }
        if self.points.len() < LINEAR_SCAN_BELOW && best.len() == 1 {
            best[0] = self.nearest_by_scan(q);
            *len = 1;
            return;
        }
        if self.points.len() < LINEAR_SCAN_BELOW {
            all.clear();
            all.extend(
                self.points
                    .iter()
                    .enumerate()
                    .map(|(i, p)| (self.distance_sq(q, p), i as u32)),
            );
            let k = best.len().min(all.len());
            if k < all.len() {
                all.select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0));
            }
            all[..k].sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
            best[..k].copy_from_slice(&all[..k]);
            *len = k;
            return;
        }
        let mut lo = [f64::NEG_INFINITY; MAX_DIMS];
        let mut hi = [f64::INFINITY; MAX_DIMS];
        for i in 0..self.dims {
            if let CoordKind::Circular(_) = self.kinds[i] {
                lo[i] = -PI;
                hi[i] = PI;
            }
        }
        stack.clear();
        stack.push(Frame {
            node: 0,
            bound: 0.0,
            lo,
            hi,
        });
        while let Some(f) = stack.pop() {
            let worst = if *len < best.len() {
                f64::INFINITY
            } else {
                best[best.len() - 1].0
            };
            if f.bound >= worst {
                continue;
            }
            let n = f.node as usize;
            let d = self.distance_sq(q, &self.points[n]);
            offer(best, len, d, f.node);
            let a = self.axis[n] as usize;
            let split = self.points[n][a];
            let kind = self.kinds[a];
            let (mut left_hi, mut right_lo) = (f.hi, f.lo);
            left_hi[a] = split;
            right_lo[a] = split;
            let before = axis_gap(kind, q[a], f.lo[a], f.hi[a]);
            let left_gap = axis_gap(kind, q[a], f.lo[a], split);
            let right_gap = axis_gap(kind, q[a], split, f.hi[a]);
            let left = Frame {
                node: self.left[n],
                bound: f.bound - before * before + left_gap * left_gap,
                lo: f.lo,
                hi: left_hi,
            };
            let right = Frame {
                node: self.right[n],
                bound: f.bound - before * before + right_gap * right_gap,
                lo: right_lo,
                hi: f.hi,
            };
            let (near, far) = if q[a] < split {
                (left, right)
            } else {
                (right, left)
            };
            // Push far first so the near side is explored first.
            if far.node != NONE && far.bound < worst {
                stack.push(far);
            }
            if near.node != NONE {
                stack.push(near);
            }
        }
    }
}

/// The squared weighted distance over the first `n` coordinates, for a
/// metric without a heading (the same values as `coord_delta`, bit for
/// bit). Inlined, a constant `n` unrolls the loop.
#[inline(always)]
fn weighted_sq(w: &[f64; MAX_DIMS], a: &Config, b: &Config, n: usize) -> f64 {
    let (a, b) = (a.slots(), b.slots());
    let mut s = 0.0;
    for i in 0..n.min(MAX_DIMS) {
        let d = w[i] * (b[i] - a[i]);
        s += d * d;
    }
    s
}

/// The weighted distance from `x` to the interval `[lo, hi]` along one axis
/// (0 inside; along the circle for a heading).
fn axis_gap(kind: CoordKind, x: f64, lo: f64, hi: f64) -> f64 {
    match kind {
        CoordKind::Linear => (lo - x).max(x - hi).max(0.0),
        CoordKind::Joint(w) => w * (lo - x).max(x - hi).max(0.0),
        CoordKind::Circular(w) => {
            if x >= lo && x <= hi {
                0.0
            } else {
                w * shortest_diff(x, lo).abs().min(shortest_diff(x, hi).abs())
            }
        }
    }
}

/// Inserts `(d, id)` into the sorted `best[..len]`, keeping at most `best.len()`.
fn offer(best: &mut [(f64, u32)], len: &mut usize, d: f64, id: u32) {
    let cap = best.len();
    if *len == cap && d >= best[cap - 1].0 {
        return;
    }
    let mut i = if *len < cap { *len } else { cap - 1 };
    if *len < cap {
        *len += 1;
    }
    while i > 0 && best[i - 1].0 > d {
        best[i] = best[i - 1];
        i -= 1;
    }
    best[i] = (d, id);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Bounds;
    use crate::robot::{Rigid2d, Robot, Snake2d};
    use proptest::prelude::*;
    use rand::SeedableRng;

    fn brute(robot: &Robot, pts: &[Config], q: &Config, k: usize) -> Vec<f64> {
        let mut d: Vec<f64> = pts.iter().map(|p| robot.distance_sq(q, p)).collect();
        d.sort_by(f64::total_cmp);
        d.truncate(k);
        d
    }

    fn check_against_brute(robot: Robot, n: usize, seed: u64, k: usize) {
        let bounds = Bounds::cube(robot.workspace_dims(), 0.0, 32.0);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut tree = KdTree::new(robot.coord_kinds(), robot.dims(), n);
        let mut pts = Vec::new();
        for _ in 0..n {
            let p = robot.sample_uniform(&bounds, &mut rng);
            tree.insert(p);
            pts.push(p);
        }
        let (mut out, mut scratch) = (Vec::new(), SearchScratch::default());
        for _ in 0..20 {
            let q = robot.sample_uniform(&bounds, &mut rng);
            tree.k_nearest(&q, k, &mut out);
            let got: Vec<f64> = out.iter().map(|x| x.0).collect();
            let want = brute(&robot, &pts, &q, k);
            assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(&want) {
                assert!((g - w).abs() < 1e-9, "{got:?} vs {want:?}");
            }
            let (i, d) = tree.nearest(&q).unwrap();
            assert!((d - want[0]).abs() < 1e-9);
            assert!((robot.distance_sq(&q, &pts[i as usize]) - d).abs() < 1e-9);
            // The shared search finds the same point, ties included.
            assert_eq!(tree.nearest_shared(&q, &mut scratch), Some((i, d)));
        }
    }

    proptest! {
        #[test]
        fn matches_brute_force(n in 1usize..300, seed in 0u64..1000, k in 1usize..20, which in 0usize..4) {
            let robot = [
                Robot::Point2d,
                Robot::Point3d,
                Robot::Rigid2d(Rigid2d { half_extents: [1.0, 1.0], angle_weight: 3.0, ..Rigid2d::default() }),
                Robot::Snake2d(Snake2d::default()),
            ][which];
            check_against_brute(robot, n, seed, k);
        }
    }

    #[test]
    fn wraps_across_the_heading_seam() {
        let robot = Robot::Rigid2d(Rigid2d {
            half_extents: [1.0, 1.0],
            angle_weight: 10.0,
            ..Rigid2d::default()
        });
        let mut t = KdTree::new(robot.coord_kinds(), 3, 4);
        let far_in_linear_terms = Config::from_slice(&[5.0, 5.0, 3.1]).unwrap();
        let near_in_theta = Config::from_slice(&[5.0, 5.0, 0.0]).unwrap();
        t.insert(near_in_theta);
        t.insert(far_in_linear_terms);
        let q = Config::from_slice(&[5.0, 5.0, -3.1]).unwrap();
        assert_eq!(t.nearest(&q).unwrap().0, 1);
    }
}
