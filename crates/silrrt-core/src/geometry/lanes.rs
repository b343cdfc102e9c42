//! The planners' fast collision path: every obstacle of a scene in
//! structure-of-arrays chunks of [`LANES`], so one segment, point or
//! rectangle (the rigid body, a snake link) is tested exactly against four
//! boxes or four balls at once.
//!
//! Why not parry's BVH here: the project's scenes hold 5–42 obstacles, and a
//! planner's motions are at most one step long. A BVH walk per segment costs
//! more in branches and pointer chasing than testing every obstacle with
//! straight-line, branch-free arithmetic that the compiler vectorises (AVX2:
//! four f64 lanes). `bench/vamp/` measures the same idea in VAMP, which tests
//! eight poses per instruction; ours stays an exact segment test in f64, so
//! the path validator's audit (parry, one obstacle at a time) still agrees.
//!
//! The tests are the classic ones, without a division or a branch:
//! - a box: the segment moved into the box's frame, then separating axes;
//! - a ball: the closest point of the segment to the centre.
//!
//! A rectangle is tested by separating axes against a box (the four axes of
//! the two), and by its point nearest the centre against a ball.
//!
//! Convex polygons (2D) are tested one at a time by separating axes: their
//! edge normals, then the segment's normal or the rectangle's two axes.
//!
//! Touching counts as a hit. Points have their own, cheaper tests, which
//! the segment tests reduce to when both ends coincide.

// Lanes and coordinates are indexed on purpose: the loops' shape is what
// the compiler turns into vector instructions.
#![allow(clippy::needless_range_loop)]

use super::obstacle::{Obstacle, box3d_rotation};

/// Obstacles per chunk: four f64 lanes fill one AVX2 register.
pub const LANES: usize = 4;

/// Where padding lanes sit: far outside any workspace, so they never hit.
const FAR: f64 = 1e30;

/// The world-axis bounding boxes of four obstacles, slightly inflated: a
/// query whose own bounding box meets none of them skips the exact tests.
/// Short motions in open space, the commonest query, end here.
#[derive(Clone, Debug)]
struct Reach<const D: usize> {
    lo: [[f64; LANES]; D],
    hi: [[f64; LANES]; D],
}

impl<const D: usize> Reach<D> {
    /// Padding lanes reach nowhere.
    fn empty() -> Self {
        Reach {
            lo: [[FAR; LANES]; D],
            hi: [[FAR; LANES]; D],
        }
    }

    /// Sets lane `l` to `center ± extent`, inflated by a relative 1e-9 so
    /// rounding never makes the box smaller than the obstacle.
    fn set(&mut self, l: usize, center: &[f64; D], extent: &[f64; D]) {
        for j in 0..D {
            let margin = 1e-9 * (1.0 + center[j].abs() + extent[j]);
            self.lo[j][l] = center[j] - extent[j] - margin;
            self.hi[j][l] = center[j] + extent[j] + margin;
        }
    }

    /// Whether the box `[lo, hi]` meets any lane's box.
    #[inline(always)]
    fn meets(&self, lo: &[f64; D], hi: &[f64; D]) -> bool {
        let mut meets = [true; LANES];
        for j in 0..D {
            for l in 0..LANES {
                meets[l] &= (lo[j] <= self.hi[j][l]) & (hi[j] >= self.lo[j][l]);
            }
        }
        let mut any = false;
        for x in meets {
            any |= x;
        }
        any
    }
}

/// Four boxes of dimension `D`: centres, rotations (rows of the rotation's
/// transpose, so `local = rows * (p - centre)`) and half extents.
#[derive(Clone, Debug)]
struct BoxChunk<const D: usize> {
    reach: Reach<D>,
    center: [[f64; LANES]; D],
    rows: [[[f64; LANES]; D]; D],
    half: [[f64; LANES]; D],
}

/// Four balls of dimension `D`: centres and squared radii.
#[derive(Clone, Debug)]
struct BallChunk<const D: usize> {
    reach: Reach<D>,
    center: [[f64; LANES]; D],
    radius_sq: [f64; LANES],
}

