//! The `gauss-newton` solver: Levenberg-Marquardt on the sparse normal equations, with
//! the symbolic Cholesky analysis done once per problem ([`NormalEquations`]), Nielsen's
//! damping update on the gain ratio `ρ`, and an extension of a step along its direction
//! when the cost falls much faster than the model predicted (`ρ > 1.5`: the hinges'
//! curvature, which Gauss-Newton leaves out, makes the true cost flatter).

use std::time::Instant;

use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{FactorGraph, MapSolver, Result, Solution, SolveReport, Termination};
use nalgebra::DMatrix;

use crate::acceleration::GeodesicAcceleration;
use crate::check::check_initial;
use crate::linearize::Linearization;
use crate::normal::NormalEquations;

/// Parameters of [`GaussNewton`].
#[derive(Debug, Clone, PartialEq)]
pub struct GaussNewtonParams {
    /// Iteration limit, counting rejected trial steps (default 100).
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the cost, or the Gauss-Newton model predicted it
    /// to lower the cost, by less than this fraction (default 1e-5).
    pub relative_tolerance: f64,
    /// Stop when `‖Δ‖ ≤ tol · (‖x‖ + tol)` (default 1e-10).
    pub step_tolerance: f64,
    /// Initial Marquardt damping `λ`, relative to the Hessian's diagonal (default 1e-8).
    pub initial_damping: f64,
    /// Factor `ν` by which `λ` grows after a rejected step; it doubles with every further
    /// rejection in a row. After an accepted step with gain ratio `ρ`, `λ` is scaled by
    /// `max(1/3, 1 − (2ρ − 1)³)` (Nielsen's rule) and `ν` reset (default 10).
    pub damping_factor: f64,
    /// When to bend each step by its geodesic acceleration (one more residual
    /// evaluation of the nonlinear factors per iteration; default
    /// [`Acceleration::Auto`]).
    pub acceleration: Acceleration,
}

/// When [`GaussNewton`] bends its steps by their geodesic acceleration
/// (Transtrum & Sethna's second-order correction, `crate::acceleration`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Acceleration {
    /// When the graph has a nonlinear factor that is not a hinge: residuals that curve
    /// smoothly (an arm's forward kinematics). A hinge on the task-space point curves
    /// only at obstacle edges, where its rows switch on and off; there the bend costs
    /// iterations (measured: 13 instead of 11 at N = 100) as well as the evaluation.
    Auto,
    /// Always.
    On,
    /// Never: plain Levenberg-Marquardt steps.
    Off,
}

impl Acceleration {
    /// Whether to bend the steps of `graph`.
    pub fn applies_to(self, graph: &FactorGraph) -> bool {
        match self {
            Acceleration::On => true,
            Acceleration::Off => false,
            Acceleration::Auto => graph
                .factors
                .iter()
                .any(|f| !f.is_linear() && !f.zero_rows_are_inactive()),
        }
    }
}

