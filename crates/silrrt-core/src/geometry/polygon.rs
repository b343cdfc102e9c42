//! Convex polygons, the 2D obstacle that meshes and maps import into:
//! the validity rule every polygon passes, and the measures that the point
//! cloud, the renderers and the editors share.
//!
//! A polygon is its vertices in counter-clockwise order, the last joined
//! to the first. It must be strictly convex: every vertex lies strictly to
//! the left of every edge it is not on, with a tolerance relative to the
//! polygon's size. [`check_convex`] tests the cheap faults first (too few
//! or repeated vertices, a clockwise order, a vertex where the outline does
//! not turn left), so the error names the commonest mistake, then the
//! every-vertex rule, which alone catches an outline that winds twice.

use thiserror::Error;

/// Why a list of vertices is not a valid convex polygon.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum PolygonFault {
    /// A coordinate is NaN or infinite.
    #[error("vertex {0} is not finite")]
    NonFinite(usize),
    /// Fewer than three vertices.
    #[error("a polygon needs at least 3 vertices, got {0}")]
    TooFew(usize),
    /// Two consecutive vertices coincide.
    #[error("vertices {0} and {1} coincide")]
    Repeated(usize, usize),
    /// The outline encloses no area, or winds clockwise.
    #[error("the vertices run clockwise or enclose no area; list them counter-clockwise")]
    Clockwise,
    /// The outline turns right, or runs straight on, at a vertex.
    #[error("is not convex: the outline does not turn left at vertex {0}")]
    NotConvex(usize),
    /// Every turn is a left turn, yet the outline winds round more than
    /// once (a star).
    #[error("is not convex: the outline crosses itself")]
    SelfCrossing,
}

/// Relative tolerance of the convexity test, against the squared size.
const CONVEX_TOLERANCE: f64 = 1e-10;

/// Checks that `vertices` form a strictly convex, counter-clockwise polygon.
pub fn check_convex(vertices: &[[f64; 2]]) -> Result<(), PolygonFault> {
    let n = vertices.len();
    if n < 3 {
        return Err(PolygonFault::TooFew(n));
    }
    if let Some(i) = vertices
        .iter()
        .position(|v| !(v[0].is_finite() && v[1].is_finite()))
    {
        return Err(PolygonFault::NonFinite(i));
    }
    let (lo, hi) = bounding_box(vertices);
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let tol = CONVEX_TOLERANCE * size * size;
    for i in 0..n {
        let j = (i + 1) % n;
        let (a, b) = (vertices[i], vertices[j]);
        if (b[0] - a[0]).abs() <= 1e-12 * size && (b[1] - a[1]).abs() <= 1e-12 * size {
            return Err(PolygonFault::Repeated(i, j));
        }
    }
    if signed_area(vertices) <= tol {
        return Err(PolygonFault::Clockwise);
    }
    for i in 0..n {
        let (before, after) = (vertices[(i + n - 1) % n], vertices[(i + 1) % n]);
        if cross(before, vertices[i], after) <= tol {
            return Err(PolygonFault::NotConvex(i));
        }
    }
    // Left turns alone allow a star; every vertex strictly left of every
    // edge does not.
    for i in 0..n {
        let j = (i + 1) % n;
        for (k, &p) in vertices.iter().enumerate() {
            if k != i && k != j && cross(vertices[i], vertices[j], p) <= tol {
                return Err(PolygonFault::SelfCrossing);
            }
        }
    }
    Ok(())
}

/// `(b - a) × (p - a)`: positive when `p` is left of the line `a → b`.
pub fn cross(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
}

/// The signed area (positive counter-clockwise), by the shoelace formula.
pub fn signed_area(vertices: &[[f64; 2]]) -> f64 {
    let n = vertices.len();
    let mut twice = 0.0;
    for i in 0..n {
        let (a, b) = (vertices[i], vertices[(i + 1) % n]);
        twice += a[0] * b[1] - b[0] * a[1];
    }
    0.5 * twice
}

/// The length of the outline.
pub fn perimeter(vertices: &[[f64; 2]]) -> f64 {
    edges(vertices).map(|(a, b)| distance(a, b)).sum()
}

/// The corners of the axis-aligned box around the vertices.
pub fn bounding_box(vertices: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for v in vertices {
        for i in 0..2 {
            lo[i] = lo[i].min(v[i]);
            hi[i] = hi[i].max(v[i]);
        }
    }
    (lo, hi)
}

/// The mean of the vertices: inside a convex polygon, and what the editors
/// move a polygon by.
pub fn vertex_mean(vertices: &[[f64; 2]]) -> [f64; 2] {
    let n = vertices.len().max(1) as f64;
    let sx: f64 = vertices.iter().map(|v| v[0]).sum();
    let sy: f64 = vertices.iter().map(|v| v[1]).sum();
    [sx / n, sy / n]
}