/// A scene's obstacles of dimension `D` (2 or 3), laid out for the exact
/// tests of the point robots' segments and, in 2D, of rectangles.
#[derive(Clone, Debug)]
pub struct ObstacleLanes<const D: usize> {
    boxes: Vec<BoxChunk<D>>,
    balls: Vec<BallChunk<D>>,
    /// 2D only: convex polygons, tested one at a time (their vertex counts
    /// differ, so they do not share lanes).
    polygons: Vec<LanePolygon>,
}

/// One convex polygon for the exact tests: its inflated bounding box, its
/// vertices, and per edge the outward normal `n` and offset `n · v`, so a
/// point `p` is inside when `n · p <= offset` for every edge.
#[derive(Clone, Debug)]
struct LanePolygon {
    lo: [f64; 2],
    hi: [f64; 2],
    vertices: Vec<[f64; 2]>,
    normals: Vec<[f64; 2]>,
    offsets: Vec<f64>,
}

impl LanePolygon {
    /// Lays out a counter-clockwise convex polygon.
    fn new(vertices: &[[f64; 2]]) -> Self {
        let (mut lo, mut hi) = super::polygon::bounding_box(vertices);
        for j in 0..2 {
            let margin = 1e-9 * (1.0 + lo[j].abs().max(hi[j].abs()) + (hi[j] - lo[j]));
            lo[j] -= margin;
            hi[j] += margin;
        }
        let (normals, offsets) = super::polygon::edges(vertices)
            .map(|(a, b)| {
                // Counter-clockwise, so outward is to the right of a → b.
                let n = [b[1] - a[1], a[0] - b[0]];
                (n, n[0] * a[0] + n[1] * a[1])
            })
            .unzip();
        LanePolygon {
            lo,
            hi,
            vertices: vertices.to_vec(),
            normals,
            offsets,
        }
    }

    #[inline(always)]
    fn meets_box(&self, lo: [f64; 2], hi: [f64; 2]) -> bool {
        lo[0] <= self.hi[0] && hi[0] >= self.lo[0] && lo[1] <= self.hi[1] && hi[1] >= self.lo[1]
    }

    /// Whether the polygon contains `p`, boundary included.
    #[inline(always)]
    fn contains(&self, p: [f64; 2]) -> bool {
        let mut inside = true;
        for (n, off) in self.normals.iter().zip(&self.offsets) {
            inside &= n[0] * p[0] + n[1] * p[1] <= *off;
        }
        inside
    }

    /// Whether the segment `a`–`b` meets the polygon: separating axes, the
    /// polygon's edge normals and the segment's own normal.
    #[inline(always)]
    fn meets_segment(&self, a: [f64; 2], b: [f64; 2]) -> bool {
        for (n, off) in self.normals.iter().zip(&self.offsets) {
            let (pa, pb) = (n[0] * a[0] + n[1] * a[1], n[0] * b[0] + n[1] * b[1]);
            if pa.min(pb) > *off {
                return false;
            }
        }
        let m = [a[1] - b[1], b[0] - a[0]];
        let at = m[0] * a[0] + m[1] * a[1];
        let (mut above, mut below) = (true, true);
        for v in &self.vertices {
            let pv = m[0] * v[0] + m[1] * v[1];
            above &= pv > at;
            below &= pv < at;
        }
        !(above | below)
    }

    /// Whether the rectangle meets the polygon: separating axes, the
    /// polygon's edge normals and the rectangle's two axes.
    #[inline(always)]
    fn meets_rect(&self, r: &LaneRect) -> bool {
        for (n, off) in self.normals.iter().zip(&self.offsets) {
            let centre = n[0] * r.center[0] + n[1] * r.center[1];
            let reach = (n[0] * r.u[0] + n[1] * r.u[1]).abs() * r.half[0]
                + (n[0] * r.v[0] + n[1] * r.v[1]).abs() * r.half[1];
            if centre - reach > *off {
                return false;
            }
        }
        for (axis, half) in [(r.u, r.half[0]), (r.v, r.half[1])] {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for v in &self.vertices {
                let p = axis[0] * (v[0] - r.center[0]) + axis[1] * (v[1] - r.center[1]);
                lo = lo.min(p);
                hi = hi.max(p);
            }
            if lo > half || hi < -half {
                return false;
            }
        }
        true
    }
}

