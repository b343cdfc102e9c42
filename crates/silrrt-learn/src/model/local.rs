//! The local geometry a local-points decoder reads: the `k` obstacle
//! surface points nearest the node being extended, relative to it and
//! zoomed, so that a gap a few units wide spans the unit range instead of a
//! few hundredths of the normalised workspace.

use super::Features;
use super::cloud_grid::CloudGrid;
use silrrt_core::config::Config;

/// Relative positions are multiplied by this in normalised coordinates,
/// where the 32-wide workspace spans 2: one unit is then 4 workspace units.
pub const LOCAL_ZOOM: f32 = 4.0;

/// The value a missing point's coordinates take when a cloud has fewer than
/// `k` points: far away (32 workspace units in every coordinate).
const FAR: f32 = 8.0 * LOCAL_ZOOM;

/// Appends the `k` points of the normalised cloud `cloud` (rows of
/// `point_dim`) nearest to `at` (the node's normalised position, at least
/// `point_dim` long), each as `point_dim` zoomed relative coordinates and
/// their length: `k · (point_dim + 1)` values, nearest first (ties by the
/// point's index). Brute force over the cloud (1000 points), keeping the
/// best `k` in a sorted list that most points leave at one comparison: a
/// few microseconds, and no allocation beyond the list.
pub fn push_nearest_points(
    cloud: &[f32],
    point_dim: usize,
    at: &[f32],
    k: usize,
    out: &mut Vec<f32>,
) {
    if k == 0 {
        return;
    }
    let pd = point_dim.max(1);
    // (squared distance, index), sorted by distance then index.
    let mut best: Vec<(f32, usize)> = Vec::with_capacity(k + 1);
    match (pd, at) {
        (2, [x, y, ..]) => keep_nearest(cloud, [*x, *y], k, &mut best),
        (3, [x, y, z, ..]) => keep_nearest(cloud, [*x, *y, *z], k, &mut best),
        _ => {
            for (i, p) in cloud.chunks_exact(pd).enumerate() {
                offer(&mut best, k, squared_distance(p, at), i);
            }
        }
    }
    write_nearest(&best, cloud, point_dim, at, k, out);
}

/// Points at a time whose squared distances are computed before any is
/// compared: a loop the compiler vectorises.
const BLOCK: usize = 64;

/// [`push_nearest_points`]'s search for points of `PD` coordinates: the
/// squared distances of a block of points first (each summed in coordinate
/// order, as the generic loop sums them), then a comparison with the
/// `k`-th best so far, which most points fail.
fn keep_nearest<const PD: usize>(
    cloud: &[f32],
    at: [f32; PD],
    k: usize,
    best: &mut Vec<(f32, usize)>,
) {
    let mut d2s = [0.0f32; BLOCK];
    for (b, block) in cloud.chunks(BLOCK * PD).enumerate() {
        let points = block.chunks_exact(PD);
        let n = points.len();
        for (d2, p) in d2s.iter_mut().zip(points) {
            *d2 = squared_distance(p, &at);
        }
        for (j, &d2) in d2s[..n].iter().enumerate() {
            offer(best, k, d2, b * BLOCK + j);
        }
    }
}

/// The squared distance of `p` and `at`, summed in coordinate order: the
/// one sum every nearest-point search uses, so that they agree to the bit.
#[inline(always)]
pub(super) fn squared_distance(p: &[f32], at: &[f32]) -> f32 {
    let mut sum = 0.0;
    for (a, b) in p.iter().zip(at) {
        sum += (a - b) * (a - b);
    }
    sum
}

/// Puts point `i` at squared distance `d2` into `best` (at most `k`,
/// sorted by distance, then index) if it belongs there, whatever order the
/// points come in. Most points are farther than the `k`-th and stop at the
/// first, plain float comparison; the rest compare by `total_cmp` and index.
#[inline(always)]
pub(super) fn offer(best: &mut Vec<(f32, usize)>, k: usize, d2: f32, i: usize) {
    if best.len() == k && k > 0 && d2 > best[k - 1].0 {
        return;
    }
    let before = |b: &(f32, usize)| b.0.total_cmp(&d2).then(b.1.cmp(&i)).is_lt();
    if best.len() == k && (k == 0 || before(&best[k - 1])) {
        return;
    }
    let at = best.partition_point(before);
    best.insert(at, (d2, i));
    best.truncate(k);
}

/// Appends the points `best` names (from [`offer`]) as
/// [`push_nearest_points`] writes them, padded to `k` far away.
fn write_nearest(
    best: &[(f32, usize)],
    cloud: &[f32],
    point_dim: usize,
    at: &[f32],
    k: usize,
    out: &mut Vec<f32>,
) {
    let pd = point_dim.max(1);
    for &(d2, i) in best {
        let p = &cloud[i * pd..(i + 1) * pd];
        out.extend(p.iter().zip(at).map(|(a, b)| (a - b) * LOCAL_ZOOM));
        out.push(d2.sqrt() * LOCAL_ZOOM);
    }
    for _ in best.len()..k {
        out.extend(std::iter::repeat_n(FAR, point_dim));
        out.push(FAR * (point_dim as f32).sqrt());
    }
}

