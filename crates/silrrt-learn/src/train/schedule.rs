//! The learning rate over a supervised run: constant, as in the paper and
//! every model shipped before 2026-12-23, or decayed to zero along a
//! half cosine.
//!
//! Why: with a constant rate the weights a run ends with are one point of
//! Adam's noisy walk, so two training seeds of the same recipe can differ
//! by a point of success (docs/experiments/hard-sets.md). A rate that falls
//! to zero over the run (or over a short fine-tuning from a trained model,
//! `silrrt train --init-model`) ends it in a low point of the loss instead
//! of wherever the last batches left it. Measured on the rigid body and the
//! snake (results/2026-12-23-rigid-cosine, results/2026-12-23-snake-anneal):
//! it fits the demonstrations better, unseen ones too, and plans worse, so
//! the default stays constant.

use serde::{Deserialize, Serialize};
use silrrt_core::named::Named;

/// How the learning rate moves over a run's iterations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LrSchedule {
    /// The base rate at every iteration.
    #[default]
    Constant,
    /// `base · (1 + cos(π · i / n)) / 2` at iteration `i` of `n`: the base
    /// rate at the first, half of it midway, near zero at the last.
    Cosine,
}

impl Named for LrSchedule {
    const ALL: &'static [LrSchedule] = &[LrSchedule::Constant, LrSchedule::Cosine];

    fn name(self) -> &'static str {
        match self {
            LrSchedule::Constant => "constant",
            LrSchedule::Cosine => "cosine",
        }
    }
}

impl LrSchedule {
    /// The rate of iteration `it` (counted from 0) of a run of
    /// `iterations`, whose base rate is `base`. A resumed run gets the
    /// rates it would have had without the break, since they depend on the
    /// iteration only.
    pub fn rate(self, base: f64, it: usize, iterations: usize) -> f64 {
        match self {
            LrSchedule::Constant => base,
            LrSchedule::Cosine => {
                let t = it as f64 / iterations.max(1) as f64;
                base * 0.5 * (1.0 + (std::f64::consts::PI * t.min(1.0)).cos())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_keeps_the_base_rate() {
        for it in [0, 1, 499, 999] {
            assert_eq!(LrSchedule::Constant.rate(3e-4, it, 1000), 3e-4);
        }
    }

    #[test]
    fn cosine_starts_at_the_base_halves_midway_and_falls_to_near_zero() {
        let c = LrSchedule::Cosine;
        assert_eq!(c.rate(3e-4, 0, 1000), 3e-4);
        assert!((c.rate(3e-4, 500, 1000) - 1.5e-4).abs() < 1e-12);
        let last = c.rate(3e-4, 999, 1000);
        assert!(last > 0.0 && last < 1e-8, "{last}");
        let rates: Vec<f64> = (0..1000).map(|i| c.rate(3e-4, i, 1000)).collect();
        assert!(rates.windows(2).all(|w| w[1] < w[0]), "not falling");
    }

    #[test]
    fn names_round_trip_as_the_flag_and_the_json_spell_them() {
        for s in LrSchedule::ALL {
            assert_eq!(LrSchedule::from_name(s.name()), Some(*s));
            let json = serde_json::to_string(s).unwrap();
            assert_eq!(json, format!("\"{}\"", s.name()));
        }
    }
}