/// The point at arc length `t` (in `[0, perimeter)`) along the outline,
/// from vertex 0.
pub fn boundary_point(vertices: &[[f64; 2]], mut t: f64) -> [f64; 2] {
    let mut last = vertices[0];
    for (a, b) in edges(vertices) {
        let len = distance(a, b);
        if t < len {
            let f = t / len;
            return [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
        }
        t -= len;
        last = b;
    }
    last
}

/// A point uniform by area inside the polygon, from three uniform draws
/// in `[0, 1)`: a triangle of the fan from vertex 0 chosen by area, then a
/// point uniform in it.
pub fn interior_point(vertices: &[[f64; 2]], pick: f64, u: f64, v: f64) -> [f64; 2] {
    let o = vertices[0];
    let fan: Vec<f64> = (1..vertices.len() - 1)
        .map(|i| cross(o, vertices[i], vertices[i + 1]).max(0.0))
        .collect();
    let total: f64 = fan.iter().sum();
    let mut t = pick * total;
    let mut k = fan.len() - 1;
    for (i, area) in fan.iter().enumerate() {
        if t < *area {
            k = i;
            break;
        }
        t -= area;
    }
    let (b, c) = (vertices[k + 1], vertices[k + 2]);
    // Folding the unit square onto the triangle keeps the density uniform.
    let (u, v) = if u + v > 1.0 {
        (1.0 - u, 1.0 - v)
    } else {
        (u, v)
    };
    [
        o[0] + u * (b[0] - o[0]) + v * (c[0] - o[0]),
        o[1] + u * (b[1] - o[1]) + v * (c[1] - o[1]),
    ]
}

/// Each edge as `(from, to)`, the last closing the outline.
pub fn edges(vertices: &[[f64; 2]]) -> impl Iterator<Item = ([f64; 2], [f64; 2])> + '_ {
    let n = vertices.len();
    (0..n).map(move |i| (vertices[i], vertices[(i + 1) % n]))
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (b[0] - a[0]).hypot(b[1] - a[1])
}

#[cfg(test)]
mod tests {
    use super::*;

    const SQUARE: [[f64; 2]; 4] = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];

    #[test]
    fn a_counter_clockwise_square_is_convex() {
        assert_eq!(check_convex(&SQUARE), Ok(()));
        assert_eq!(signed_area(&SQUARE), 4.0);
        assert_eq!(perimeter(&SQUARE), 8.0);
        assert_eq!(vertex_mean(&SQUARE), [1.0, 1.0]);
        assert_eq!(boundary_point(&SQUARE, 3.0), [2.0, 1.0]);
    }

    #[test]
    fn each_fault_is_named() {
        assert_eq!(check_convex(&SQUARE[..2]), Err(PolygonFault::TooFew(2)));
        let mut nan = SQUARE;
        nan[3][1] = f64::NAN;
        assert_eq!(check_convex(&nan), Err(PolygonFault::NonFinite(3)));
        let mut clockwise = SQUARE;
        clockwise.reverse();
        assert_eq!(check_convex(&clockwise), Err(PolygonFault::Clockwise));
        let repeated = [[0.0, 0.0], [2.0, 0.0], [2.0, 0.0], [0.0, 2.0]];
        assert_eq!(check_convex(&repeated), Err(PolygonFault::Repeated(1, 2)));
        let collinear = [[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 2.0]];
        assert_eq!(check_convex(&collinear), Err(PolygonFault::NotConvex(1)));
        // An arrowhead: vertex 2 dents the outline.
        let dented = [[0.0, 0.0], [4.0, 0.0], [1.0, 1.0], [0.0, 4.0]];
        assert_eq!(check_convex(&dented), Err(PolygonFault::NotConvex(2)));
        // A pentagram winds twice with left turns only.
        let star: Vec<[f64; 2]> = (0..5)
            .map(|i| {
                let a = std::f64::consts::TAU * (2 * i) as f64 / 5.0;
                [a.cos(), a.sin()]
            })
            .collect();
        assert_eq!(check_convex(&star), Err(PolygonFault::SelfCrossing));
    }

    #[test]
    fn interior_points_fall_inside() {
        let hexagon: Vec<[f64; 2]> = (0..6)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / 6.0;
                [3.0 + a.cos(), 4.0 + a.sin()]
            })
            .collect();
        check_convex(&hexagon).unwrap();
        for k in 0..200 {
            let f = |m: u64| ((k as u64 * m) % 997) as f64 / 997.0;
            let p = interior_point(&hexagon, f(31), f(57), f(89));
            assert!(
                edges(&hexagon).all(|(a, b)| cross(a, b, p) >= -1e-12),
                "{p:?}"
            );
        }
    }
}
