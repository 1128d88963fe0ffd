//! The `gauss-newton` solver: Levenberg-Marquardt on the sparse normal equations
//! ([`crate::linear::NormalEquations`], the symbolic analysis done once per problem),
//! in the shape of GTSAM's `LevenbergMarquardtOptimizer`: each iteration linearises at
//! the iterate and tries dampings until a point is accepted (`state`, which owns the
//! iterate and Nielsen's damping, `damping.rs`). What refines a step has a file of
//! its own: `backtrack` (a rejected step tried shorter), `extend` (an accepted one
//! tried longer when the cost fell much faster than the model said), `acceleration`
//! (geodesic acceleration), `one_sided` (the hinge rows a rejected step ran into,
//! modelled one-sided), and the variance damping metric in `state`.

use std::time::Instant;

use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{FactorGraph, FactorStructure, MapSolver, Result, Solution, SolveReport};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::check::{check_initial, non_negative, parameter_error, FieldProblem};

mod acceleration;
mod backtrack;
mod extend;
mod one_sided;
mod state;

use state::Solve;

/// Parameters of [`GaussNewton`]: the same names as the plugin's (`gauss-newton:key=value`,
/// `clamp plugins`); the defaults are [`GaussNewtonParams::default`], which the
/// registry's table is tested against. In TOML or JSON, unknown fields are refused and
/// missing ones take their default; [`GaussNewtonParams::validate`] checks the ranges
/// (every solve does).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GaussNewtonParams {
    /// Iteration limit, counting rejected trial steps. Default `300`.
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the cost, and the Gauss-Newton model predicted it
    /// to lower the cost, by less than this fraction (finite, `≥ 0`).
    pub relative_tolerance: f64,
    /// Stop when `‖Δ‖ ≤ tol · (‖x‖ + tol)` (finite, `≥ 0`).
    pub step_tolerance: f64,
    /// Initial damping `λ`, relative to the damping metric (finite, `≥ 0`).
    pub initial_damping: f64,
    /// Factor `ν` by which `λ` grows after a rejected step (finite, `> 1`); it doubles
    /// with every further rejection in a row. After an accepted step with gain ratio
    /// `ρ`, `λ` is scaled by `max(1/3, 1 − (2ρ − 1)³)` (Nielsen's rule) and `ν` reset.
    pub damping_factor: f64,
    /// When to bend each step by its geodesic acceleration (one more residual
    /// evaluation of the nonlinear factors per iteration).
    pub acceleration: Acceleration,
    /// The metric `D` of the damping `λ D`.
    pub damping: Damping,
    /// After a rejected step, model the hinge rows it ran into one-sided
    /// ([`clamp_api::FactorStructure::hinge_arguments`]) and solve again at the same
    /// damping before backtracking or damping more.
    pub hinge_retry: bool,
}

/// The metric `D` of the Levenberg-Marquardt damping `λ D` of [`GaussNewton`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Damping {
    /// `D_i = 1 / (K σ_i²)`, `σ_i²` the marginal variance of unknown `i` under the
    /// affine factors alone (the prior and the quadratic events), `K` the number of
    /// states: `λ ΔᵀDΔ` is `λ` times the mean squared step in prior standard
    /// deviations, the same for a trajectory however finely it is discretised. Falls
    /// back to [`Damping::Marquardt`] when those factors' normal equations are not
    /// block tridiagonal or not positive definite. Costs a factorisation and the
    /// inverse's diagonal blocks per solve. Alone it lets long steps swing the path
    /// through obstacles none of whose rows were on; with
    /// [`GaussNewtonParams::hinge_retry`] the iteration counts are nearly flat in `N`
    /// (the crate README's growth table).
    Variance,
    /// Marquardt's `D = diag(JᵀJ)` (the default). The prior's diagonal grows like
    /// `N³` (its precision between neighbouring states), so a given `λ` damps the
    /// smooth deformations of the path ever more as `N` grows (more iterations at
    /// large `N`: the crate README's growth table).
    Marquardt,
}

/// When [`GaussNewton`] bends its steps by their geodesic acceleration
/// (Transtrum & Sethna's second-order correction, `acceleration`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Acceleration {
    /// When the graph has a nonlinear factor that is not a hinge: residuals that curve
    /// smoothly (an arm's forward kinematics). A hinge on the task-space point curves
    /// only at obstacle edges, where its rows switch on and off; there the bend costs
    /// iterations as well as the evaluation (the crate README).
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
            Acceleration::Auto => has_curved_factors(graph),
        }
    }
}

