//! Weighted mean and covariance of the demos' first states (the initial Gaussian), and the
//! effective sample size `z` of paper eq. 8 shared with the batch learner.

use clamp_api::nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::options::weak_weights;

/// Fewer effective demos than this (Kish: `n_eff = (Σw)²/Σw²`) count as one: `z` is then
/// treated as `≤ 0`. Without this margin, weights such as `[1, 1e-14]` give a `z` of
/// `1e-14`, and `E W Eᵀ / z` divides the ridge's residual on the heavy demo by it.
pub const MIN_EFFECTIVE_DEMOS: f64 = 1.1;

/// `z = (tr(W)² − tr(WᵀW)) / tr(W)` from `Σw` and `Σw²` (paper eq. 8); `None` when it is
/// not positive, i.e. at most one weight is non-zero, or fewer than
/// [`MIN_EFFECTIVE_DEMOS`] demos effectively count.
pub fn effective_count(sum_w: f64, sum_w2: f64) -> Option<f64> {
    if sum_w <= 0.0 || sum_w * sum_w < MIN_EFFECTIVE_DEMOS * sum_w2 {
        return None;
    }
    let z = (sum_w * sum_w - sum_w2) / sum_w;
    (z > 0.0).then_some(z)
}

/// Running weighted (West) and unweighted (Welford) mean and scatter of vectors; memory
/// does not grow with the number of vectors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Moments {
    /// Number of vectors.
    pub count: f64,
    /// `Σw`.
    pub sum_w: f64,
    /// `Σw²`.
    pub sum_w2: f64,
    /// Weighted mean.
    pub mean: Vec<f64>,
    /// Weighted scatter `Σ w (x − μ)(x − μ)ᵀ`, row-major.
    pub scatter: Vec<f64>,
    /// Unweighted mean.
    pub plain_mean: Vec<f64>,
    /// Unweighted scatter, row-major.
    pub plain_scatter: Vec<f64>,
}

/// How the covariance of [`Moments::estimate`] was obtained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MomentsFallback {
    /// Weighted, as asked.
    None,
    /// Every weight was zero: uniform weights were used.
    AllWeightsZero,
    /// The weights summed to less than `min_weight`: uniform weights were used.
    WeakWeights,
    /// `z ≤ 0`: the mean is weighted, the covariance is the unweighted one.
    OneEffective,
    /// A single vector: no covariance (zero, left to the floor).
    Single,
}

impl Moments {
    /// No data, dimension `dim`.
    pub fn new(dim: usize) -> Self {
        Moments {
            count: 0.0,
            sum_w: 0.0,
            sum_w2: 0.0,
            mean: vec![0.0; dim],
            scatter: vec![0.0; dim * dim],
            plain_mean: vec![0.0; dim],
            plain_scatter: vec![0.0; dim * dim],
        }
    }

    fn update(mean: &mut [f64], scatter: &mut [f64], x: &[f64], w: f64, total: f64) {
        let n = x.len();
        if w <= 0.0 {
            return;
        }
        let before: Vec<f64> = x.iter().zip(mean.iter()).map(|(a, m)| a - m).collect();
        for j in 0..n {
            mean[j] += w / total * before[j];
        }
        for i in 0..n {
            for j in 0..n {
                scatter[i * n + j] += w * before[i] * (x[j] - mean[j]);
            }
        }
    }

    /// Add `x` with weight `w ≥ 0`.
    pub fn add(&mut self, x: &[f64], w: f64) {
        self.count += 1.0;
        self.sum_w += w;
        self.sum_w2 += w * w;
        Self::update(&mut self.mean, &mut self.scatter, x, w, self.sum_w);
        Self::update(
            &mut self.plain_mean,
            &mut self.plain_scatter,
            x,
            1.0,
            self.count,
        );
    }

    /// Mean and covariance (symmetrised, unfloored) with the fallback used: weighted
    /// scatter over `z`; with all weights zero, or weights summing to less than
    /// `min_weight`, the unweighted moments; with `z ≤ 0` the weighted mean and the
    /// unweighted covariance (over `count − 1`); with one vector a zero covariance.
    pub fn estimate(&self, min_weight: f64) -> (DVector<f64>, DMatrix<f64>, MomentsFallback) {
        let n = self.mean.len();
        let sym = |s: &[f64], z: f64| {
            DMatrix::from_fn(n, n, |i, j| 0.5 * (s[i * n + j] + s[j * n + i]) / z)
        };
        let plain = || {
            if self.count >= 2.0 {
                sym(&self.plain_scatter, self.count - 1.0)
            } else {
                DMatrix::zeros(n, n)
            }
        };
        if weak_weights(self.sum_w, min_weight) {
            let fb = if self.count < 2.0 {
                MomentsFallback::Single
            } else if self.sum_w <= 0.0 {
                MomentsFallback::AllWeightsZero
            } else {
                MomentsFallback::WeakWeights
            };
            return (DVector::from_column_slice(&self.plain_mean), plain(), fb);
        }
        let mean = DVector::from_column_slice(&self.mean);
        match effective_count(self.sum_w, self.sum_w2) {
            Some(z) => (mean, sym(&self.scatter, z), MomentsFallback::None),
            None if self.count >= 2.0 => (mean, plain(), MomentsFallback::OneEffective),
            None => (mean, DMatrix::zeros(n, n), MomentsFallback::Single),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weighted_moments_match_two_pass() {
        let xs = [[1.0, 2.0], [3.0, -1.0], [0.5, 0.0], [2.0, 2.0]];
        let ws = [1.0, 0.5, 0.25, 1.0];
        let mut m = Moments::new(2);
        for (x, w) in xs.iter().zip(ws) {
            m.add(x, w);
        }
        let sw: f64 = ws.iter().sum();
        let mu: Vec<f64> = (0..2)
            .map(|j| xs.iter().zip(ws).map(|(x, w)| w * x[j]).sum::<f64>() / sw)
            .collect();
        let z = effective_count(sw, ws.iter().map(|w| w * w).sum()).unwrap();
        let (mean, cov, fb) = m.estimate(0.0);
        assert_eq!(fb, MomentsFallback::None);
        for i in 0..2 {
            assert!((mean[i] - mu[i]).abs() < 1e-14);
            for j in 0..2 {
                let s: f64 = xs
                    .iter()
                    .zip(ws)
                    .map(|(x, w)| w * (x[i] - mu[i]) * (x[j] - mu[j]))
                    .sum();
                assert!((cov[(i, j)] - s / z).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn degenerate_weights_fall_back() {
        assert_eq!(effective_count(1.0, 1.0), None);
        assert_eq!(effective_count(0.0, 0.0), None);
        assert_eq!(effective_count(2.0, 2.0), Some(1.0));
        let mut m = Moments::new(1);
        m.add(&[1.0], 0.0);
        m.add(&[3.0], 0.0);
        let (mean, cov, fb) = m.estimate(0.0);
        assert_eq!(
            (mean[0], cov[(0, 0)], fb),
            (2.0, 2.0, MomentsFallback::AllWeightsZero)
        );
        let mut m = Moments::new(1);
        m.add(&[1.0], 1.0);
        m.add(&[3.0], 0.0);
        let (mean, cov, fb) = m.estimate(0.0);
        assert_eq!(
            (mean[0], cov[(0, 0)], fb),
            (1.0, 2.0, MomentsFallback::OneEffective)
        );
    }
}
