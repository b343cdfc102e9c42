//! Angle arithmetic: wrapping to `[-pi, pi)` and shortest-arc differences.

use std::f64::consts::{PI, TAU};

/// Wraps an angle to `[-pi, pi)`.
pub fn wrap(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(TAU) - PI;
    // rem_euclid can return TAU itself for tiny negative inputs.
    if w >= PI { w - TAU } else { w }
}

/// The signed shortest-arc difference `b - a`, in `[-pi, pi)`.
pub fn shortest_diff(a: f64, b: f64) -> f64 {
    wrap(b - a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_stays_in_range() {
        for &a in &[0.0, PI, -PI, 3.0 * PI, -7.5, 100.0, -1e-18, TAU] {
            let w = wrap(a);
            assert!((-PI..PI).contains(&w), "{a} -> {w}");
            assert!(((a - w) / TAU - ((a - w) / TAU).round()).abs() < 1e-9);
        }
    }

    #[test]
    fn shortest_diff_crosses_the_seam() {
        let d = shortest_diff(PI - 0.1, -PI + 0.1);
        assert!((d - 0.2).abs() < 1e-12);
        let d = shortest_diff(-PI + 0.1, PI - 0.1);
        assert!((d + 0.2).abs() < 1e-12);
    }
}
