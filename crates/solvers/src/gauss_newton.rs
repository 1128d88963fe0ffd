//! The `gauss-newton` solver: Levenberg-Marquardt on the sparse normal equations, with
//! the symbolic Cholesky analysis done once per problem ([`NormalEquations`]).

use std::time::Instant;

use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{FactorGraph, MapSolver, Result, Solution, SolveReport, Termination};
use nalgebra::DMatrix;

use crate::check::check_initial;
use crate::linearize::Linearization;
use crate::normal::NormalEquations;

/// Parameters of [`GaussNewton`].
#[derive(Debug, Clone, PartialEq)]
pub struct GaussNewtonParams {
    /// Iteration limit, counting rejected trial steps (default 100).
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the cost by less than this fraction (default 1e-5).
    pub relative_tolerance: f64,
    /// Stop when `‖Δ‖ ≤ tol · (‖x‖ + tol)` (default 1e-10).
    pub step_tolerance: f64,
    /// Initial Marquardt damping `λ`, relative to the Hessian's diagonal (default 1e-6).
    pub initial_damping: f64,
    /// Factor by which `λ` shrinks after an accepted and grows after a rejected step
    /// (default 10).
    pub damping_factor: f64,
}

impl Default for GaussNewtonParams {
    fn default() -> Self {
        GaussNewtonParams {
            max_iterations: 100,
            relative_tolerance: 1e-5,
            step_tolerance: 1e-10,
            initial_damping: 1e-6,
            damping_factor: 10.0,
        }
    }
}

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "max_iterations",
        ParamType::Int,
        ParamDefault::Int(100),
        "iteration limit, counting rejected trial steps",
    ),
    ParamSpec::new(
        "relative_tolerance",
        ParamType::Float,
        ParamDefault::Float(1e-5),
        "stop when a step lowers the cost by less than this fraction",
    ),
    ParamSpec::new(
        "step_tolerance",
        ParamType::Float,
        ParamDefault::Float(1e-10),
        "stop when |step| <= tol (|x| + tol)",
    ),
    ParamSpec::new(
        "initial_damping",
        ParamType::Float,
        ParamDefault::Float(1e-6),
        "initial Levenberg-Marquardt damping, relative to the Hessian diagonal (>= 0)",
    ),
    ParamSpec::new(
        "damping_factor",
        ParamType::Float,
        ParamDefault::Float(10.0),
        "damping shrinks by this after an accepted step and grows after a rejected one (> 1)",
    ),
];

/// Levenberg-Marquardt Gauss-Newton with faer's sparse Cholesky.
#[derive(Debug, Clone, Default)]
pub struct GaussNewton {
    /// Its parameters.
    pub params: GaussNewtonParams,
}

fn build(p: &Params) -> Result<Box<dyn MapSolver>> {
    let damping_factor = p.positive("damping_factor")?;
    if damping_factor <= 1.0 {
        return Err(p.invalid(
            "damping_factor",
            format!("found {damping_factor}, expected > 1"),
        ));
    }
    Ok(Box::new(GaussNewton {
        params: GaussNewtonParams {
            max_iterations: p.usize("max_iterations")?,
            relative_tolerance: p.non_negative("relative_tolerance")?,
            step_tolerance: p.non_negative("step_tolerance")?,
            initial_damping: p.non_negative("initial_damping")?,
            damping_factor,
        },
    }))
}

inventory::submit! {
    Plugin::new(
        "gauss-newton",
        "Levenberg-Marquardt Gauss-Newton on the sparse normal equations (faer Cholesky)",
        PARAMS,
        Builder::Solver(build),
    )
}

/// Largest damping tried before giving up on a step.
const MAX_DAMPING: f64 = 1e16;
/// Damping used when a factorisation fails at zero damping.
const MIN_RETRY_DAMPING: f64 = 1e-9;
/// Floor of the diagonal in the Marquardt damping (a state no factor reads still moves
/// nowhere, but stays positive definite).
const DIAGONAL_FLOOR: f64 = 1e-12;

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

impl MapSolver for GaussNewton {
    fn solve(&self, graph: &FactorGraph, initial: &DMatrix<f64>) -> Result<Solution> {
        check_initial(graph, initial)?;
        let start = Instant::now();
        let p = &self.params;
        let mask = vec![true; graph.factors.len()];
        let mut ne = NormalEquations::new(graph, mask)?;
        let mut lin = Linearization::new(graph);
        let mut x = initial.clone();
        let mut trial = initial.clone();
        let mut step = vec![0.0; ne.size()];
        let mut cost = lin.evaluate(graph, &x, None, true);
        let mut costs = vec![cost];
        let mut lambda = p.initial_damping;
        let mut iterations = 0;
        let termination = 'outer: loop {
            if !cost.is_finite() {
                break Termination::NumericalFailure("the cost is not finite".into());
            }
            ne.assemble(graph, &lin);
            loop {
                if iterations >= p.max_iterations {
                    break 'outer Termination::MaxIterations;
                }
                iterations += 1;
                while !ne.factor(lambda, DIAGONAL_FLOOR) {
                    lambda = (lambda * p.damping_factor).max(MIN_RETRY_DAMPING);
                    if lambda > MAX_DAMPING {
                        break 'outer Termination::NumericalFailure(
                            "the normal equations are not positive definite".into(),
                        );
                    }
                }
                ne.solve_step(&mut step);
                let step_norm = norm(&step);
                if !step_norm.is_finite() {
                    break 'outer Termination::NumericalFailure("the step is not finite".into());
                }
                for ((t, xi), s) in trial.iter_mut().zip(x.iter()).zip(&step) {
                    *t = xi + s;
                }
                let small = step_norm <= p.step_tolerance * (norm(x.as_slice()) + p.step_tolerance);
                let trial_cost = lin.evaluate(graph, &trial, None, false);
                if trial_cost.is_finite() && trial_cost <= cost {
                    std::mem::swap(&mut x, &mut trial);
                    let decrease = (cost - trial_cost) / cost.max(f64::MIN_POSITIVE);
                    cost = trial_cost;
                    costs.push(cost);
                    lambda /= p.damping_factor;
                    if decrease < p.relative_tolerance {
                        break 'outer Termination::RelativeDecrease;
                    }
                    if small {
                        break 'outer Termination::SmallStep;
                    }
                    lin.evaluate(graph, &x, None, true);
                    continue 'outer;
                }
                if small {
                    break 'outer Termination::SmallStep;
                }
                lambda = (lambda * p.damping_factor).max(MIN_RETRY_DAMPING);
                if lambda > MAX_DAMPING {
                    break 'outer Termination::SmallStep;
                }
            }
        };
        let converged = termination.converged();
        Ok(Solution {
            states: x,
            report: SolveReport {
                solver: "gauss-newton".into(),
                iterations,
                cost: costs,
                constraint_violation: Vec::new(),
                seconds: start.elapsed().as_secs_f64(),
                termination,
                converged,
            },
        })
    }
}