/// One box in its own frame: centre, rotation rows, half extents.
type LocalBox<const D: usize> = ([f64; D], [[f64; D]; D], [f64; D]);

impl<const D: usize> ObstacleLanes<D> {
    /// Lays out the obstacles of dimension `D`; others are skipped (the scene
    /// loader has rejected mixed dimensions already).
    pub fn build(obstacles: &[Obstacle]) -> Self {
        let mut boxes: Vec<LocalBox<D>> = Vec::new();
        let mut balls: Vec<([f64; D], f64)> = Vec::new();
        let mut polygons = Vec::new();
        for o in obstacles {
            match (o, D) {
                (
                    Obstacle::Box2d {
                        center,
                        half_extents,
                        angle,
                    },
                    2,
                ) => {
                    let (s, c) = angle.sin_cos();
                    // The rotation's transpose: rows are the box's axes.
                    let rows = [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]];
                    boxes.push((
                        take(&[center[0], center[1], 0.0]),
                        take_rows(&rows),
                        take(&[half_extents[0], half_extents[1], 0.0]),
                    ));
                }
                (Obstacle::Ball2d { center, radius }, 2) => {
                    balls.push((take(&[center[0], center[1], 0.0]), radius * radius));
                }
                (Obstacle::Polygon2d { vertices }, 2) => polygons.push(LanePolygon::new(vertices)),
                (
                    Obstacle::Box3d {
                        center,
                        half_extents,
                        rotation,
                    },
                    3,
                ) => {
                    let m = glam::DMat3::from_quat(box3d_rotation(*rotation));
                    // Columns of the rotation are the box's axes in the world.
                    let rows = [
                        m.x_axis.to_array(),
                        m.y_axis.to_array(),
                        m.z_axis.to_array(),
                    ];
                    boxes.push((take(center), take_rows(&rows), take(half_extents)));
                }
                (Obstacle::Ball3d { center, radius }, 3) => {
                    balls.push((take(center), radius * radius));
                }
                _ => {}
            }
        }
        ObstacleLanes {
            boxes: boxes.chunks(LANES).map(box_chunk).collect(),
            balls: balls.chunks(LANES).map(ball_chunk).collect(),
            polygons,
        }
    }

    /// Whether the segment `a`–`b` touches no obstacle (exact; `a == b`
    /// tests the point).
    #[inline]
    pub fn segment_free(&self, a: [f64; D], b: [f64; D]) -> bool {
        segment_free_dispatch(self, a, b)
    }

    /// Whether the point touches no obstacle.
    #[inline]
    pub fn point_free(&self, p: [f64; D]) -> bool {
        point_free_dispatch(self, p)
    }

    /// Inlined into each of [`point_free_dispatch`]'s target builds.
    #[inline(always)]
    fn point_free_generic(&self, p: [f64; D]) -> bool {
        for c in &self.balls {
            if c.reach.meets(&p, &p) && ball_chunk_contains(c, &p) {
                return false;
            }
        }
        for c in &self.boxes {
            if c.reach.meets(&p, &p) && box_chunk_contains(c, &p) {
                return false;
            }
        }
        for poly in &self.polygons {
            let q = [p[0], p[1]];
            if poly.meets_box(q, q) && poly.contains(q) {
                return false;
            }
        }
        true
    }

    /// Inlined into each of [`segment_free_dispatch`]'s target builds (a
    /// plain call would run the baseline build's code).
    #[inline(always)]
    fn segment_free_generic(&self, a: [f64; D], b: [f64; D]) -> bool {
        let mut dir = [0.0; D];
        for i in 0..D {
            dir[i] = b[i] - a[i];
        }
        // Plain loops: an iterator adaptor's closure is not reliably
        // inlined into the target builds.
        let lo = std::array::from_fn(|j| a[j].min(b[j]));
        let hi = std::array::from_fn(|j| a[j].max(b[j]));
        for c in &self.balls {
            if c.reach.meets(&lo, &hi) && ball_chunk_hit(c, &a, &dir) {
                return false;
            }
        }
        for c in &self.boxes {
            if c.reach.meets(&lo, &hi) && box_chunk_hit(c, &a, &dir) {
                return false;
            }
        }
        for poly in &self.polygons {
            if poly.meets_box([lo[0], lo[1]], [hi[0], hi[1]])
                && poly.meets_segment([a[0], a[1]], [b[0], b[1]])
            {
                return false;
            }
        }
        true
    }
}

