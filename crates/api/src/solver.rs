//! [`MapSolver`]: minimise the sum of all factors of a [`FactorGraph`].

use nalgebra::DMatrix;
use serde::Serialize;

use crate::error::Result;
use crate::factor::Factor;

/// The MAP problem: `N+1` states of dimension `D` and the factors over them.
pub struct FactorGraph {
    /// State dimension `D`.
    pub state_dim: usize,
    /// Number of states `N+1`.
    pub num_states: usize,
    /// The factors (prior and events).
    pub factors: Vec<Box<dyn Factor>>,
}

/// Why a solver stopped.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
#[non_exhaustive]
pub enum Termination {
    /// The relative decrease of the cost fell below the tolerance.
    RelativeDecrease,
    /// The step fell below the tolerance.
    SmallStep,
    /// The iteration limit was reached before any other criterion held.
    MaxIterations,
    /// No damping up to the solver's ceiling made a step lower the cost (or merit):
    /// stuck, not converged (a factor's Jacobian that does not match its residual, or
    /// a point where the model is useless).
    DampingLimit,
    /// The problem has no feasible point (constraints contradict each other).
    Infeasible,
    /// A factorisation or sub-solver failed numerically.
    NumericalFailure(String),
}

impl Termination {
    /// Whether this is a converged outcome.
    pub fn converged(&self) -> bool {
        matches!(self, Termination::RelativeDecrease | Termination::SmallStep)
    }
}

/// What a solve did: an outcome, not an error.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolveReport {
    /// The solver's name.
    pub solver: String,
    /// Number of iterations.
    pub iterations: usize,
    /// Total cost, before the first iteration and after each accepted one.
    pub cost: Vec<f64>,
    /// Largest constraint violation per iteration (empty for unconstrained solvers).
    pub constraint_violation: Vec<f64>,
    /// Wall-clock time of the solve (s).
    pub seconds: f64,
    /// Why it stopped.
    pub termination: Termination,
    /// Whether it converged.
    pub converged: bool,
}

impl SolveReport {
    /// The report of a solve by `solver` that ended with `termination`: its `converged`
    /// from [`Termination::converged`].
    pub fn new(
        solver: &str,
        termination: Termination,
        iterations: usize,
        cost: Vec<f64>,
        constraint_violation: Vec<f64>,
        seconds: f64,
    ) -> Self {
        SolveReport {
            solver: solver.into(),
            iterations,
            cost,
            constraint_violation,
            seconds,
            converged: termination.converged(),
            termination,
        }
    }
}

/// A solved trajectory and its report.
#[derive(Debug, Clone)]
pub struct Solution {
    /// `D × (N+1)` states, column `i` = state `i`.
    pub states: DMatrix<f64>,
    /// How the solve went.
    pub report: SolveReport,
}

/// A MAP solver: factor graph and initial guess in, a trajectory and report out. Not
/// converging is a [`Termination`] in the report; bad input is an `Err`.
pub trait MapSolver: Send + Sync {
    /// Solve from `initial` (`D × (N+1)`).
    fn solve(&self, graph: &FactorGraph, initial: &DMatrix<f64>) -> Result<Solution>;
}