/// Whether `graph` has a smooth nonlinear factor that is not a hinge (forward
/// kinematics, a custom nonlinear event): what `acceleration = auto` bends for and the
/// damping-limited shrink stays away from.
pub(crate) fn has_curved_factors(graph: &FactorGraph) -> bool {
    graph
        .factors
        .iter()
        .any(|f| matches!(f.structure(), FactorStructure::Smooth(_)))
}

impl GaussNewtonParams {
    /// Refuse values outside the documented ranges, naming the field: tolerances and
    /// the initial damping finite and `≥ 0`, the damping factor finite and `> 1`.
    pub fn validate(&self) -> Result<()> {
        validate_fields(self).map_err(|p| parameter_error("gauss-newton", p))
    }
}

/// The first field of `p` out of its range, and what was expected.
fn validate_fields(p: &GaussNewtonParams) -> std::result::Result<(), FieldProblem> {
    non_negative(&[
        ("relative_tolerance", p.relative_tolerance),
        ("step_tolerance", p.step_tolerance),
        ("initial_damping", p.initial_damping),
    ])?;
    crate::damping::check_factor(p.damping_factor)
}

impl Default for GaussNewtonParams {
    fn default() -> Self {
        GaussNewtonParams {
            max_iterations: 300,
            relative_tolerance: 1e-5,
            step_tolerance: 1e-10,
            initial_damping: 1e-8,
            damping_factor: 10.0,
            acceleration: Acceleration::Auto,
            damping: Damping::Marquardt,
            hinge_retry: false,
        }
    }
}

/// The plugin's parameter table (tested against [`GaussNewtonParams::default`]).
pub const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "max_iterations",
        ParamType::Int,
        ParamDefault::Int(300),
        "iteration limit, counting rejected trial steps",
    ),
    ParamSpec::new(
        "relative_tolerance",
        ParamType::Float,
        ParamDefault::Float(1e-5),
        "stop when a step lowers the cost (actual and predicted) by less than this fraction",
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
        "initial Levenberg-Marquardt damping, relative to the damping metric (>= 0)",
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
    ParamSpec::new(
        "damping",
        ParamType::Choice(&["variance", "marquardt"]),
        ParamDefault::Str("marquardt"),
        "metric of the damping: marquardt = diag(JtJ); variance = the prior's marginal variances (the same for any N)",
    ),
    ParamSpec::new(
        "hinge_retry",
        ParamType::Bool,
        ParamDefault::Bool(false),
        "after a rejected step, model the hinge rows it ran into one-sided and solve again at the same damping",
    ),
];

/// Levenberg-Marquardt Gauss-Newton with faer's sparse Cholesky.
#[derive(Debug, Clone, Default)]
pub struct GaussNewton {
    /// Its parameters.
    pub params: GaussNewtonParams,
}

fn build(p: &Params) -> Result<Box<dyn MapSolver>> {
    let params = GaussNewtonParams {
        max_iterations: p.usize("max_iterations")?,
        relative_tolerance: p.f64("relative_tolerance")?,
        step_tolerance: p.f64("step_tolerance")?,
        initial_damping: p.f64("initial_damping")?,
        damping_factor: p.f64("damping_factor")?,
        acceleration: p.choice("acceleration")?,
        damping: p.choice("damping")?,
        hinge_retry: p.bool("hinge_retry")?,
    };
    validate_fields(&params).map_err(|(field, msg)| p.invalid(field, msg))?;
    Ok(Box::new(GaussNewton { params }))
}

inventory::submit! {
    Plugin::new(
        "gauss-newton",
        "Levenberg-Marquardt Gauss-Newton on the sparse normal equations (faer Cholesky)",
        PARAMS,
        Builder::Solver(build),
    )
}

impl MapSolver for GaussNewton {
    fn solve(&self, graph: &FactorGraph, initial: &DMatrix<f64>) -> Result<Solution> {
        self.params.validate()?;
        check_initial(graph, initial)?;
        let start = Instant::now();
        let mut solve = Solve::new(graph, &self.params, initial)?;
        let termination = solve.run();
        let (states, iterations, cost) = solve.finish();
        let seconds = start.elapsed().as_secs_f64();
        Ok(Solution {
            states,
            report: SolveReport::new(
                "gauss-newton",
                termination,
                iterations,
                cost,
                Vec::new(),
                seconds,
            ),
        })
    }
}