impl ObstacleLanes<2> {
    /// Whether the rectangle with centre `center`, heading given by its
    /// `(sine, cosine)` and half extents `half` touches no obstacle (exact:
    /// separating axes against the boxes, the closest point against the
    /// balls; touching is a hit). The rigid body's and the snake's links'
    /// fast path.
    #[inline]
    pub fn rect_free(&self, center: [f64; 2], turn: (f64, f64), half: [f64; 2]) -> bool {
        rect_free_dispatch(self, center, turn, half)
    }

    /// Inlined into each of [`rect_free_dispatch`]'s target builds.
    #[inline(always)]
    fn rect_free_generic(&self, center: [f64; 2], turn: (f64, f64), half: [f64; 2]) -> bool {
        let (sin, cos) = turn;
        let (ex, ey) = (
            cos.abs() * half[0] + sin.abs() * half[1],
            sin.abs() * half[0] + cos.abs() * half[1],
        );
        let lo = [center[0] - ex, center[1] - ey];
        let hi = [center[0] + ex, center[1] + ey];
        let rect = LaneRect {
            center,
            u: [cos, sin],
            v: [-sin, cos],
            half,
        };
        for c in &self.balls {
            if c.reach.meets(&lo, &hi) && ball_chunk_meets_rect(c, &rect) {
                return false;
            }
        }
        for c in &self.boxes {
            if c.reach.meets(&lo, &hi) && box_chunk_meets_rect(c, &rect) {
                return false;
            }
        }
        for poly in &self.polygons {
            if poly.meets_box(lo, hi) && poly.meets_rect(&rect) {
                return false;
            }
        }
        true
    }
}

/// A rectangle for the chunk tests: centre, unit axes, half extents.
struct LaneRect {
    center: [f64; 2],
    u: [f64; 2],
    v: [f64; 2],
    half: [f64; 2],
}

/// Whether the rectangle meets any of the chunk's boxes: the separating-axis
/// test on the four axes of the two rectangles (Ericson, 4.4.1, in 2D).
#[inline(always)]
fn box_chunk_meets_rect(c: &BoxChunk<2>, r: &LaneRect) -> bool {
    let mut apart = [false; LANES];
    for l in 0..LANES {
        let d = [r.center[0] - c.center[0][l], r.center[1] - c.center[1][l]];
        let bu = [c.rows[0][0][l], c.rows[0][1][l]];
        let bv = [c.rows[1][0][l], c.rows[1][1][l]];
        let (hb, hr) = ([c.half[0][l], c.half[1][l]], r.half);
        let dot = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        // The cosines between the axes of the two rectangles.
        let (uu, uv, vu, vv) = (
            dot(bu, r.u).abs(),
            dot(bu, r.v).abs(),
            dot(bv, r.u).abs(),
            dot(bv, r.v).abs(),
        );
        apart[l] = (dot(d, bu).abs() > hb[0] + hr[0] * uu + hr[1] * uv)
            | (dot(d, bv).abs() > hb[1] + hr[0] * vu + hr[1] * vv)
            | (dot(d, r.u).abs() > hr[0] + hb[0] * uu + hb[1] * vu)
            | (dot(d, r.v).abs() > hr[1] + hb[0] * uv + hb[1] * vv);
    }
    let mut hit = false;
    for x in apart {
        hit |= !x;
    }
    hit
}

/// Whether the rectangle meets any of the chunk's balls: the point of the
/// rectangle nearest each centre is within the radius.
#[inline(always)]
fn ball_chunk_meets_rect(c: &BallChunk<2>, r: &LaneRect) -> bool {
    let mut hit = false;
    for l in 0..LANES {
        let d = [c.center[0][l] - r.center[0], c.center[1][l] - r.center[1]];
        // The centre in the rectangle's frame, and how far outside it is.
        let x = d[0] * r.u[0] + d[1] * r.u[1];
        let y = d[0] * r.v[0] + d[1] * r.v[1];
        let ox = (x.abs() - r.half[0]).max(0.0);
        let oy = (y.abs() - r.half[1]).max(0.0);
        hit |= ox * ox + oy * oy <= c.radius_sq[l];
    }
    hit
}

