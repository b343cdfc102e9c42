//! Planar triangles merged into few convex polygons that cover exactly
//! their union: Hertel and Mehlhorn's rule, greedily: two pieces that share
//! an edge become one when the union is still strictly convex. A mesh's
//! walls, extruded from 2D shapes, project to pairs of identical triangles
//! (the top and bottom faces) and to slivers of no area (the sides), so
//! duplicates and degenerate triangles are dropped first.

use silrrt_core::geometry::polygon::{check_convex, cross, signed_area};
use std::collections::HashMap;

/// What the merge made and dropped.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cover {
    /// Convex polygons, counter-clockwise.
    pub polygons: Vec<Vec<[f64; 2]>>,
    /// The shadows of faces that stand upright, which enclose no area but
    /// still block the robot: segments, each once, that no polygon already
    /// covers (a solid's side faces lie on its cap's outline).
    pub walls: Vec<[[f64; 2]; 2]>,
    /// Triangles that enclose (almost) no area.
    pub degenerate: usize,
    /// Triangles that repeat another, dropped.
    pub duplicates: usize,
}

/// A vertex snapped to a grid of `quantum`, so that corners the mesh
/// meant to share compare equal.
type Key = (i64, i64);

/// Merges `triangles` (any orientation) into convex polygons. `size` is the
/// scene's extent, for the tolerances.
pub fn convex_cover(triangles: &[[[f64; 2]; 3]], size: f64) -> Cover {
    let quantum = 1e-9 * size.max(1e-300);
    let key = |p: [f64; 2]| -> Key {
        (
            (p[0] / quantum).round() as i64,
            (p[1] / quantum).round() as i64,
        )
    };
    let mut cover = Cover::default();
    let mut at: HashMap<Key, [f64; 2]> = HashMap::new();
    let mut seen = std::collections::HashSet::new();
    let mut pieces: Vec<Option<Vec<Key>>> = Vec::new();
    let mut flat: Vec<[[f64; 2]; 3]> = Vec::new();
    for t in triangles {
        let mut t = *t;
        if signed_area(&t) < 0.0 {
            t.swap(1, 2);
        }
        let keys = t.map(key);
        for (k, p) in keys.iter().zip(t) {
            at.entry(*k).or_insert(p);
        }
        let snapped = keys.map(|k| at[&k]);
        if keys[0] == keys[1]
            || keys[1] == keys[2]
            || keys[0] == keys[2]
            || check_convex(&snapped).is_err()
        {
            cover.degenerate += 1;
            flat.push(snapped);
            continue;
        }
        let mut sorted = keys;
        sorted.sort();
        if !seen.insert(sorted) {
            cover.duplicates += 1;
            continue;
        }
        pieces.push(Some(keys.to_vec()));
    }
    let point = |k: &Key| at[k];
    // Directed edge → the piece it bounds.
    let mut owner: HashMap<(Key, Key), usize> = HashMap::new();
    for (i, p) in pieces.iter().enumerate() {
        if let Some(p) = p {
            for e in edges(p) {
                owner.insert(e, i);
            }
        }
    }
    let mut i = 0;
    while i < pieces.len() {
        let Some(p) = pieces[i].clone() else {
            i += 1;
            continue;
        };
        let mut merged_one = false;
        for (a, b) in edges(&p) {
            let Some(&j) = owner.get(&(b, a)) else {
                continue;
            };
            if j == i {
                continue;
            }
            let Some(q) = pieces[j].clone() else {
                continue;
            };
            let union = join(&p, &q, a, b);
            let union = drop_straight(&union, &point);
            let outline: Vec<[f64; 2]> = union.iter().map(point).collect();
            if check_convex(&outline).is_err() {
                continue;
            }
            for e in edges(&p).chain(edges(&q)) {
                owner.remove(&e);
            }
            for e in edges(&union) {
                owner.insert(e, i);
            }
            pieces[i] = Some(union);
            pieces[j] = None;
            merged_one = true;
            break;
        }
        if !merged_one {
            i += 1;
        }
    }
    cover.polygons = pieces
        .into_iter()
        .flatten()
        .map(|p| p.iter().map(point).collect())
        .collect();
    cover.walls = walls(&flat, &cover.polygons, quantum, key);
    cover
}

