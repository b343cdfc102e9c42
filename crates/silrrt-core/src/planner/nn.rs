//! Nearest-neighbour search over configurations: an incremental k-d tree
//! that understands the project's metric (weighted coordinates, and a heading
//! that wraps around the circle).
//!
//! No crate on the allowed list offers a k-d tree with a circular coordinate,
//! so this one is written here. Points live in buckets of up to
//! eight at the leaves, each a contiguous run of configurations, and a
//! full bucket splits at its median along its widest coordinate. A query
//! walks the splits by branch and bound and scans the buckets it cannot
//! rule out: a scan is a short loop over adjacent memory that the processor
//! predicts, where a walk through single points branches at every one.
//! Answers are exact and independent of the tree's shape: the nearest
//! points by distance, the lower index first among equal distances, as a
//! linear scan would give. The search uses an explicit stack and reusable
//! buffers, so after warm-up queries do not allocate.

use crate::config::{Config, MAX_DIMS};
use crate::geometry::angle::shortest_diff;
use crate::robot::CoordKind;
use std::f64::consts::PI;

/// Below this many points a linear scan beats the tree walk.
const LINEAR_SCAN_BELOW: usize = 96;

/// The most points a bucket holds before it splits.
const BUCKET: usize = 8;

/// An incremental k-d tree; point `i` is the `i`-th inserted.
#[derive(Clone, Debug)]
pub struct KdTree {
    kinds: [CoordKind; MAX_DIMS],
    /// Each coordinate's weight in the metric (1 for positions).
    weights: [f64; MAX_DIMS],
    /// Which coordinates are headings, whose differences wrap.
    circular: [bool; MAX_DIMS],
    dims: usize,
    /// The points by index.
    points: Vec<Config>,
    /// The splits and leaves; node 0 is the root.
    nodes: Vec<Node>,
    /// The leaves' buckets.
    buckets: Vec<Bucket>,
    /// The tree's own search buffers ([`KdTree::nearest`], [`KdTree::k_nearest`]).
    scratch: SearchScratch,
}

/// A node of the tree: a split or a leaf.
#[derive(Clone, Copy, Debug)]
enum Node {
    /// Points with `q[axis] < value` lie under `left`, the others under `right`.
    Split {
        axis: u8,
        value: f64,
        left: u32,
        right: u32,
    },
    /// The points of bucket `.0`.
    Leaf(u32),
}

/// A leaf's points, their configurations side by side for the scan,
/// inline up to one past `BUCKET` (the point that makes it split).
#[derive(Clone, Debug)]
struct Bucket {
    len: usize,
    ids: [u32; BUCKET + 1],
    points: [Config; BUCKET + 1],
    /// The points that came after the bucket filled with points it could
    /// not split (all equal: a configuration inserted again and again).
    /// They are scanned like the others; such a bucket does not split.
    extra: Vec<(u32, Config)>,
}

impl Bucket {
    fn new(dims: usize) -> Bucket {
        Bucket {
            len: 0,
            ids: [NONE; BUCKET + 1],
            points: [Config::zeros(dims); BUCKET + 1],
            extra: Vec::new(),
        }
    }

    fn push(&mut self, id: u32, q: Config) {
        if self.len < BUCKET + 1 {
            self.ids[self.len] = id;
            self.points[self.len] = q;
            self.len += 1;
        } else {
            self.extra.push((id, q));
        }
    }

    /// The points, in the order they came.
    fn iter(&self) -> impl Iterator<Item = (u32, &Config)> {
        let inline = self.ids[..self.len]
            .iter()
            .copied()
            .zip(&self.points[..self.len]);
        inline.chain(self.extra.iter().map(|(id, q)| (*id, q)))
    }
}

/// A search's buffers, kept by a reader that searches a tree it holds
/// shared ([`KdTree::nearest_shared`]), so that its searches allocate
/// nothing after the first ones: a stack of cells for each dimension.
#[derive(Clone, Debug, Default)]
pub struct SearchScratch {
    d1: Vec<Frame<1>>,
    d2: Vec<Frame<2>>,
    d3: Vec<Frame<3>>,
    d4: Vec<Frame<4>>,
    d5: Vec<Frame<MAX_DIMS>>,
}

/// A subtree still to search, and the cell its points lie in.
#[derive(Clone, Copy, Debug)]
struct Frame<const D: usize> {
    node: u32,
    /// A lower bound on the squared distance from the query to the cell.
    bound: f64,
    lo: [f64; D],
    hi: [f64; D],
}