/// [`ObstacleLanes::rect_free`] for each SIMD level, as for segments.
#[multiversion::multiversion(targets(
    "x86_64+avx2+fma",
    "x86_64+avx",
    "x86_64+sse4.1",
    "aarch64+neon"
))]
fn rect_free_dispatch(
    lanes: &ObstacleLanes<2>,
    center: [f64; 2],
    turn: (f64, f64),
    half: [f64; 2],
) -> bool {
    lanes.rect_free_generic(center, turn, half)
}

/// The one place the SIMD level is chosen: the same arithmetic compiled for
/// AVX2+FMA, AVX and SSE4.1 (x86-64) or NEON, picked once at run time.
#[multiversion::multiversion(targets(
    "x86_64+avx2+fma",
    "x86_64+avx",
    "x86_64+sse4.1",
    "aarch64+neon"
))]
fn segment_free_dispatch<const D: usize>(
    lanes: &ObstacleLanes<D>,
    a: [f64; D],
    b: [f64; D],
) -> bool {
    lanes.segment_free_generic(a, b)
}

/// [`ObstacleLanes::point_free`] for each SIMD level, as for segments.
#[multiversion::multiversion(targets(
    "x86_64+avx2+fma",
    "x86_64+avx",
    "x86_64+sse4.1",
    "aarch64+neon"
))]
fn point_free_dispatch<const D: usize>(lanes: &ObstacleLanes<D>, p: [f64; D]) -> bool {
    lanes.point_free_generic(p)
}

/// Whether any of the chunk's boxes contains `p`: the point in each box's
/// frame within the half extents (the segment test's face axes alone).
#[inline(always)]
fn box_chunk_contains<const D: usize>(c: &BoxChunk<D>, p: &[f64; D]) -> bool {
    let mut inside = [true; LANES];
    for axis in 0..D {
        let mut local = [0.0f64; LANES];
        for j in 0..D {
            for l in 0..LANES {
                local[l] += c.rows[axis][j][l] * (p[j] - c.center[j][l]);
            }
        }
        for l in 0..LANES {
            inside[l] &= local[l].abs() <= c.half[axis][l];
        }
    }
    let mut any = false;
    for x in inside {
        any |= x;
    }
    any
}

/// Whether any of the chunk's balls contains `p`.
#[inline(always)]
fn ball_chunk_contains<const D: usize>(c: &BallChunk<D>, p: &[f64; D]) -> bool {
    let mut dist_sq = [0.0f64; LANES];
    for j in 0..D {
        for l in 0..LANES {
            let d = c.center[j][l] - p[j];
            dist_sq[l] += d * d;
        }
    }
    let mut any = false;
    for l in 0..LANES {
        any |= dist_sq[l] <= c.radius_sq[l];
    }
    any
}

/// Whether the segment `a`–`a + dir` meets any of the chunk's boxes, by the
/// separating-axis test in each box's frame (Ericson, *Real-Time Collision
/// Detection*, 5.3.3): the box's own axes, then the segment's direction
/// crossed with each of them. No division, no branch; a point (`dir = 0`)
/// leaves only the box's axes, which is the point-in-box test.
#[inline(always)]
fn box_chunk_hit<const D: usize>(c: &BoxChunk<D>, a: &[f64; D], dir: &[f64; D]) -> bool {
    // The segment's midpoint and half direction, in each box's frame.
    let mut mid = [[0.0f64; LANES]; D];
    let mut half_dir = [[0.0f64; LANES]; D];
    for axis in 0..D {
        for j in 0..D {
            let m = a[j] + 0.5 * dir[j];
            let w = 0.5 * dir[j];
            for l in 0..LANES {
                let r = c.rows[axis][j][l];
                mid[axis][l] += r * (m - c.center[j][l]);
                half_dir[axis][l] += r * w;
            }
        }
    }
    let mut apart = [false; LANES];
    for axis in 0..D {
        for l in 0..LANES {
            apart[l] |= mid[axis][l].abs() > c.half[axis][l] + half_dir[axis][l].abs();
        }
    }
    // The axes across the segment: in 2D its normal, in 3D `w × e_i`.
    let pairs: &[(usize, usize)] = if D == 2 {
        &[(0, 1)]
    } else {
        &[(1, 2), (2, 0), (0, 1)]
    };
    for &(i, k) in pairs {
        for l in 0..LANES {
            let (m, w, h) = (&mid, &half_dir, &c.half);
            let across = (m[i][l] * w[k][l] - m[k][l] * w[i][l]).abs();
            let reach = h[i][l] * w[k][l].abs() + h[k][l] * w[i][l].abs();
            apart[l] |= across > reach;
        }
    }
    let mut hit = false;
    for x in apart {
        hit |= !x;
    }
    hit
}

