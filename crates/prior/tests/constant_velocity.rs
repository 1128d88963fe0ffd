//! The constant-velocity prior (`prior = "constant-velocity"`): batch and incremental give
//! the same prior for the same data and weights (the incremental one combines its paper
//! posterior with the prior when it is built), motion at constant velocity is learned
//! exactly whatever κ, and where the weights leave no effective demo the prior is the
//! constant-velocity model with its noise.

mod support;

use clamp_api::nalgebra::DMatrix;
use clamp_api::{PriorLearner, Trajectory};
use clamp_prior::conjugate::{cv_mean, DynamicsPrior};
use clamp_prior::{
    BatchLearner, BatchParams, Floor, IncrementalLearnerPlugin, IncrementalParams, Structure,
};
use support::*;

const TINY: Floor = Floor {
    relative: 1e-30,
    absolute: 0.0,
};

fn learners(structure: Structure, kappa: f64) -> (BatchLearner, IncrementalLearnerPlugin) {
    let prior = DynamicsPrior::ConstantVelocity { kappa };
    (
        BatchLearner::new(BatchParams {
            structure,
            floor: TINY,
            min_weight: 0.0,
            prior,
            ..Default::default()
        }),
        IncrementalLearnerPlugin::new(IncrementalParams {
            structure,
            floor: TINY,
            min_weight: 0.0,
            prior,
            ..Default::default()
        }),
    )
}

#[test]
fn batch_and_incremental_agree_for_the_same_prior() {
    let (k, d, n) = (4, 2, 6);
    let demos = random_demos(k, d, n, 31);
    let weights = random_weights(k, n, 32);
    for structure in [Structure::PerAxis, Structure::Full] {
        for kappa in [0.1, 1.0, 10.0] {
            let (bat, inc) = learners(structure, kappa);
            let b = bat.learn(&demos, &weights).unwrap().prior;
            let i = inc.learn(&demos, &weights).unwrap().prior;
            assert_spd(&b);
            for (s, (x, y)) in b.transitions().iter().zip(i.transitions()).enumerate() {
                assert!(
                    rel(&y.phi, &x.phi) < 1e-7,
                    "step {s}: {:e}",
                    rel(&y.phi, &x.phi)
                );
                assert!((&y.u - &x.u).amax() < 1e-7 * (1.0 + x.u.amax()));
                assert!(rel(&y.q, &x.q) < 1e-7, "step {s}: Q {:e}", rel(&y.q, &x.q));
            }
        }
    }
}

/// Demos that move exactly at constant velocity (each its own) on an uneven grid.
fn constant_velocity_demos(k: usize) -> Vec<Trajectory> {
    let times = vec![0.0, 0.1, 0.25, 0.3, 0.5, 0.65];
    (0..k)
        .map(|j| {
            let (p0, v) = (
                [0.3 * j as f64, -0.2],
                [1.0 - 0.4 * j as f64, 0.5 + 0.1 * j as f64],
            );
            let s = DMatrix::from_fn(4, times.len(), |r, i| {
                if r < 2 {
                    p0[r] + v[r] * times[i]
                } else {
                    v[r - 2]
                }
            });
            Trajectory::new(names(2), times.clone(), s).unwrap()
        })
        .collect()
}

#[test]
fn constant_velocity_motion_is_learned_exactly_whatever_kappa() {
    let demos = constant_velocity_demos(3);
    let ones = vec![vec![1.0; 6]; 3];
    for kappa in [0.01, 1.0, 100.0] {
        let (bat, inc) = learners(Structure::Full, kappa);
        for prior in [
            bat.learn(&demos, &ones).unwrap().prior,
            inc.learn(&demos, &ones).unwrap().prior,
        ] {
            for (i, tr) in prior.transitions().iter().enumerate() {
                let dt = prior.times()[i + 1] - prior.times()[i];
                let m0 = cv_mean(&[0, 1, 2, 3], 2, dt);
                let phi = m0.columns(1, 4).into_owned();
                // To within the incremental posterior's ridge toward 0 (1/α = 1e-10,
                // against a Λ of κ · 1e-2 in the directions the data leave open).
                assert!((&tr.phi - &phi).amax() < 1e-5, "step {i}: {}", tr.phi);
                assert!(tr.u.amax() < 1e-5);
            }
        }
    }
}

#[test]
fn without_effective_demos_the_prior_is_constant_velocity_with_its_noise() {
    // Weights of 1e-200 at every step but the first (min_weight 0: no fallback to uniform
    // weights): the posterior is the prior.
    let demos = random_demos(3, 1, 5, 41);
    let weights = vec![vec![1.0, 1e-200, 1e-200, 1e-200, 1e-200]; 3];
    let (bat, _) = learners(Structure::PerAxis, 2.0);
    let learned = bat.learn(&demos, &weights).unwrap().prior;
    for (i, tr) in learned.transitions().iter().enumerate().skip(1) {
        let m0 = cv_mean(&[0, 1], 1, 0.1);
        assert!((&tr.phi - m0.columns(1, 2)).amax() < 1e-12, "step {i}");
        assert!(tr.u.amax() < 1e-12);
        // Q = Q_cv · (1 + x̄ᵀΛ⁻¹x̄): at least Q_cv, and no more than (1 + 1/κ) Q_cv.
        let q_cv_vv = tr.q[(1, 1)];
        assert!(q_cv_vv > 0.0);
        let ratio = tr.q[(0, 0)] / q_cv_vv;
        assert!(
            (ratio - 0.01 / 3.0).abs() < 1e-9,
            "Δt²/3 between p and v: {ratio}"
        );
    }
}
