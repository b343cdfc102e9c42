//! A uniform grid over a plan's normalised surface cloud, built once per
//! scene, so that a local-points decoder's draw finds the `k` points
//! nearest its node by visiting the cells around the node instead of all
//! 1000 points.
//!
//! Why: a draw searched the whole cloud, a few microseconds that every
//! decoder call paid. The grid visits rings of cells outwards and stops
//! once no unvisited cell can hold a point nearer than the `k`-th found.
//! The points it returns, and their order (distance, then index), are
//! those of the brute-force search ([`super::local::push_nearest_points`]),
//! which the tests below check.

use super::local::{offer, squared_distance};

/// Points per cell the grid aims at.
const POINTS_PER_CELL: usize = 4;

/// The most cells along one axis.
const MAX_CELLS_PER_AXIS: usize = 64;

/// The grid of one cloud: its points' indices sorted by cell.
#[derive(Clone, Debug, Default)]
pub struct CloudGrid {
    /// Coordinates per point: 2 or 3 (0 for an empty grid, which finds
    /// nothing).
    point_dim: usize,
    /// The corner of cell (0, 0, 0).
    lo: [f32; 3],
    /// The side of a cell (the same along every axis).
    cell: f32,
    /// Cells along each axis (1 along an unused third axis).
    cells: [usize; 3],
    /// Cell `c`'s points are `order[start[c]..start[c + 1]]`.
    start: Vec<u32>,
    order: Vec<u32>,
}