/// Whether the segment `a`–`a + dir` meets any of the chunk's balls: its
/// closest point to each centre is within the radius. With `p = (c - a)·dir`
/// and `L = dir·dir`, the closest point is `a` when `p <= 0`, the far end when
/// `p >= L`, and otherwise at squared distance `|c - a|² - p² / L`; the
/// comparisons are multiplied out, so there is no division, and a point
/// (`L = 0`) falls in the first case.
#[inline(always)]
fn ball_chunk_hit<const D: usize>(c: &BallChunk<D>, a: &[f64; D], dir: &[f64; D]) -> bool {
    let mut len_sq = 0.0;
    for j in 0..D {
        len_sq += dir[j] * dir[j];
    }
    let mut proj = [0.0f64; LANES];
    let mut from_start = [0.0f64; LANES];
    let mut from_end = [0.0f64; LANES];
    for j in 0..D {
        for l in 0..LANES {
            let d = c.center[j][l] - a[j];
            let e = d - dir[j];
            proj[l] += d * dir[j];
            from_start[l] += d * d;
            from_end[l] += e * e;
        }
    }
    let mut hit = [false; LANES];
    for l in 0..LANES {
        let r2 = c.radius_sq[l];
        let inner = (from_start[l] - r2) * len_sq <= proj[l] * proj[l];
        // Bitwise `&` and `|`, not `if`: the four lanes stay in one register.
        let before = proj[l] <= 0.0;
        let after = proj[l] >= len_sq;
        hit[l] = (before & (from_start[l] <= r2))
            | (after & (from_end[l] <= r2))
            | (!before & !after & inner);
    }
    let mut any = false;
    for x in hit {
        any |= x;
    }
    any
}

fn take<const D: usize>(v: &[f64; 3]) -> [f64; D] {
    std::array::from_fn(|i| v[i])
}

fn take_rows<const D: usize>(m: &[[f64; 3]; 3]) -> [[f64; D]; D] {
    std::array::from_fn(|i| take(&m[i]))
}

fn box_chunk<const D: usize>(part: &[LocalBox<D>]) -> BoxChunk<D> {
    let mut c = BoxChunk {
        reach: Reach::empty(),
        center: [[FAR; LANES]; D],
        rows: [[[0.0; LANES]; D]; D],
        half: [[1.0; LANES]; D],
    };
    for l in 0..LANES {
        for i in 0..D {
            // Padding lanes: an axis-aligned unit box far away.
            c.rows[i][i][l] = 1.0;
        }
    }
    for (l, (center, rows, half)) in part.iter().enumerate() {
        for i in 0..D {
            c.center[i][l] = center[i];
            c.half[i][l] = half[i];
            for j in 0..D {
                c.rows[i][j][l] = rows[i][j];
            }
        }
        // Along world axis j the box reaches sum_i |axis_i[j]| * half_i.
        let extent = std::array::from_fn(|j| (0..D).map(|i| rows[i][j].abs() * half[i]).sum());
        c.reach.set(l, center, &extent);
    }
    c
}