impl KdTree {
    /// An empty tree for configurations of `dims` coordinates of these kinds,
    /// with room for `capacity` points before it reallocates.
    pub fn new(kinds: [CoordKind; MAX_DIMS], dims: usize, capacity: usize) -> Self {
        let weights = std::array::from_fn(|i| match kinds[i] {
            CoordKind::Linear => 1.0,
            CoordKind::Circular(w) | CoordKind::Joint(w) => w,
        });
        let circular =
            std::array::from_fn(|i| i < dims && matches!(kinds[i], CoordKind::Circular(_)));
        // The buckets grow as the tree does: a small plan's tree stays
        // small, whatever its capacity.
        let buckets = vec![Bucket::new(dims)];
        let nodes = vec![Node::Leaf(0)];
        KdTree {
            kinds,
            weights,
            circular,
            dims,
            points: Vec::with_capacity(capacity),
            nodes,
            buckets,
            scratch: SearchScratch::default(),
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
        for i in 0..self.dims {
            let d = self.delta(i, a, b);
            s += d * d;
        }
        s
    }

    /// The weighted difference `b - a` along coordinate `i`, the value
    /// `coord_delta` gives (a position's weight of 1 multiplies exactly).
    #[inline(always)]
    fn delta(&self, i: usize, a: &Config, b: &Config) -> f64 {
        let (a, b) = (a.slots()[i], b.slots()[i]);
        if self.circular[i] {
            self.weights[i] * shortest_diff(a, b)
        } else {
            self.weights[i] * (b - a)
        }
    }

    /// [`distance_sq`](Self::distance_sq) over a constant `D` coordinates,
    /// so that the loop unrolls: the same sum, term by term.
    #[inline(always)]
    fn distance_sq_of<const D: usize>(&self, a: &Config, b: &Config) -> f64 {
        let mut s = 0.0;
        for i in 0..D {
            let d = self.delta(i, a, b);
            s += d * d;
        }
        s
    }

    /// Inserts a point and returns its index. Circular coordinates must be
    /// wrapped to `[-pi, pi)` already.
    pub fn insert(&mut self, q: Config) -> u32 {
        let id = self.points.len() as u32;
        self.points.push(q);
        let mut at = 0usize;
        let leaf = loop {
            match self.nodes[at] {
                Node::Split {
                    axis,
                    value,
                    left,
                    right,
                } => {
                    at = if q[axis as usize] < value {
                        left
                    } else {
                        right
                    } as usize
                }
                Node::Leaf(b) => break b as usize,
            }
        };
        let bucket = &mut self.buckets[leaf];
        bucket.push(id, q);
        if bucket.len > BUCKET && bucket.extra.is_empty() {
            self.split(at, leaf);
        }
        id
    }

    /// Splits the full leaf `at` (bucket `leaf`) at the median of its
    /// widest coordinate; a bucket of equal points stays whole.
    fn split(&mut self, at: usize, leaf: usize) {
        let full = &self.buckets[leaf];
        let Some((axis, value)) = self.split_of(&full.points[..full.len]) else {
            return;
        };
        let old = std::mem::replace(&mut self.buckets[leaf], Bucket::new(self.dims));
        let mut high = Bucket::new(self.dims);
        for (id, q) in old.iter() {
            if q[axis] < value {
                self.buckets[leaf].push(id, *q);
            } else {
                high.push(id, *q);
            }
        }
        let high_bucket = self.buckets.len() as u32;
        self.buckets.push(high);
        let left = self.nodes.len() as u32;
        self.nodes.push(Node::Leaf(leaf as u32));
        self.nodes.push(Node::Leaf(high_bucket));
        self.nodes[at] = Node::Split {
            axis: axis as u8,
            value,
            left,
            right: left + 1,
        };
    }

    /// The axis and value a bucket splits at: the coordinate of the widest
    /// weighted spread that leaves points on both sides of its median.
    fn split_of(&self, points: &[Config]) -> Option<(usize, f64)> {
        let mut axes = [(0.0, 0usize); MAX_DIMS];
        for (a, slot) in axes.iter_mut().enumerate().take(self.dims) {
            let (lo, hi) = points
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), q| {
                    (l.min(q[a]), h.max(q[a]))
                });
            *slot = (self.weights[a] * (hi - lo), a);
        }
        let axes = &mut axes[..self.dims];
        axes.sort_unstable_by(|x, y| y.0.total_cmp(&x.0).then(x.1.cmp(&y.1)));
        let mut values = [0.0; BUCKET + 1];
        let values = &mut values[..points.len().min(BUCKET + 1)];
        for &(spread, a) in axes.iter() {
            if spread <= 0.0 {
                break;
            }
            for (v, q) in values.iter_mut().zip(points) {
                *v = q[a];
            }
            values.sort_unstable_by(f64::total_cmp);
            let median = values[values.len() / 2];
            // Points below the median go left; when the median is the
            // smallest value, the next larger value splits instead.
            let value = if values[0] < median {
                median
            } else {
                match values.iter().find(|&&v| v > median) {
                    Some(&v) => v,
                    None => continue,
                }
            };
            return Some((a, value));
        }
        None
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

