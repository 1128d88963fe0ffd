//! Human-like timing: a minimum-jerk progress along a path with per-demo variations of
//! pace, and small smooth tremor.

use crate::api::nalgebra::{DMatrix, Vector3};
use rand::Rng;
use rand_distr::{Distribution, Normal};

/// How a person's motion along a path is timed and perturbed.
#[derive(Debug, Clone, Copy)]
pub struct Timing {
    /// Number of samples.
    pub samples: usize,
    /// Sampling rate (Hz).
    pub rate: f64,
    /// Spread of the pace exponent (0: every demo has the same minimum-jerk profile).
    pub pace_spread: f64,
    /// Standard deviation of the tremor (m), low-pass filtered.
    pub noise: f64,
}

/// Minimum-jerk progress `10τ³ − 15τ⁴ + 6τ⁵`.
fn min_jerk(tau: f64) -> f64 {
    tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau)
}

/// Arc-length interpolation of `path` at fraction `s ∈ [0, 1]` of its length.
fn at_fraction(path: &[Vector3<f64>], cumulative: &[f64], s: f64) -> Vector3<f64> {
    let target = s * cumulative[cumulative.len() - 1];
    let j = cumulative
        .partition_point(|c| *c < target)
        .clamp(1, path.len() - 1);
    let (c0, c1) = (cumulative[j - 1], cumulative[j]);
    let a = if c1 > c0 {
        (target - c0) / (c1 - c0)
    } else {
        0.0
    };
    path[j - 1] + (path[j] - path[j - 1]) * a
}

impl Timing {
    /// Sample `path` in time: returns times and a `3 × samples` position matrix.
    pub fn sample(&self, path: &[Vector3<f64>], rng: &mut impl Rng) -> (Vec<f64>, DMatrix<f64>) {
        let mut cumulative = vec![0.0];
        for w in path.windows(2) {
            cumulative.push(cumulative.last().unwrap() + (w[1] - w[0]).norm());
        }
        // A pace exponent γ warps time (τ ↦ τ^γ): γ < 1 hurries at the start, γ > 1 lingers.
        let gamma = (rng.random_range(-1.0..1.0) * self.pace_spread).exp();
        let n = self.samples;
        let normal = Normal::new(0.0, 1.0).expect("unit normal");
        let mut noise = vec![Vector3::zeros(); n];
        // Smooth tremor: white noise through a short moving average, zero at the ends.
        let raw: Vec<Vector3<f64>> = (0..n + 8)
            .map(|_| Vector3::from_fn(|_, _| normal.sample(rng)))
            .collect();
        for (i, v) in noise.iter_mut().enumerate() {
            let s: Vector3<f64> = raw[i..i + 9].iter().sum();
            let taper = (std::f64::consts::PI * i as f64 / (n - 1) as f64).sin();
            *v = s * (self.noise / 3.0 * taper);
        }
        let times: Vec<f64> = (0..n).map(|i| i as f64 / self.rate).collect();
        let pos = DMatrix::from_fn(3, n, |r, i| {
            let tau = (i as f64 / (n - 1) as f64).powf(gamma);
            (at_fraction(path, &cumulative, min_jerk(tau)) + noise[i])[r]
        });
        (times, pos)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn starts_and_ends_on_the_path_ends() {
        let path =
            super::super::path::straight(&Vector3::zeros(), &Vector3::new(1.0, 0.0, 0.0), 50);
        let t = Timing {
            samples: 100,
            rate: 46.0,
            pace_spread: 0.2,
            noise: 0.001,
        };
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let (times, p) = t.sample(&path, &mut rng);
        assert_eq!(times.len(), 100);
        assert!((times[99] - 99.0 / 46.0).abs() < 1e-12);
        assert!(p.column(0).norm() < 1e-12);
        assert!((p.column(99) - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-9);
        // Progress is monotone along x up to the tremor.
        for i in 1..100 {
            assert!(p[(0, i)] >= p[(0, i - 1)] - 0.003);
        }
    }
}
