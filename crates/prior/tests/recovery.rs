//! Demos drawn from a known linear Gaussian system are learned back, within a
//! statistical tolerance that tightens as the number of demos grows.

mod support;

use clamp_api::nalgebra::{DMatrix, DVector};
use clamp_api::{GaussMarkovPrior, PriorLearner, Transition};
use clamp_prior::{sample, BatchLearner, BatchParams, IncrementalLearnerPlugin, Structure};
use support::names;

fn truth() -> GaussMarkovPrior {
    let dt = 0.1;
    let mut phi = DMatrix::zeros(4, 4);
    let mut q = DMatrix::zeros(4, 4);
    for a in 0..2 {
        let (p, v) = (a, 2 + a);
        phi[(p, p)] = 1.0;
        phi[(p, v)] = dt;
        phi[(v, p)] = -0.5 * dt * (a + 1) as f64;
        phi[(v, v)] = 0.9;
        q[(p, p)] = 1e-4;
        q[(v, v)] = 4e-4;
        q[(p, v)] = 5e-5;
        q[(v, p)] = 5e-5;
    }
    let tr = Transition {
        phi,
        u: DVector::from_vec(vec![0.01, -0.02, 0.1, 0.05]),
        q,
    };
    GaussMarkovPrior::new(
        "truth",
        names(2),
        (0..7).map(|i| i as f64 * dt).collect(),
        DVector::from_vec(vec![0.5, -0.3, 0.0, 0.2]),
        DMatrix::from_diagonal(&DVector::from_vec(vec![0.04, 0.04, 0.09, 0.09])),
        vec![tr; 6],
    )
    .unwrap()
}

/// Largest error of Φ and largest relative error of diag Q over the steps.
fn errors(learner: &dyn PriorLearner, k: usize, seed: u64) -> (f64, f64) {
    let t = truth();
    let demos = sample(&t, k, seed, None).unwrap();
    let w = vec![vec![1.0; 7]; k];
    let p = learner.learn(&demos, &w).unwrap().prior;
    let mut e_phi: f64 = 0.0;
    let mut e_q: f64 = 0.0;
    for (a, b) in p.transitions().iter().zip(t.transitions()) {
        e_phi = e_phi.max((&a.phi - &b.phi).amax());
        for j in 0..4 {
            e_q = e_q.max((a.q[(j, j)] / b.q[(j, j)] - 1.0).abs());
        }
    }
    (e_phi, e_q)
}

#[test]
fn a_known_system_is_recovered_ever_better() {
    let batch_full = BatchLearner::new(BatchParams {
        structure: Structure::Full,
        ..Default::default()
    });
    let batch_axis = BatchLearner::default();
    let inc = IncrementalLearnerPlugin::default();
    let learners: [&dyn PriorLearner; 3] = [&batch_full, &batch_axis, &inc];
    for (n, l) in learners.iter().enumerate() {
        let (phi_small, q_small) = errors(*l, 50, 1);
        let (phi_big, q_big) = errors(*l, 2000, 2);
        // Standard errors: Φ ~ σ_v / (σ_x √K) ≈ 0.1/√K; Q ~ √(2/K).
        assert!(
            phi_small < 0.6 && phi_big < 0.1,
            "learner {n}: {phi_small} {phi_big}"
        );
        assert!(
            phi_big < phi_small / 2.5,
            "learner {n}: {phi_small} {phi_big}"
        );
        if n < 2 {
            // Batch Q is unbiased; the incremental mode divides by ν + p + 1.
            assert!(
                q_small < 1.2 && q_big < 0.2,
                "learner {n}: {q_small} {q_big}"
            );
            assert!(q_big < q_small / 2.5, "learner {n}: {q_small} {q_big}");
        }
    }
}
