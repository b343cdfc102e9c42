//! Angle arithmetic: wrapping to `[-pi, pi)` and shortest-arc differences.

use std::f64::consts::{PI, TAU};

/// Wraps an angle to `[-pi, pi)`.
#[inline]
pub fn wrap(a: f64) -> f64 {
    let w = rem_tau(a + PI) - PI;
    // rem_euclid can return TAU itself for tiny negative inputs.
    if w >= PI { w - TAU } else { w }
}

/// `x.rem_euclid(TAU)`, to the bit, without the remainder call for the
/// values a planner meets (`x` within one turn of `[0, TAU)`): there the
/// remainder is `x`, `x - TAU` (exact, as `TAU / 2 <= x <= 2 TAU`) or, for
/// `-TAU < x < 0`, `x + TAU`, the sum `rem_euclid` itself makes (at
/// `-TAU` it returns `-0.0`, so that one goes the long way). The
/// remainder (a software `fmod`) was a twentieth of a rigid-body plan.
#[inline]
fn rem_tau(x: f64) -> f64 {
    if (0.0..TAU).contains(&x) {
        x
    } else if (TAU..2.0 * TAU).contains(&x) {
        x - TAU
    } else if x > -TAU && x < 0.0 {
        x + TAU
    } else {
        x.rem_euclid(TAU)
    }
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
    fn the_remainder_is_rem_euclid_to_the_bit() {
        let mut values = vec![0.0, -0.0, TAU, -TAU, 2.0 * TAU, PI, -PI, 1e-300, -1e-300];
        // Each side of every branch's edges, and a sweep over several turns.
        for edge in [0.0, TAU, 2.0 * TAU, -TAU] {
            let mut x: f64 = edge;
            for _ in 0..4 {
                x = x.next_up();
                values.push(x);
            }
            let mut x: f64 = edge;
            for _ in 0..4 {
                x = x.next_down();
                values.push(x);
            }
        }
        values.extend((0..20_000).map(|i| -20.0 + i as f64 * 0.002_000_3));
        values.extend([f64::INFINITY, f64::NEG_INFINITY, 1e17, -1e17]);
        for x in values {
            assert_eq!(rem_tau(x).to_bits(), x.rem_euclid(TAU).to_bits(), "{x:e}");
        }
        assert!(rem_tau(f64::NAN).is_nan());
    }

    #[test]
    fn shortest_diff_crosses_the_seam() {
        let d = shortest_diff(PI - 0.1, -PI + 0.1);
        assert!((d - 0.2).abs() < 1e-12);
        let d = shortest_diff(-PI + 0.1, PI - 0.1);
        assert!((d + 0.2).abs() < 1e-12);
    }
}
