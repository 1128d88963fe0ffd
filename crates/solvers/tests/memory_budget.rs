//! The memory budget (issue 14): a problem of too many states, a collision hinge with
//! too many checks between states, and any graph a solver is handed are refused before
//! allocating, naming what was asked for. The budget is process-wide, so every test of
//! this file sets the same small one (16 MiB).

mod common;

use std::sync::Arc;

use clamp_api::{budget, FactorGraph, InputKind, PointBody, Scene};
use clamp_solvers::problem::assemble;
use clamp_solvers::problem::initial::conditional_mean;
use common::*;

const LIMIT: u64 = 16 << 20;

fn refused(e: clamp_api::Error) -> String {
    assert_eq!(e.input_kind(), Some(InputKind::InvalidSize), "{e}");
    let s = e.to_string();
    assert!(s.contains("--memory-gb"), "{s}");
    s
}

/// `checks_between=1000000` took 13.5 GB.
#[test]
fn a_collision_hinge_with_a_million_checks_between_states_is_refused() {
    budget::set_limit_bytes(LIMIT);
    let prior = constant_velocity(3, 20, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
    let events = vec![event("collision-hinge:checks_between=1000000")];
    let e = assemble(
        &prior,
        Arc::new(Scene::empty()),
        Arc::new(PointBody::new(3, 0.0)),
        &events,
    )
    .err()
    .unwrap();
    let s = refused(e);
    assert!(s.starts_with("--event: field `checks_between`"), "{s}");
    assert!(s.contains("checks_between = 1000000"), "{s}");
    let fine = vec![event("collision-hinge:checks_between=10")];
    assert!(assemble(
        &prior,
        Arc::new(Scene::empty()),
        Arc::new(PointBody::new(3, 0.0)),
        &fine
    )
    .is_ok());
}

/// `--steps 1000000` then `reproduce`: the problem's size is counted before the
/// prior's factors are made.
#[test]
fn a_problem_of_too_many_states_is_refused_naming_the_prior() {
    budget::set_limit_bytes(LIMIT);
    let prior = constant_velocity(3, 5000, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
    let e = assemble(
        &prior,
        Arc::new(Scene::empty()),
        Arc::new(PointBody::new(3, 0.0)),
        &[],
    )
    .err()
    .unwrap();
    let s = refused(e);
    assert!(s.starts_with("prior: field `transitions`"), "{s}");
    assert!(s.contains("5001 states"), "{s}");
}

/// A graph made elsewhere is checked when a solver (here the initial guess) sets up
/// its normal equations.
#[test]
fn a_graph_above_the_budget_is_refused_by_the_solvers() {
    budget::set_limit_bytes(LIMIT);
    let graph = FactorGraph {
        state_dim: 6,
        num_states: 100_000,
        factors: vec![],
    };
    let s = refused(conditional_mean(&graph).err().unwrap());
    assert!(
        s.starts_with("MAP problem") && s.contains("100000 states"),
        "{s}"
    );
}

/// The SQP holds collision checks as constraints, which cost far more memory
/// (Clarabel's KKT system): a graph that Gauss-Newton may solve can be refused by it.
#[test]
fn the_sqp_counts_its_constraints() {
    budget::set_limit_bytes(LIMIT);
    let prior = constant_velocity(3, 20, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
    let events = vec![
        event("start:position=0;0;0"),
        event("goal:position=1;0;0"),
        event("collision-hinge:checks_between=2000"),
    ];
    let graph = assemble(
        &prior,
        Arc::new(Scene::empty()),
        Arc::new(PointBody::new(3, 0.0)),
        &events,
    )
    .unwrap();
    let x0 = conditional_mean(&graph).unwrap();
    let s = refused(solver("clarabel-sqp").solve(&graph, &x0).err().unwrap());
    assert!(s.starts_with("MAP problem"), "{s}");
}
