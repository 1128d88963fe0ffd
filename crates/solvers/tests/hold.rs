//! Equality events held by `gauss-newton` (`clamp_solvers::hold`): a prior tight about a
//! start 1 m from the task's pulls the soft start off by ~10 σ; shifting the targets by
//! the residuals and re-solving holds start and goal within 0.1 σ, the graph gets its
//! factors back unshifted, and `clarabel-sqp`, which holds equalities itself, never
//! triggers it. A prior far stiffer than the events (a process noise at the learners'
//! variance floor, here initial state and transitions) needs the penalty to grow: with it the hold reaches `clarabel-sqp`'s
//! solution, without it four rounds leave the start many σ off.

mod common;

use clamp_api::{FactorGraph, Scene};
use clamp_solvers::hold::{Held, HoldParams};
use common::*;
use nalgebra::DMatrix;

/// The σ-miss of every start and goal factor of `graph` at `x`.
fn misses(graph: &FactorGraph, x: &DMatrix<f64>) -> Vec<f64> {
    graph
        .factors
        .iter()
        .filter(|f| matches!(f.kind(), "start" | "goal"))
        .map(|f| {
            let mut r = vec![0.0; f.dim()];
            f.evaluate(x, &mut r, None);
            f.noise().whiten(&mut r);
            r.iter().map(|v| v * v).sum::<f64>().sqrt()
        })
        .collect()
}

fn problem() -> FactorGraph {
    stiff_problem(1.0, 1e-4)
}

/// Start and goal 1 m from a constant-velocity prior at rest with spectral density `qc`
/// and initial variance `initial`.
fn stiff_problem(qc: f64, initial: f64) -> FactorGraph {
    let prior = constant_velocity_from(3, 20, &[0.0; 3], &[0.0; 3], qc, initial);
    let events = vec![event("start:position=1;0;0"), event("goal:position=1;1;0")];
    graph(&prior, Scene::empty(), 0.0, &events)
}

#[test]
fn a_soft_start_far_from_a_tight_prior_is_held_within_a_tenth_of_sigma() {
    let mut g = problem();
    let gn = solver("gauss-newton");
    let x0 = DMatrix::zeros(6, 21);
    let soft = gn.solve(&g, &x0).unwrap();
    let before = misses(&g, &soft.states);
    assert!(before[0] > 3.0, "the prior pulls the start off: {before:?}");
    let mut held = Held::new(&mut g);
    let params = HoldParams::default();
    let sol = held
        .enforce(&g, soft.clone(), gn.as_ref(), &params)
        .unwrap();
    assert!(held.rounds >= 1 && held.rounds <= params.rounds);
    held.release(&mut g);
    let after = misses(&g, &sol.states);
    assert!(after.iter().all(|m| *m <= 0.1), "{after:?}");
    // The report covers every solve; the graph is the original one again.
    assert!(sol.report.iterations > soft.report.iterations);
    let fresh = problem();
    assert_eq!(g.factors.len(), fresh.factors.len());
    assert_eq!(misses(&g, &sol.states), misses(&fresh, &sol.states));
    for (a, b) in g.factors.iter().zip(&fresh.factors) {
        assert_eq!(a.kind(), b.kind());
    }
}

#[test]
fn a_start_within_its_trigger_or_a_solver_that_holds_it_is_left_alone() {
    let mut g = problem();
    let sqp = solver("clarabel-sqp");
    let x0 = DMatrix::zeros(6, 21);
    let exact = sqp.solve(&g, &x0).unwrap();
    let mut held = Held::new(&mut g);
    let sol = held
        .enforce(&g, exact.clone(), sqp.as_ref(), &HoldParams::default())
        .unwrap();
    assert_eq!(held.rounds, 0);
    assert_eq!(sol.states, exact.states);
    held.release(&mut g);
    // Off: rounds 0 changes nothing either.
    let gn = solver("gauss-newton");
    let soft = gn.solve(&g, &x0).unwrap();
    let mut held = Held::new(&mut g);
    let off = HoldParams {
        rounds: 0,
        ..HoldParams::default()
    };
    let sol = held.enforce(&g, soft.clone(), gn.as_ref(), &off).unwrap();
    held.release(&mut g);
    assert_eq!(sol.states, soft.states);
}

#[test]
fn a_prior_far_stiffer_than_the_events_is_held_by_a_growing_penalty() {
    let x0 = DMatrix::zeros(6, 21);
    let gn = solver("gauss-newton");
    let held_with = |params: &HoldParams| {
        let mut g = stiff_problem(1e-7, 1e-10);
        let soft = gn.solve(&g, &x0).unwrap();
        let mut held = Held::new(&mut g);
        let sol = held.enforce(&g, soft, gn.as_ref(), params).unwrap();
        let penalty = held.penalty();
        held.release(&mut g);
        (misses(&g, &sol.states), sol.states, penalty)
    };
    // The fixed penalty (never grown) contracts by ρ / (ρ + μ) ≈ 1 each round.
    let fixed = HoldParams {
        slow: f64::INFINITY,
        ..HoldParams::default()
    };
    let (stuck, _, penalty) = held_with(&fixed);
    assert_eq!(penalty, 1.0);
    assert!(stuck[0] > 3.0, "{stuck:?}");
    let params = HoldParams::default();
    let (after, states, penalty) = held_with(&params);
    assert!(after.iter().all(|m| *m <= params.tolerance), "{after:?}");
    assert!(penalty > 1.0 && penalty <= params.max_penalty, "{penalty}");
    // The trajectory with start and goal held exactly (a dense KKT solve).
    let exact = dense_constrained_minimiser(&stiff_problem(1e-7, 1e-10));
    let gap = (&states - &exact).abs().max();
    assert!(gap < 1e-3, "{gap}");
}