/// Appends the local context of `node`: the `k` points of the normalised
/// surface cloud `cloud` nearest to the node's position (the base, for the
/// rigid body and the snake), as [`push_nearest_points`] writes them. With
/// `grid` (the cloud's [`CloudGrid`], which a plan builds once per scene)
/// the search visits the cells around the node; without, all points. Both
/// give the same values.
pub fn push_local_context(
    features: &Features,
    cloud: &[f32],
    grid: Option<&CloudGrid>,
    node: &Config,
    k: usize,
    out: &mut Vec<f32>,
) {
    if k == 0 {
        return;
    }
    let mut token = Vec::with_capacity(8);
    features.push_token(node, &mut token);
    let pd = features.point_dim_of_robot();
    let at = &token[..pd];
    match grid {
        Some(grid) => push_nearest_points_by_grid(grid, cloud, pd, at, k, out),
        None => push_nearest_points(cloud, pd, at, k, out),
    }
}

/// [`push_nearest_points`] through the cloud's [`CloudGrid`]: the same
/// values, found by visiting the cells around `at`.
pub fn push_nearest_points_by_grid(
    grid: &CloudGrid,
    cloud: &[f32],
    point_dim: usize,
    at: &[f32],
    k: usize,
    out: &mut Vec<f32>,
) {
    if k == 0 {
        return;
    }
    let mut best = Vec::with_capacity(k + 1);
    grid.nearest(cloud, at, k, &mut best);
    write_nearest(&best, cloud, point_dim, at, k, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_points_come_first_relative_and_zoomed() {
        // Points at x = 0.0, 0.5, -0.1, 0.9 on the line y = 0.
        let cloud = [0.0, 0.0, 0.5, 0.0, -0.1, 0.0, 0.9, 0.0];
        let mut out = Vec::new();
        push_nearest_points(&cloud, 2, &[0.0, 0.1], 2, &mut out);
        assert_eq!(out.len(), 2 * 3);
        // Nearest: (0,0), then (-0.1, 0).
        let z = LOCAL_ZOOM;
        let want = [
            0.0,
            -0.1 * z,
            0.1 * z,
            -0.1 * z,
            -0.1 * z,
            0.02f32.sqrt() * z,
        ];
        for (a, b) in out.iter().zip(want) {
            assert!((a - b).abs() < 1e-6, "{out:?}");
        }
    }

    #[test]
    fn the_kept_points_are_those_a_full_sort_gives_first() {
        // A cloud with repeated distances (ties broken by index).
        let cloud: Vec<f32> = (0..300)
            .flat_map(|i| {
                [
                    ((i * 37 % 17) as f32 - 8.0) / 8.0,
                    ((i * 11 % 5) as f32) / 4.0,
                ]
            })
            .collect();
        let at = [0.1, 0.3];
        let mut order: Vec<(f32, usize)> = cloud
            .chunks(2)
            .enumerate()
            .map(|(i, p)| ((p[0] - at[0]).powi(2) + (p[1] - at[1]).powi(2), i))
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for k in [1, 16, 40] {
            let mut out = Vec::new();
            push_nearest_points(&cloud, 2, &at, k, &mut out);
            let mut want = Vec::new();
            for &(d2, i) in &order[..k] {
                want.extend([
                    (cloud[2 * i] - at[0]) * LOCAL_ZOOM,
                    (cloud[2 * i + 1] - at[1]) * LOCAL_ZOOM,
                ]);
                want.push(d2.sqrt() * LOCAL_ZOOM);
            }
            assert_eq!(out, want, "k = {k}");
        }
    }

    #[test]
    fn the_grid_search_writes_what_the_full_search_writes() {
        // 3 points (fewer than k: padding), then 200 on two walls.
        for n in [3usize, 200] {
            let cloud: Vec<f32> = (0..n)
                .flat_map(|i| {
                    let t = (i * 37 % 101) as f32 / 50.0 - 1.0;
                    if i % 2 == 0 { [t, -0.5] } else { [0.25, t] }
                })
                .collect();
            let grid = CloudGrid::new(&cloud, 2);
            for at in [[0.0, 0.0], [0.9, -0.9], [3.0, 3.0], [0.25, -0.5]] {
                let (mut full, mut by_grid) = (Vec::new(), Vec::new());
                push_nearest_points(&cloud, 2, &at, 16, &mut full);
                push_nearest_points_by_grid(&grid, &cloud, 2, &at, 16, &mut by_grid);
                assert_eq!(full, by_grid, "n {n} at {at:?}");
            }
        }
    }

    #[test]
    fn a_small_cloud_is_padded_far_away() {
        let mut out = Vec::new();
        push_nearest_points(&[0.2, 0.2, 0.2], 3, &[0.0, 0.0, 0.0], 3, &mut out);
        assert_eq!(out.len(), 3 * 4);
        assert!((out[0] - 0.2 * LOCAL_ZOOM).abs() < 1e-6);
        assert!(out[4..].iter().all(|&v| v >= FAR));
        out.clear();
        push_nearest_points(&[], 2, &[0.0, 0.0], 0, &mut out);
        assert!(out.is_empty());
    }
}