    /// Fills `best` (sorted, `len` used entries) with the nearest points, by
    /// the walk of the tree's dimension.
    fn search_in(
        &self,
        q: &Config,
        best: &mut [(f64, u32)],
        len: &mut usize,
        scratch: &mut SearchScratch,
    ) {
        if self.points.is_empty() || best.is_empty() {
            return;
        }
        match self.dims {
            1 => self.search_of(q, best, len, &mut scratch.d1),
            2 => self.search_of(q, best, len, &mut scratch.d2),
            3 => self.search_of(q, best, len, &mut scratch.d3),
            4 => self.search_of(q, best, len, &mut scratch.d4),
            _ => self.search_of(q, best, len, &mut scratch.d5),
        }
    }

    /// [`search_in`](Self::search_in) for `D` coordinates: a scan of a
    /// small tree, else the walk.
    fn search_of<const D: usize>(
        &self,
        q: &Config,
        best: &mut [(f64, u32)],
        len: &mut usize,
        stack: &mut Vec<Frame<D>>,
    ) {
        if self.points.len() < LINEAR_SCAN_BELOW {
            self.scan::<D>(q, best, len);
        } else {
            self.walk(q, best, len, stack);
        }
    }

    /// Every point in turn, for a tree too small for the walk to pay.
    fn scan<const D: usize>(&self, q: &Config, best: &mut [(f64, u32)], len: &mut usize) {
        if best.len() == 1 {
            // The nearest: a running minimum, the first of equals.
            let mut b = (f64::INFINITY, NONE);
            for (id, p) in self.points.iter().enumerate() {
                let d = self.distance_sq_of::<D>(q, p);
                if d < b.0 {
                    b = (d, id as u32);
                }
            }
            best[0] = b;
            *len = 1;
            return;
        }
        for (id, p) in self.points.iter().enumerate() {
            offer(best, len, self.distance_sq_of::<D>(q, p), id as u32);
        }
    }

