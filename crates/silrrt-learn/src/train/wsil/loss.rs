//! WSIL's losses: each buffered path's weight, the weighted sampler NLL
//! with its entropy bonus, and the estimator's masked squared error.

use crate::train::buffer::PathSource;
use burn::tensor::{Device, Tensor, TensorData};

/// The weight of a path: `1 / (1 + exp(C_real − C_est − K))`; near 1 for
/// paths shorter than predicted, near 0 for much longer ones.
pub fn weight(c_real: f64, c_est: f64, k: f64) -> f64 {
    1.0 / (1.0 + (c_real - c_est - k).exp())
}

/// Per query, 1 where the estimator learns from its path and 0 where not:
/// plain-RRT episodes are left out unless `include_rrt`.
pub fn estimator_mask(sources: &[PathSource], include_rrt: bool) -> Vec<f32> {
    sources
        .iter()
        .map(|&s| (include_rrt || s != PathSource::Rrt) as u8 as f32)
        .collect()
}

/// The estimator loss `½(C_real − C_est)²`, averaged over the queries whose
/// mask is 1 (zero, with no gradient, when none is).
pub fn masked_half_mse(
    c_real: Tensor<1>,
    c_est: Tensor<1>,
    mask: &[f32],
    device: &Device,
) -> Tensor<1> {
    let n = mask.len();
    let kept = mask.iter().sum::<f32>().max(1.0);
    let m = Tensor::<1>::from_data(TensorData::new(mask.to_vec(), [n]), device);
    ((c_real - c_est).powf_scalar(2.0) * m)
        .sum()
        .mul_scalar(0.5 / kept as f64)
}

/// The WSIL sampler loss: `mean(w · NLL) − λ · mean(H)`. `nll`, `entropy` and
/// `w` are per query, shape `[B]`.
pub fn sampler_loss(nll: Tensor<1>, entropy: Tensor<1>, w: Tensor<1>, lambda: f64) -> Tensor<1> {
    (nll * w).mean() - entropy.mean().mul_scalar(lambda)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::train::scalar;
    #[test]
    fn weight_follows_the_formula() {
        assert!((weight(10.0, 10.0, 0.0) - 0.5).abs() < 1e-12);
        // Shorter than predicted: weight above one half; longer: below.
        assert!(weight(8.0, 10.0, 0.0) > 0.88 && weight(8.0, 10.0, 0.0) < 0.881);
        assert!((weight(12.0, 10.0, 0.0) - 1.0 / (1.0 + 2f64.exp())).abs() < 1e-12);
        // A large K lets nearly everything in.
        assert!(weight(15.0, 10.0, 8.0) > 0.95);
    }

    #[test]
    fn loss_weights_the_nll_and_rewards_entropy() {
        let d = Device::flex();
        let t = |v: Vec<f32>| Tensor::<1>::from_data(TensorData::new(v, [2]), &d);
        // mean(w·nll) − λ·mean(H) = mean(0.5·2, 1·4) − 0.1·mean(1, 3) = 2.5 − 0.2.
        let l = sampler_loss(t(vec![2.0, 4.0]), t(vec![1.0, 3.0]), t(vec![0.5, 1.0]), 0.1);
        assert!((scalar(&l) - 2.3).abs() < 1e-6);
        // More entropy, lower loss: the term rewards exploration.
        let l2 = sampler_loss(t(vec![2.0, 4.0]), t(vec![2.0, 4.0]), t(vec![0.5, 1.0]), 0.1);
        assert!(scalar(&l2) < scalar(&l));
        // Zero weight removes a query's NLL.
        let l3 = sampler_loss(
            t(vec![2.0, 400.0]),
            t(vec![0.0, 0.0]),
            t(vec![1.0, 0.0]),
            0.1,
        );
        assert!((scalar(&l3) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn the_estimator_leaves_out_rrt_episodes_unless_asked() {
        let sources = [PathSource::Demo, PathSource::Rrt, PathSource::SilRrtStar];
        assert_eq!(estimator_mask(&sources, false), vec![1.0, 0.0, 1.0]);
        assert_eq!(estimator_mask(&sources, true), vec![1.0, 1.0, 1.0]);
        let d = Device::flex();
        let t = |v: Vec<f32>| Tensor::<1>::from_data(TensorData::new(v, [3]), &d);
        // ½ · mean over kept queries of (real − est)²: (½·4 + ½·16) / 2 = 5;
        // the RRT query's error (100²) is not in it.
        let l = masked_half_mse(
            t(vec![12.0, 110.0, 6.0]),
            t(vec![10.0, 10.0, 10.0]),
            &[1.0, 0.0, 1.0],
            &d,
        );
        assert!((scalar(&l) - 5.0).abs() < 1e-5);
        // Nothing kept: zero, not NaN.
        let none = masked_half_mse(t(vec![1.0; 3]), t(vec![0.0; 3]), &[0.0; 3], &d);
        assert_eq!(scalar(&none), 0.0);
    }

    #[test]
    fn old_buffers_read_as_demonstrations() {
        let p: crate::train::buffer::BufferedPath =
            serde_json::from_str(r#"{"workspace": 0, "path": [[0, 0], [1, 1]], "cost": 1.4}"#)
                .unwrap();
        assert_eq!(p.source, PathSource::Demo);
    }
}