impl CloudGrid {
    /// The grid of `cloud` (rows of `point_dim`, 2 or 3); an empty grid for
    /// an empty cloud or another dimension.
    pub fn new(cloud: &[f32], point_dim: usize) -> CloudGrid {
        let n = cloud.len() / point_dim.max(1);
        if !(2..=3).contains(&point_dim) || n == 0 {
            return CloudGrid::default();
        }
        let mut lo = [0.0f32; 3];
        let mut hi = [0.0f32; 3];
        for j in 0..point_dim {
            let axis = cloud.chunks_exact(point_dim).map(|p| p[j]);
            lo[j] = axis.clone().fold(f32::INFINITY, f32::min);
            hi[j] = axis.fold(f32::NEG_INFINITY, f32::max);
        }
        let extent = (0..point_dim).map(|j| hi[j] - lo[j]).fold(0.0f32, f32::max);
        let per_axis = ((n / POINTS_PER_CELL).max(1) as f64)
            .powf(1.0 / point_dim as f64)
            .ceil() as usize;
        let per_axis = per_axis.clamp(1, MAX_CELLS_PER_AXIS);
        // A cloud of one point (or NaN coordinates) still gets a cell.
        let cell = if extent.is_finite() && extent > 0.0 {
            extent / per_axis as f32
        } else {
            1.0
        };
        let mut cells = [1usize; 3];
        for j in 0..point_dim {
            cells[j] = (((hi[j] - lo[j]) / cell).floor() as usize + 1).min(MAX_CELLS_PER_AXIS);
        }
        let mut grid = CloudGrid {
            point_dim,
            lo,
            cell,
            cells,
            start: Vec::new(),
            order: Vec::new(),
        };
        let total = cells.iter().product::<usize>();
        let cell_of: Vec<usize> = cloud
            .chunks_exact(point_dim)
            .map(|p| grid.flat(grid.cell_of(p)))
            .collect();
        let mut start = vec![0u32; total + 1];
        for &c in &cell_of {
            start[c + 1] += 1;
        }
        for c in 0..total {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut order = vec![0u32; n];
        for (i, &c) in cell_of.iter().enumerate() {
            order[fill[c] as usize] = i as u32;
            fill[c] += 1;
        }
        grid.start = start;
        grid.order = order;
        grid
    }

    /// The cell holding `p` (clamped into the grid).
    fn cell_of(&self, p: &[f32]) -> [usize; 3] {
        let mut c = [0usize; 3];
        for j in 0..self.point_dim {
            let v = ((p[j] - self.lo[j]) / self.cell).floor();
            // NaN becomes 0.
            c[j] = v.clamp(0.0, (self.cells[j] - 1) as f32) as usize;
        }
        c
    }

    fn flat(&self, c: [usize; 3]) -> usize {
        (c[2] * self.cells[1] + c[1]) * self.cells[0] + c[0]
    }

    /// Puts the `k` points of `cloud` (the cloud the grid was built from)
    /// nearest to `at` into `best`, sorted by squared distance, then index:
    /// the points, distances and order of the brute-force search.
    pub fn nearest(&self, cloud: &[f32], at: &[f32], k: usize, best: &mut Vec<(f32, usize)>) {
        let pd = self.point_dim;
        if pd == 0 || k == 0 || at.len() < pd {
            return;
        }
        let c0 = self.cell_of(at);
        let last_ring = (0..pd)
            .map(|j| c0[j].max(self.cells[j] - 1 - c0[j]))
            .max()
            .unwrap_or(0);
        for r in 0..=last_ring {
            self.visit_ring(c0, r, |c| {
                let cell = self.flat(c);
                let points = &self.order[self.start[cell] as usize..self.start[cell + 1] as usize];
                for &i in points {
                    let p = &cloud[i as usize * pd..(i as usize + 1) * pd];
                    offer(best, k, squared_distance(p, at), i as usize);
                }
            });
            // A cell of ring r + 1 or further lies at least r cells away
            // along some axis; half a cell of slack covers rounding in
            // the cell a point or `at` was put in.
            if best.len() == k && r > 0 {
                let reach = (r as f32 - 0.5) * self.cell;
                if best[k - 1].0 < reach * reach {
                    return;
                }
            }
        }
    }

    /// Calls `f` on every cell of the grid at Chebyshev distance `r` from
    /// `c0`: the two end cells of each row inside the shell, the whole row
    /// on its faces.
    fn visit_ring(&self, c0: [usize; 3], r: usize, mut f: impl FnMut([usize; 3])) {
        let range = |j: usize| {
            let lo = c0[j].saturating_sub(r);
            let hi = (c0[j] + r).min(self.cells[j] - 1);
            (lo, hi)
        };
        let ring = |j: usize, v: usize| v.abs_diff(c0[j]) == r;
        let (z_lo, z_hi) = range(2);
        let (y_lo, y_hi) = range(1);
        let (x_lo, x_hi) = range(0);
        for z in z_lo..=z_hi {
            for y in y_lo..=y_hi {
                let on_face = ring(1, y) || (self.point_dim == 3 && ring(2, z)) || r == 0;
                if on_face {
                    for x in x_lo..=x_hi {
                        f([x, y, z]);
                    }
                } else {
                    if c0[0] >= r {
                        f([c0[0] - r, y, z]);
                    }
                    if c0[0] + r < self.cells[0] {
                        f([c0[0] + r, y, z]);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute(cloud: &[f32], pd: usize, at: &[f32], k: usize) -> Vec<(f32, usize)> {
        let mut all: Vec<(f32, usize)> = cloud
            .chunks_exact(pd)
            .enumerate()
            .map(|(i, p)| {
                let mut d2 = 0.0f32;
                for j in 0..pd {
                    d2 += (p[j] - at[j]) * (p[j] - at[j]);
                }
                (d2, i)
            })
            .collect();
        all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        all.truncate(k);
        all
    }

    /// A cloud clustered on a few walls, with repeated points (ties).
    fn cloud(pd: usize, n: usize) -> Vec<f32> {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        let mut out = Vec::new();
        for i in 0..n {
            let wall = i % 3;
            for j in 0..pd {
                let v = if j == wall % pd {
                    0.3 * wall as f32 - 0.4
                } else {
                    next() * 1.8 - 0.9
                };
                out.push(v);
            }
            if i % 17 == 0 && i > 0 {
                // A duplicate of an earlier point.
                let src = (i / 2) * pd;
                let dup: Vec<f32> = out[src..src + pd].to_vec();
                out.truncate(out.len() - pd);
                out.extend(dup);
            }
        }
        out
    }

    #[test]
    fn the_grid_finds_what_the_brute_force_search_finds() {
        for pd in [2, 3] {
            for n in [1, 5, 40, 1000] {
                let cloud = cloud(pd, n);
                let grid = CloudGrid::new(&cloud, pd);
                // Queries inside, on points, and far outside the cloud.
                let mut queries: Vec<Vec<f32>> = (0..60)
                    .map(|q| {
                        (0..pd)
                            .map(|j| ((q * 7 + j * 3) % 23) as f32 / 11.0 - 1.0)
                            .collect()
                    })
                    .collect();
                queries.push(cloud[..pd].to_vec());
                queries.push(vec![5.0; pd]);
                queries.push(vec![-3.0; pd]);
                for at in &queries {
                    for k in [1, 16, 40] {
                        let mut got = Vec::new();
                        grid.nearest(&cloud, at, k, &mut got);
                        assert_eq!(
                            got,
                            brute(&cloud, pd, at, k),
                            "pd {pd} n {n} k {k} at {at:?}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn an_empty_grid_finds_nothing() {
        let mut got = Vec::new();
        CloudGrid::new(&[], 2).nearest(&[], &[0.0, 0.0], 4, &mut got);
        CloudGrid::new(&[1.0; 8], 4).nearest(&[1.0; 8], &[0.0; 4], 4, &mut got);
        assert!(got.is_empty());
    }
}