/// The upright faces' shadows as segments (each flat triangle's longest
/// side), without repeats and without those on or inside a polygon.
fn walls(
    flat: &[[[f64; 2]; 3]],
    polygons: &[Vec<[f64; 2]>],
    quantum: f64,
    key: impl Fn([f64; 2]) -> Key,
) -> Vec<[[f64; 2]; 2]> {
    let covered = |p: [f64; 2]| {
        polygons.iter().any(|poly| {
            silrrt_core::geometry::polygon::edges(poly).all(|(a, b)| {
                let len = (b[0] - a[0]).hypot(b[1] - a[1]);
                cross(a, b, p) >= -1e3 * quantum * len
            })
        })
    };
    let mut seen = std::collections::HashSet::new();
    let mut out = Vec::new();
    for t in flat {
        let sides = [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])];
        let (a, b) = sides
            .into_iter()
            .max_by(|x, y| dist2(x.0, x.1).total_cmp(&dist2(y.0, y.1)))
            .unwrap_or((t[0], t[1]));
        if dist2(a, b) <= (1e3 * quantum).powi(2) {
            continue;
        }
        let (ka, kb) = (key(a), key(b));
        if !seen.insert((ka.min(kb), ka.max(kb))) {
            continue;
        }
        let mid = [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])];
        if covered(a) && covered(b) && covered(mid) {
            continue;
        }
        out.push([a, b]);
    }
    out
}

fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)
}

fn edges(p: &[Key]) -> impl Iterator<Item = (Key, Key)> + '_ {
    (0..p.len()).map(move |i| (p[i], p[(i + 1) % p.len()]))
}

/// The outline of `p` and `q` joined along `p`'s edge `a → b` (which `q`
/// runs `b → a`): `p` from `b` round to `a`, then `q` from after `a` to
/// before `b`.
fn join(p: &[Key], q: &[Key], a: Key, b: Key) -> Vec<Key> {
    let start = p.iter().position(|k| *k == b).unwrap_or(0);
    let mut out: Vec<Key> = (0..p.len()).map(|k| p[(start + k) % p.len()]).collect();
    let qa = q.iter().position(|k| *k == a).unwrap_or(0);
    for k in 1..q.len() - 1 {
        out.push(q[(qa + k) % q.len()]);
    }
    out
}

/// Drops vertices where the outline runs straight on (the joined edge's
/// ends often are).
fn drop_straight(p: &[Key], point: &impl Fn(&Key) -> [f64; 2]) -> Vec<Key> {
    let n = p.len();
    let keep: Vec<Key> = (0..n)
        .filter(|&i| {
            let (a, v, b) = (
                point(&p[(i + n - 1) % n]),
                point(&p[i]),
                point(&p[(i + 1) % n]),
            );
            let scale = (b[0] - a[0]).abs().max((b[1] - a[1]).abs()).max(1e-300);
            cross(a, v, b).abs() > 1e-12 * scale * scale
        })
        .map(|i| p[i])
        .collect();
    if keep.len() >= 3 { keep } else { p.to_vec() }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn area(c: &Cover) -> f64 {
        c.polygons.iter().map(|p| signed_area(p)).sum()
    }

    #[test]
    fn two_triangles_of_a_square_become_one_square() {
        let (a, b, c, d) = ([0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]);
        // Top and bottom faces of an extruded square, and a side sliver.
        let tris = [
            [a, b, c],
            [a, c, d],
            [a, c, b],
            [c, a, d],
            [a, b, [1.0, 0.0]],
        ];
        let cover = convex_cover(&tris, 2.0);
        assert_eq!(cover.polygons.len(), 1, "{cover:?}");
        assert_eq!(cover.polygons[0].len(), 4);
        assert_eq!((cover.duplicates, cover.degenerate), (2, 1));
        // The sliver lies on the square's side: no wall of its own.
        assert!(cover.walls.is_empty(), "{:?}", cover.walls);
        assert!((area(&cover) - 2.0).abs() < 1e-12);
    }

    #[test]
    fn an_upright_face_alone_is_a_wall() {
        // A vertical face from (0, 0) to (4, 0), seen from above.
        let tris = [
            [[0.0, 0.0], [4.0, 0.0], [4.0, 0.0]],
            [[0.0, 0.0], [4.0, 0.0], [0.0, 0.0]],
        ];
        let cover = convex_cover(&tris, 4.0);
        assert!(cover.polygons.is_empty());
        assert_eq!(cover.walls.len(), 1);
        let mut ends = cover.walls[0];
        ends.sort_by(|a, b| a.partial_cmp(b).unwrap());
        assert_eq!(ends, [[0.0, 0.0], [4.0, 0.0]]);
    }

    #[test]
    fn an_l_shape_stays_two_convex_pieces_of_the_same_area() {
        // An L of three unit squares, each split into two triangles.
        let sq = |x: f64, y: f64| {
            let (a, b, c, d) = ([x, y], [x + 1.0, y], [x + 1.0, y + 1.0], [x, y + 1.0]);
            [[a, b, c], [a, c, d]]
        };
        let tris: Vec<_> = [sq(0.0, 0.0), sq(1.0, 0.0), sq(0.0, 1.0)].concat();
        let cover = convex_cover(&tris, 2.0);
        assert_eq!(cover.polygons.len(), 2, "{cover:?}");
        for p in &cover.polygons {
            check_convex(p).unwrap();
        }
        assert!((area(&cover) - 3.0).abs() < 1e-12);
    }
}