fn ball_chunk<const D: usize>(part: &[([f64; D], f64)]) -> BallChunk<D> {
    let mut c = BallChunk {
        reach: Reach::empty(),
        center: [[FAR; LANES]; D],
        radius_sq: [0.0; LANES],
    };
    for (l, (center, r2)) in part.iter().enumerate() {
        for i in 0..D {
            c.center[i][l] = center[i];
        }
        c.radius_sq[l] = *r2;
        c.reach.set(l, center, &[r2.sqrt(); D]);
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::CollisionWorld;
    use crate::geometry::world::{Pose2, Vec2, Vec3};
    use proptest::prelude::*;

    /// Uniform draws in [0, 1) from a seeded generator.
    fn draws(seed: u64) -> impl FnMut() -> f64 {
        use rand::{RngExt, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        move || rng.random::<f64>()
    }

    fn obstacles2(n: usize, seed: u64) -> Vec<Obstacle> {
        let mut next = draws(seed);
        (0..n)
            .map(|i| {
                if i % 3 == 0 {
                    Obstacle::Ball2d {
                        center: [32.0 * next(), 32.0 * next()],
                        radius: 0.3 + 3.0 * next(),
                    }
                } else if i % 3 == 1 {
                    random_polygon(&mut next)
                } else {
                    Obstacle::Box2d {
                        center: [32.0 * next(), 32.0 * next()],
                        half_extents: [0.2 + 4.0 * next(), 0.2 + 4.0 * next()],
                        angle: 6.3 * next() - 3.15,
                    }
                }
            })
            .collect()
    }

    /// A convex polygon of 3 to 8 vertices: points at increasing angles
    /// around a centre, each at its own radius, kept only where the outline
    /// stays strictly convex.
    fn random_polygon(next: &mut impl FnMut() -> f64) -> Obstacle {
        let centre = [32.0 * next(), 32.0 * next()];
        let count = 3 + (6.0 * next()) as usize;
        let turn = 6.3 * next();
        let mut vertices: Vec<[f64; 2]> = Vec::new();
        for k in 0..count {
            let a = turn + std::f64::consts::TAU * (k as f64 + 0.8 * next()) / count as f64;
            let r = 0.5 + 3.5 * next();
            vertices.push([centre[0] + r * a.cos(), centre[1] + r * a.sin()]);
        }
        while crate::geometry::polygon::check_convex(&vertices).is_err() && vertices.len() > 3 {
            vertices.remove(vertices.len() / 2);
        }
        if crate::geometry::polygon::check_convex(&vertices).is_err() {
            let [x, y] = centre;
            vertices = vec![[x, y], [x + 2.0, y], [x, y + 1.5]];
        }
        Obstacle::Polygon2d { vertices }
    }

    fn obstacles3(n: usize, seed: u64) -> Vec<Obstacle> {
        let mut next = draws(seed);
        (0..n)
            .map(|i| {
                if i % 3 == 0 {
                    Obstacle::Ball3d {
                        center: [32.0 * next(), 32.0 * next(), 32.0 * next()],
                        radius: 0.3 + 3.0 * next(),
                    }
                } else {
                    Obstacle::Box3d {
                        center: [32.0 * next(), 32.0 * next(), 32.0 * next()],
                        half_extents: [0.2 + 4.0 * next(), 0.2 + 4.0 * next(), 0.2 + 4.0 * next()],
                        rotation: [6.3 * next(), 6.3 * next(), 6.3 * next()],
                    }
                }
            })
            .collect()
    }

    proptest! {
        /// The lanes agree with the audit path (parry, one obstacle at a
        /// time, segment shapes) on random segments, short and long, and on
        /// points; a segment from a point to itself is that point.
        #[test]
        fn agree_with_parry_in_2d(n in 0usize..23, seed in 0u64..1000,
                                  a in prop::array::uniform2(0.0f64..32.0),
                                  b in prop::array::uniform2(0.0f64..32.0)) {
            let obs = obstacles2(n, seed);
            let lanes = ObstacleLanes::<2>::build(&obs);
            let world = CollisionWorld::build(2, &obs);
            let (va, vb) = (Vec2::new(a[0], a[1]), Vec2::new(b[0], b[1]));
            prop_assert_eq!(lanes.segment_free(a, b), world.first_hit_segment2(va, vb).is_none());
            prop_assert_eq!(lanes.point_free(a), world.first_hit_point2(va).is_none());
            prop_assert_eq!(lanes.segment_free(a, a), lanes.point_free(a));
        }

        /// Rectangles (any heading, thin or square) agree with parry's
        /// cuboid test, obstacle by obstacle.
        #[test]
        fn rectangles_agree_with_parry(n in 0usize..23, seed in 0u64..1000,
                                       c in prop::array::uniform2(0.0f64..32.0),
                                       angle in -4.0f64..4.0,
                                       half in prop::array::uniform2(0.05f64..3.0)) {
            let obs = obstacles2(n, seed);
            let lanes = ObstacleLanes::<2>::build(&obs);
            let world = CollisionWorld::build(2, &obs);
            let pose = Pose2::new(Vec2::new(c[0], c[1]), angle);
            let hit = world.first_hit_cuboid2(&pose, Vec2::new(half[0], half[1])).is_some();
            prop_assert_eq!(lanes.rect_free(c, angle.sin_cos(), half), !hit);
        }

        #[test]
        fn agree_with_parry_in_3d(n in 0usize..23, seed in 0u64..1000,
                                  a in prop::array::uniform3(0.0f64..32.0),
                                  b in prop::array::uniform3(0.0f64..32.0)) {
            let obs = obstacles3(n, seed);
            let lanes = ObstacleLanes::<3>::build(&obs);
            let world = CollisionWorld::build(3, &obs);
            let va = Vec3::new(a[0], a[1], a[2]);
            let vb = Vec3::new(b[0], b[1], b[2]);
            prop_assert_eq!(lanes.segment_free(a, b), world.first_hit_segment3(va, vb).is_none());
            prop_assert_eq!(lanes.point_free(a), world.first_hit_point3(va).is_none());
            prop_assert_eq!(lanes.segment_free(a, a), lanes.point_free(a));
        }
    }

    #[test]
    fn grazing_and_axis_parallel_segments() {
        let obs = [
            Obstacle::Box2d {
                center: [10.0, 10.0],
                half_extents: [2.0, 1.0],
                angle: 0.0,
            },
            Obstacle::Ball2d {
                center: [20.0, 5.0],
                radius: 1.5,
            },
        ];
        let lanes = ObstacleLanes::<2>::build(&obs);
        // Parallel to the box's x axis: just above it, then through it.
        assert!(lanes.segment_free([0.0, 11.01], [30.0, 11.01]));
        assert!(!lanes.segment_free([0.0, 10.99], [30.0, 10.99]));
        // Vertical (zero x direction), inside and outside the x slab.
        assert!(!lanes.segment_free([11.9, 0.0], [11.9, 30.0]));
        assert!(lanes.segment_free([12.1, 0.0], [12.1, 30.0]));
        // Ending just short of the ball, then just inside it.
        assert!(lanes.segment_free([20.0, 0.0], [20.0, 3.49]));
        assert!(!lanes.segment_free([20.0, 0.0], [20.0, 3.51]));
        // Starting inside an obstacle is a hit; a point inside too.
        assert!(!lanes.segment_free([10.0, 10.0], [30.0, 30.0]));
        assert!(!lanes.point_free([20.5, 5.5]));
        assert!(lanes.point_free([0.0, 0.0]));
    }

    #[test]
    fn a_rotated_3d_box_is_tested_in_its_own_frame() {
        let obs = [Obstacle::Box3d {
            center: [5.0, 5.0, 5.0],
            half_extents: [3.0, 0.5, 0.5],
            rotation: [0.0, 0.0, std::f64::consts::FRAC_PI_2],
        }];
        let lanes = ObstacleLanes::<3>::build(&obs);
        // A quarter turn about z: the long side runs along y.
        assert!(!lanes.point_free([5.0, 7.5, 5.0]));
        assert!(lanes.point_free([7.5, 5.0, 5.0]));
        assert!(!lanes.segment_free([0.0, 6.0, 5.0], [10.0, 6.0, 5.0]));
        assert!(lanes.segment_free([0.0, 9.0, 5.0], [10.0, 9.0, 5.0]));
    }

    #[test]
    fn no_obstacles_means_free() {
        let lanes = ObstacleLanes::<3>::build(&[]);
        assert!(lanes.segment_free([0.0; 3], [1.0; 3]));
    }
}
