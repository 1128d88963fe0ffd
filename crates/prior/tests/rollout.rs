//! Rollouts: mean and covariance propagation, and seeded samples that agree with them.

use clamp_api::nalgebra::{DMatrix, DVector};
use clamp_api::{GaussMarkovPrior, Transition};
use clamp_prior::{rollout, rollout_from, sample};

fn prior() -> GaussMarkovPrior {
    let tr = Transition {
        phi: DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 0.95]),
        u: DVector::from_vec(vec![0.0, 0.05]),
        q: DMatrix::from_row_slice(2, 2, &[1e-3, 2e-4, 2e-4, 4e-3]),
    };
    GaussMarkovPrior::new(
        "p",
        vec!["x".into()],
        vec![0.0, 0.1, 0.2, 0.3],
        DVector::from_vec(vec![1.0, 0.0]),
        DMatrix::identity(2, 2) * 0.01,
        vec![tr; 3],
    )
    .unwrap()
}

#[test]
fn moments_follow_the_recursion() {
    let p = prior();
    let r = rollout(&p);
    let t = &p.transitions()[0];
    let m1 = &t.phi * p.initial_mean() + &t.u;
    let c1 = &t.phi * p.initial_cov() * t.phi.transpose() + &t.q;
    assert!((&r.means[1] - m1).amax() < 1e-15);
    assert!((&r.covs[1] - c1).amax() < 1e-15);
    assert_eq!(r.means.len(), 4);
    let s = rollout_from(&p, &[2.0, 1.0]).unwrap();
    assert_eq!(s.covs[0], DMatrix::zeros(2, 2));
    assert!((&s.covs[1] - &t.q).amax() < 1e-15);
    assert!(rollout_from(&p, &[1.0]).is_err());
}

#[test]
fn seeded_samples_repeat_and_match_the_moments() {
    let p = prior();
    let a = sample(&p, 4000, 42, None).unwrap();
    let b = sample(&p, 4000, 42, None).unwrap();
    assert_eq!(a[17], b[17]);
    let r = rollout(&p);
    let mean: f64 = a.iter().map(|t| t.state(3)[1]).sum::<f64>() / a.len() as f64;
    let var: f64 = a
        .iter()
        .map(|t| (t.state(3)[1] - mean).powi(2))
        .sum::<f64>()
        / a.len() as f64;
    let sd = r.covs[3][(1, 1)].sqrt();
    assert!((mean - r.means[3][1]).abs() < 4.0 * sd / (a.len() as f64).sqrt());
    assert!((var / r.covs[3][(1, 1)] - 1.0).abs() < 0.1);
    let from = sample(&p, 3, 1, Some(&[0.0, 0.0])).unwrap();
    assert_eq!(from[2].state(0), &[0.0, 0.0]);
}
