//! Shared helpers of the integration tests: random demos and prior checks.
#![allow(dead_code)]

use clamp_api::nalgebra::DMatrix;
use clamp_api::{GaussMarkovPrior, Trajectory};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

pub fn names(d: usize) -> Vec<String> {
    (0..d).map(|j| format!("x{j}")).collect()
}

/// `k` random demos of `d` coordinates and `n` states on t = 0, 0.1, ...
pub fn random_demos(k: usize, d: usize, n: usize, seed: u64) -> Vec<Trajectory> {
    let mut rng = StdRng::seed_from_u64(seed);
    let times: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
    (0..k)
        .map(|_| {
            let s = DMatrix::from_fn(2 * d, n, |_, _| rng.random_range(-1.0..1.0));
            Trajectory::new(names(d), times.clone(), s).unwrap()
        })
        .collect()
}

pub fn random_weights(k: usize, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..k)
        .map(|_| (0..n).map(|_| rng.random_range(0.05..1.0)).collect())
        .collect()
}

pub fn scaled(demos: &[Trajectory], c: f64) -> Vec<Trajectory> {
    demos
        .iter()
        .map(|t| Trajectory::new(t.names().to_vec(), t.times().to_vec(), t.states() * c).unwrap())
        .collect()
}

/// Relative difference `‖a − b‖_max / max(‖b‖_max, tiny)`.
pub fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / b.amax().max(1e-300)
}

/// Every covariance finite and SPD.
pub fn assert_spd(p: &GaussMarkovPrior) {
    let spd = |m: &DMatrix<f64>| {
        m.iter().all(|v| v.is_finite())
            && (m - m.transpose()).amax() <= 1e-12 * m.amax()
            && m.clone().cholesky().is_some()
    };
    assert!(spd(p.initial_cov()), "Σ0 not SPD: {}", p.initial_cov());
    assert!(p.initial_mean().iter().all(|v| v.is_finite()));
    for (i, t) in p.transitions().iter().enumerate() {
        assert!(spd(&t.q), "Q[{i}] not SPD: {}", t.q);
        assert!(t.phi.iter().chain(t.u.iter()).all(|v| v.is_finite()));
    }
}