impl Default for GaussNewtonParams {
    fn default() -> Self {
        GaussNewtonParams {
            max_iterations: 100,
            relative_tolerance: 1e-5,
            step_tolerance: 1e-10,
            initial_damping: 1e-8,
            damping_factor: 10.0,
            acceleration: Acceleration::Auto,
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
        "stop when a step lowers the cost (actual or predicted) by less than this fraction",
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
        ParamDefault::Float(1e-8),
        "initial Levenberg-Marquardt damping, relative to the Hessian diagonal (>= 0)",
    ),
    ParamSpec::new(
        "damping_factor",
        ParamType::Float,
        ParamDefault::Float(10.0),
        "damping grows by this after a rejected step, doubling while rejections continue (> 1)",
    ),
    ParamSpec::new(
        "acceleration",
        ParamType::Choice(&["auto", "on", "off"]),
        ParamDefault::Str("auto"),
        "bend each step by its geodesic acceleration: auto = when a nonlinear factor other than a hinge is present",
    ),
];

/// Levenberg-Marquardt Gauss-Newton with faer's sparse Cholesky.
#[derive(Debug, Clone, Default)]
pub struct GaussNewton {
    /// Its parameters.
    pub params: GaussNewtonParams,
}

fn build(p: &Params) -> Result<Box<dyn MapSolver>> {
    let damping_factor = crate::check::damping_factor(p)?;
    Ok(Box::new(GaussNewton {
        params: GaussNewtonParams {
            max_iterations: p.usize("max_iterations")?,
            relative_tolerance: p.non_negative("relative_tolerance")?,
            step_tolerance: p.non_negative("step_tolerance")?,
            initial_damping: p.non_negative("initial_damping")?,
            damping_factor,
            acceleration: match p.str("acceleration")? {
                "on" => Acceleration::On,
                "off" => Acceleration::Off,
                _ => Acceleration::Auto,
            },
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
/// Gain ratio above which an accepted step is extended along its direction.
const EXTRAPOLATE: f64 = 1.5;
/// Longest extension of a step, as a multiple of it.
const MAX_EXTRAPOLATION: f64 = 8.0;
/// Shortest and longest backtrack along a rejected step, as a fraction of it.
const MIN_BACKTRACK: f64 = 0.1;
const MAX_BACKTRACK: f64 = 0.5;
/// Sufficient decrease (Armijo) of a backtracked step, as a fraction of its slope.
const ARMIJO: f64 = 1e-4;
/// Factor on `λ` after a backtracked step (the full step was too long: damp a little
/// more, far less than after a rejection). Measured on the whole-arm bench: 1 → 51
/// iterations, 2 → 39, 4 → 67.
const BACKTRACK_DAMPING: f64 = 2.0;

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
        // The linearisation at the iterate and at the trial point: a trial is evaluated
        // with its Jacobians, so an accepted one needs no second evaluation.
        let mut lin = Linearization::new(graph);
        let mut accel = p
            .acceleration
            .applies_to(graph)
            .then(|| GeodesicAcceleration::new(graph));
        let mut ext = initial.clone();
        let mut x = initial.clone();
        let mut trial = initial.clone();
        let mut step = vec![0.0; ne.size()];
        let mut cost = lin.evaluate(graph, &x, None, true);
        // Copies hold the affine factors' constant Jacobians already.
        let mut lin_trial = lin.clone();
        let mut lin_ext = lin.clone();
        let mut costs = vec![cost];
        let mut lambda = p.initial_damping;
        // Nielsen's growth factor of the damping after a rejected step.
        let mut nu = p.damping_factor;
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
                    lambda = (lambda * nu).max(MIN_RETRY_DAMPING);
                    nu *= 2.0;
                    if lambda > MAX_DAMPING {
                        break 'outer Termination::NumericalFailure(
                            "the normal equations are not positive definite".into(),
                        );
                    }
                }
                ne.solve_step(&mut step);
                if !norm(&step).is_finite() {
                    break 'outer Termination::NumericalFailure("the step is not finite".into());
                }
                // The gain ratio compares with the model's decrease along the plain step
                // (as Transtrum & Sethna do): the bent one is not the model's minimiser.
                let predicted = ne.predicted_decrease(&step, lambda, DIAGONAL_FLOOR);
                if let Some(a) = accel.as_mut() {
                    a.bend(graph, &mut ne, &lin, &x, &mut step);
                }
                let step_norm = norm(&step);
                for ((t, xi), s) in trial.iter_mut().zip(x.iter()).zip(&step) {
                    *t = xi + s;
                }
                let small = step_norm <= p.step_tolerance * (norm(x.as_slice()) + p.step_tolerance);
                let trial_cost = lin_trial.evaluate(graph, &trial, None, true);
                let rho = (cost - trial_cost) / predicted;
                // The cost taken, the model's decrease for the step taken, its gain ratio,
                // and whether it was backtracked, when a point is accepted.
                let mut accepted = None;
                if trial_cost.is_finite() && trial_cost <= cost {
                    let mut trial_cost = trial_cost;
                    if rho > EXTRAPOLATE {
                        // The true cost is flatter than the model along Δ (the hinges'
                        // curvature, which Gauss-Newton leaves out): go to the minimum of
                        // the parabola through cost(0), its slope gᵀΔ and cost(Δ).
                        let slope = ne.directional_derivative(&step);
                        let curv = trial_cost - cost - slope;
                        if curv > 0.0 {
                            let alpha = (-slope / (2.0 * curv)).min(MAX_EXTRAPOLATION);
                            if alpha > 1.0 {
                                for ((t, xi), s) in ext.iter_mut().zip(x.iter()).zip(&step) {
                                    *t = xi + alpha * s;
                                }
                                let c = lin_ext.evaluate(graph, &ext, None, true);
                                if c < trial_cost {
                                    trial_cost = c;
                                    std::mem::swap(&mut trial, &mut ext);
                                    std::mem::swap(&mut lin_trial, &mut lin_ext);
                                }
                            }
                        }
                    }
                    accepted = Some((trial_cost, predicted, rho, false));
                } else if !small
                    && iterations < p.max_iterations
                    && ne.directional_derivative(&step) < 0.0
                {
                    // Backtrack along the rejected direction before damping more: the
                    // step is usually right but too long (it ran into an obstacle the
                    // model did not see), and raising λ costs a factorisation and
                    // shrinks the step by far more than needed.
                    iterations += 1;
                    let slope = ne.directional_derivative(&step);
                    // ΔᵀJᵀJΔ, from the model's decrease −gᵀΔ − ½ ΔᵀJᵀJΔ.
                    let quad = 2.0 * (-slope - ne.model_decrease(&step));
                    let curv = trial_cost - cost - slope;
                    let alpha = if trial_cost.is_finite() && curv > 0.0 {
                        (-slope / (2.0 * curv)).clamp(MIN_BACKTRACK, MAX_BACKTRACK)
                    } else {
                        MIN_BACKTRACK
                    };
                    for ((t, xi), s) in ext.iter_mut().zip(x.iter()).zip(&step) {
                        *t = xi + alpha * s;
                    }
                    let c = lin_ext.evaluate(graph, &ext, None, true);
                    if c.is_finite() && c <= cost + ARMIJO * alpha * slope {
                        // The model's decrease along αΔ.
                        let pa = -alpha * slope - 0.5 * alpha * alpha * quad;
                        std::mem::swap(&mut trial, &mut ext);
                        std::mem::swap(&mut lin_trial, &mut lin_ext);
                        accepted = Some((c, pa, (cost - c) / pa, true));
                        lambda *= BACKTRACK_DAMPING;
                    }
                }
                if let Some((trial_cost, predicted, rho, backtracked)) = accepted {
                    std::mem::swap(&mut x, &mut trial);
                    std::mem::swap(&mut lin, &mut lin_trial);
                    let decrease = (cost - trial_cost) / cost.max(f64::MIN_POSITIVE);
                    cost = trial_cost;
                    costs.push(cost);
                    // Nielsen's update: shrink by up to 3 on a step the model predicted
                    // well, keep it on a poor one (a backtracked step keeps it).
                    if !backtracked {
                        let r = if rho.is_finite() {
                            rho.clamp(0.0, 1.0)
                        } else {
                            0.0
                        };
                        lambda *= (1.0 - (2.0 * r - 1.0).powi(3)).max(1.0 / 3.0);
                    }
                    nu = p.damping_factor;
                    // The model's decrease too: near the minimum with ρ > 1 (the hinges'
                    // curvature left out) the actual decrease lags a converged model.
                    // A backtracked step says nothing about convergence.
                    let modelled = predicted / cost.max(f64::MIN_POSITIVE);
                    if !backtracked
                        && (decrease < p.relative_tolerance || modelled < p.relative_tolerance)
                    {
                        break 'outer Termination::RelativeDecrease;
                    }
                    if small {
                        break 'outer Termination::SmallStep;
                    }
                    continue 'outer;
                }
                if small {
                    break 'outer Termination::SmallStep;
                }
                lambda = (lambda * nu).max(MIN_RETRY_DAMPING);
                nu *= 2.0;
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