    /// Branch-and-bound search over a tree of `D`-dimensional points: it
    /// goes down the near side of each split, keeps the far side's cell
    /// for later, leaves out a cell whose bound exceeds the `best.len()`-th
    /// distance so far, and scans the buckets it reaches point by point.
    fn walk<const D: usize>(
        &self,
        q: &Config,
        best: &mut [(f64, u32)],
        len: &mut usize,
        stack: &mut Vec<Frame<D>>,
    ) {
        let mut lo = [f64::NEG_INFINITY; D];
        let mut hi = [f64::INFINITY; D];
        for i in 0..D {
            if self.circular[i] {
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
        let worst = |best: &[(f64, u32)], len: usize| {
            if len < best.len() {
                f64::INFINITY
            } else {
                best[best.len() - 1].0
            }
        };
        while let Some(mut f) = stack.pop() {
            // Strictly greater: a point at the worst distance with a lower
            // index would still displace the worst.
            if f.bound > worst(best, *len) {
                continue;
            }
            loop {
                let (axis, value, left, right) = match self.nodes[f.node as usize] {
                    Node::Leaf(b) => {
                        let bucket = &self.buckets[b as usize];
                        for (&id, p) in bucket.ids[..bucket.len]
                            .iter()
                            .zip(&bucket.points[..bucket.len])
                        {
                            offer(best, len, self.distance_sq_of::<D>(q, p), id);
                        }
                        for (id, p) in &bucket.extra {
                            offer(best, len, self.distance_sq_of::<D>(q, p), *id);
                        }
                        break;
                    }
                    Node::Split {
                        axis,
                        value,
                        left,
                        right,
                    } => (axis as usize, value, left, right),
                };
                let kind = self.kinds[axis];
                let x = q[axis];
                let below = x < value;
                let before = axis_gap(kind, x, f.lo[axis], f.hi[axis]);
                let left_gap = axis_gap(kind, x, f.lo[axis], value);
                let right_gap = axis_gap(kind, x, value, f.hi[axis]);
                let (near, near_gap, far, far_gap) = if below {
                    (left, left_gap, right, right_gap)
                } else {
                    (right, right_gap, left, left_gap)
                };
                let base = f.bound - before * before;
                let far_bound = base + far_gap * far_gap;
                if far_bound <= worst(best, *len) {
                    let mut cell = Frame {
                        node: far,
                        bound: far_bound,
                        ..f
                    };
                    let side = if below { &mut cell.lo } else { &mut cell.hi };
                    side[axis] = value;
                    stack.push(cell);
                }
                f.node = near;
                f.bound = base + near_gap * near_gap;
                let side = if below { &mut f.hi } else { &mut f.lo };
                side[axis] = value;
            }
        }
    }
}

const NONE: u32 = u32::MAX;

/// The weighted distance from `x` to the interval `[lo, hi]` along one axis
/// (0 inside; along the circle for a heading).
#[inline(always)]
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

/// Inserts `(d, id)` into the sorted `best[..len]`, keeping at most
/// `best.len()`; equal distances keep the lower index first.
#[inline(always)]
fn offer(best: &mut [(f64, u32)], len: &mut usize, d: f64, id: u32) {
    let cap = best.len();
    let before = |a: (f64, u32)| d < a.0 || (d == a.0 && id < a.1);
    if *len == cap && !before(best[cap - 1]) {
        return;
    }
    let mut i = if *len < cap { *len } else { cap - 1 };
    if *len < cap {
        *len += 1;
    }
    while i > 0 && before(best[i - 1]) {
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

    /// The `k` nearest by a full sort on (distance, index): what the tree
    /// must answer, ties included.
    fn brute(tree: &KdTree, pts: &[Config], q: &Config, k: usize) -> Vec<(f64, u32)> {
        let mut d: Vec<(f64, u32)> = pts
            .iter()
            .enumerate()
            .map(|(i, p)| (tree.distance_sq(q, p), i as u32))
            .collect();
        d.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        d.truncate(k);
        d
    }

    /// Inserts `n` uniform samples, each repeated `copies` times (equal
    /// points force ties and unsplittable buckets), and checks 20 queries.
    fn check_against_brute(robot: Robot, n: usize, seed: u64, k: usize, copies: usize) {
        let bounds = Bounds::cube(robot.workspace_dims(), 0.0, 32.0);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut tree = KdTree::new(robot.coord_kinds(), robot.dims(), n);
        let mut pts = Vec::new();
        for _ in 0..n {
            let p = robot.sample_uniform(&bounds, &mut rng);
            for _ in 0..copies {
                tree.insert(p);
                pts.push(p);
            }
        }
        let (mut out, mut scratch) = (Vec::new(), SearchScratch::default());
        for j in 0..20 {
            // Half the queries are tree points themselves: distance 0, ties.
            let q = if j % 2 == 0 {
                robot.sample_uniform(&bounds, &mut rng)
            } else {
                pts[j * 7 % pts.len()]
            };
            tree.k_nearest(&q, k, &mut out);
            let want = brute(&tree, &pts, &q, k);
            assert_eq!(out, want);
            for (d, i) in &want {
                let exact = robot.distance_sq(&q, &pts[*i as usize]);
                assert!((d - exact).abs() < 1e-9, "{d} against the robot's {exact}");
            }
            assert_eq!(tree.nearest(&q), Some((want[0].1, want[0].0)));
            // The shared search finds the same point, ties included.
            assert_eq!(
                tree.nearest_shared(&q, &mut scratch),
                Some((want[0].1, want[0].0))
            );
        }
    }

    proptest! {
        #[test]
        fn matches_brute_force(n in 1usize..400, seed in 0u64..1000, k in 1usize..40, which in 0usize..4, copies in 1usize..4) {
            let robot = [
                Robot::Point2d,
                Robot::Point3d,
                Robot::Rigid2d(Rigid2d { half_extents: [1.0, 1.0], angle_weight: 3.0, ..Rigid2d::default() }),
                Robot::Snake2d(Snake2d::default()),
            ][which];
            check_against_brute(robot, n, seed, k, copies);
        }
    }

    #[test]
    fn a_bucket_of_equal_points_stays_whole_and_is_searched() {
        let robot = Robot::Point2d;
        let mut t = KdTree::new(robot.coord_kinds(), 2, 4);
        let p = Config::from_slice(&[3.0, 4.0]).unwrap();
        for _ in 0..(3 * BUCKET) {
            t.insert(p);
        }
        let far = Config::from_slice(&[30.0, 30.0]).unwrap();
        let last = t.insert(far);
        let mut out = Vec::new();
        t.k_nearest(&Config::from_slice(&[3.0, 4.5]).unwrap(), 3, &mut out);
        assert_eq!(out.iter().map(|x| x.1).collect::<Vec<_>>(), [0, 1, 2]);
        assert_eq!(t.nearest(&far), Some((last, 0.0)));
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
