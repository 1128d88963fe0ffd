//! The linear case (prior + start + goal + via-point): the initial guess and both solvers
//! equal the dense closed-form conditional mean, N = 50, D = 6.

mod common;

use clamp_api::{FactorGraph, Scene};
use clamp_solvers::problem::initial::conditional_mean;
use common::*;
use nalgebra::DMatrix;

fn linear_graph() -> FactorGraph {
    let prior = constant_velocity(3, 50, &[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], 1.0);
    let events = vec![
        event("start:position=0.1;0;0,sigma=0.01"),
        event("goal:position=1;0.5;0.2,sigma=0.01"),
        event("via-point:t=0.37,position=0.4;0.3;0,sigma=0.02"),
    ];
    graph(&prior, Scene::empty(), 0.0, &events)
}

fn assert_close(a: &DMatrix<f64>, b: &DMatrix<f64>, tol: f64, what: &str) {
    let err = (a - b).amax();
    assert!(err <= tol, "{what}: max |Δ| = {err:e}");
}

#[test]
fn initial_guess_is_the_conditional_mean() {
    let g = linear_graph();
    let reference = dense_minimiser(&g);
    assert_close(
        &conditional_mean(&g).unwrap(),
        &reference,
        1e-8,
        "initial guess",
    );
}

#[test]
fn gauss_newton_from_zero_reaches_the_conditional_mean() {
    let g = linear_graph();
    let reference = dense_minimiser(&g);
    let zero = DMatrix::zeros(g.state_dim, g.num_states);
    let s = solver("gauss-newton").solve(&g, &zero).unwrap();
    assert!(s.report.converged, "{:?}", s.report);
    assert_close(&s.states, &reference, 1e-8, "gauss-newton");
    assert!(s.report.cost.windows(2).all(|w| w[1] <= w[0]));
}

#[test]
fn gauss_newton_damped_by_the_prior_variances_reaches_the_conditional_mean() {
    let g = linear_graph();
    let reference = dense_minimiser(&g);
    let zero = DMatrix::zeros(g.state_dim, g.num_states);
    for word in [
        "gauss-newton:damping=variance",
        "gauss-newton:damping=variance,hinge_retry=true",
    ] {
        let s = solver(word).solve(&g, &zero).unwrap();
        assert!(s.report.converged, "{word}: {:?}", s.report);
        assert_close(&s.states, &reference, 1e-8, word);
        assert!(s.report.cost.windows(2).all(|w| w[1] <= w[0]), "{word}");
    }
}

#[test]
fn sqp_with_soft_endpoints_reaches_the_conditional_mean() {
    let g = linear_graph();
    let reference = dense_minimiser(&g);
    // From a perturbed point, so the trust region and merit function have work to do.
    let mut start = conditional_mean(&g).unwrap();
    start
        .iter_mut()
        .enumerate()
        .for_each(|(k, v)| *v += 0.05 * ((k % 7) as f64 - 3.0));
    let s = solver("clarabel-sqp:endpoints=soft")
        .solve(&g, &start)
        .unwrap();
    assert!(s.report.converged, "{:?}", s.report);
    assert_close(&s.states, &reference, 1e-8, "clarabel-sqp");
}

#[test]
fn sqp_with_hard_endpoints_meets_start_and_goal_exactly() {
    let g = linear_graph();
    let start = conditional_mean(&g).unwrap();
    let s = solver("clarabel-sqp").solve(&g, &start).unwrap();
    assert!(s.report.converged, "{:?}", s.report);
    let last = g.num_states - 1;
    let want = [(0, [0.1, 0.0, 0.0]), (last, [1.0, 0.5, 0.2])];
    for (i, p) in want {
        for (k, pk) in p.iter().enumerate() {
            assert!(
                (s.states[(k, i)] - pk).abs() < 1e-7,
                "state {i}: {}",
                s.states.column(i)
            );
        }
    }
    assert!(*s.report.constraint_violation.last().unwrap() < 1e-7);
}
