//! The `clarabel-sqp` solver: sequential quadratic programs in Clarabel. The factors kept
//! as costs form a Gauss-Newton quadratic model; clearance factors become hard linearised
//! constraints `sdf(c) + ∇sdf·J Δ ≥ r + ε_hard` (for spheres within an activation
//! distance), equality factors (start, goal) become equalities or stay costs. The trust
//! region is in Levenberg-Marquardt form (a damping `½ λ ΔᵀDΔ` in each subproblem, no
//! extra rows), updated by Nielsen's rule on the exact-penalty merit `f(x) + μ · violation(x)`
//! (violation: ℓ1 over the equalities plus the largest clearance violation).
//! From the second subproblem on, its Hessian is the Lagrangian's: the clearances'
//! curvature `−Σ zᵢ∇²cᵢ` with the last subproblem's multipliers, made convex by an
//! augmented-Lagrangian term on the equality and active rows (`lagrangian`); the
//! linearised clearances alone converge only linearly (a sphere sliding round a box edge).
//! One Clarabel problem of fixed pattern serves the whole solve (`qp`); `merit` holds the
//! constraint side of the merit, `subproblem` and `pattern` what the QP stores.

use std::time::Instant;

use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{FactorGraph, MapSolver, Result, Solution, SolveReport};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::check::{check_initial, non_negative, parameter_error, FieldProblem};

mod lagrangian;
mod merit;
mod pattern;
mod qp;
mod state;
mod subproblem;

use state::Sqp;

/// Parameters of [`ClarabelSqp`]: the same names as the plugin's
/// (`clarabel-sqp:key=value`, `clamp plugins`); the defaults are [`SqpParams::default`],
/// which the registry's table is tested against. In TOML or JSON, unknown fields are
/// refused and missing ones take their default; [`SqpParams::validate`] checks the
/// ranges (every solve does).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SqpParams {
    /// Iteration limit, counting rejected trial steps.
    pub max_iterations: usize,
    /// Hard clearance `ε_hard` (m, finite, `≥ 0`): `sdf − r ≥ ε_hard` wanted.
    pub epsilon: f64,
    /// Spheres whose clearance exceeds `ε_hard` by more than this (m, finite, `≥ 0`) are
    /// left out of a subproblem.
    pub activation: f64,
    /// Hold equality factors (start, goal) exactly, or keep them as costs.
    pub endpoints: Endpoints,
    /// Initial damping `λ` (finite, `≥ 0`) of the Levenberg-Marquardt trust region
    /// `½ λ ΔᵀDΔ` added to each subproblem, `D` the diagonal of the cost's Hessian.
    pub initial_damping: f64,
    /// Factor `ν` (finite, `> 1`) by which `λ` grows after a rejected step, doubling
    /// while rejections continue; after an accepted step with merit gain ratio `ρ`, `λ`
    /// is scaled by `max(1/3, 1 − (2ρ − 1)³)`.
    pub damping_factor: f64,
    /// Initial ℓ1 penalty `μ` (finite, `> 0`); raised while the subproblems cannot meet
    /// their linearised constraints.
    pub penalty: f64,
    /// Stop when `‖Δ‖∞ ≤ tol · (1 + ‖x‖∞)` and the iterate is feasible (finite, `≥ 0`).
    pub step_tolerance: f64,
    /// Stop when a step lowers the merit by less than this fraction and the iterate is
    /// feasible (finite, `≥ 0`).
    pub relative_tolerance: f64,
    /// Largest constraint violation counted as feasible (m, finite, `≥ 0`).
    pub feasibility_tolerance: f64,
    /// Where to start when the graph has clearance factors.
    pub warm_start: WarmStart,
    /// The subproblems' Hessian.
    pub curvature: Curvature,
}

/// How [`ClarabelSqp`] treats the equality factors (start, goal).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Endpoints {
    /// Held exactly, as equality constraints.
    Equality,
    /// Costs with their `sigma`, like any other factor.
    Soft,
}

/// Where [`ClarabelSqp`] starts on a graph with clearance factors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WarmStart {
    /// From the `gauss-newton` solution of the soft problem (the clearance factors as
    /// hinge costs): the active set is then nearly right and the SQP only polishes the
    /// hard constraints.
    GaussNewton,
    /// From the given initial guess.
    None,
}

/// The Hessian of [`ClarabelSqp`]'s subproblems.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Curvature {
    /// The Lagrangian's: the clearances' curvature with the last multipliers,
    /// convexified.
    Lagrangian,
    /// The Gauss-Newton model of the cost alone.
    None,
}

impl Default for SqpParams {
    fn default() -> Self {
        SqpParams {
            max_iterations: 100,
            epsilon: 0.05,
            activation: 0.2,
            endpoints: Endpoints::Equality,
            initial_damping: 1e-8,
            damping_factor: 10.0,
            penalty: 1e3,
            step_tolerance: 1e-8,
            relative_tolerance: 1e-9,
            feasibility_tolerance: 1e-7,
            warm_start: WarmStart::GaussNewton,
            curvature: Curvature::Lagrangian,
        }
    }
}

impl SqpParams {
    /// Refuse values outside the documented ranges, naming the field.
    pub fn validate(&self) -> Result<()> {
        validate_fields(self).map_err(|p| parameter_error("clarabel-sqp", p))
    }
}

/// The first field of `p` out of its range, and what was expected.
fn validate_fields(p: &SqpParams) -> std::result::Result<(), FieldProblem> {
    non_negative(&[
        ("epsilon", p.epsilon),
        ("activation", p.activation),
        ("initial_damping", p.initial_damping),
        ("step_tolerance", p.step_tolerance),
        ("relative_tolerance", p.relative_tolerance),
        ("feasibility_tolerance", p.feasibility_tolerance),
    ])?;
    if !(p.penalty.is_finite() && p.penalty > 0.0) {
        return Err((
            "penalty",
            format!("found {}, expected a finite value > 0", p.penalty),
        ));
    }
    crate::damping::check_factor(p.damping_factor)
}

/// The plugin's parameter table (tested against [`SqpParams::default`]).
pub const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "max_iterations",
        ParamType::Int,
        ParamDefault::Int(100),
        "iteration limit, counting rejected trial steps",
    ),
    ParamSpec::new(
        "epsilon",
        ParamType::Float,
        ParamDefault::Float(0.05),
        "hard clearance ε_hard (m, >= 0): sdf - r >= ε_hard",
    ),
    ParamSpec::new(
        "activation",
        ParamType::Float,
        ParamDefault::Float(0.2),
        "spheres farther than ε_hard + activation (m) are left out of a subproblem",
    ),
    ParamSpec::new(
        "endpoints",
        ParamType::Choice(&["equality", "soft"]),
        ParamDefault::Str("equality"),
        "start and goal as hard equalities or as costs with their sigma",
    ),
    ParamSpec::new(
        "initial_damping",
        ParamType::Float,
        ParamDefault::Float(1e-8),
        "initial Levenberg-Marquardt trust-region damping, relative to the Hessian diagonal (>= 0)",
    ),
    ParamSpec::new(
        "damping_factor",
        ParamType::Float,
        ParamDefault::Float(10.0),
        "damping grows by this after a rejected step, doubling while rejections continue (> 1)",
    ),
    ParamSpec::new(
        "penalty",
        ParamType::Float,
        ParamDefault::Float(1e3),
        "initial l1 penalty of the merit function (> 0), raised when needed",
    ),
    ParamSpec::new(
        "step_tolerance",
        ParamType::Float,
        ParamDefault::Float(1e-8),
        "stop when |step|_inf <= tol (1 + |x|_inf) at a feasible point",
    ),
    ParamSpec::new(
        "relative_tolerance",
        ParamType::Float,
        ParamDefault::Float(1e-9),
        "stop when the merit falls by less than this fraction at a feasible point",
    ),
    ParamSpec::new(
        "feasibility_tolerance",
        ParamType::Float,
        ParamDefault::Float(1e-7),
        "largest constraint violation counted as feasible (m)",
    ),
    ParamSpec::new(
        "warm_start",
        ParamType::Choice(&["gauss-newton", "none"]),
        ParamDefault::Str("gauss-newton"),
        "start from the gauss-newton solution of the soft (hinge) problem, or from the given guess",
    ),
    ParamSpec::new(
        "curvature",
        ParamType::Choice(&["lagrangian", "none"]),
        ParamDefault::Str("lagrangian"),
        "subproblem Hessian: with the clearances' curvature (convexified), or the cost's alone",
    ),
];

/// SQP with Clarabel subproblems.
#[derive(Debug, Clone, Default)]
pub struct ClarabelSqp {
    /// Its parameters.
    pub params: SqpParams,
}

fn build(p: &Params) -> Result<Box<dyn MapSolver>> {
    let params = SqpParams {
        max_iterations: p.usize("max_iterations")?,
        epsilon: p.f64("epsilon")?,
        activation: p.f64("activation")?,
        endpoints: p.choice("endpoints")?,
        initial_damping: p.f64("initial_damping")?,
        damping_factor: p.f64("damping_factor")?,
        penalty: p.f64("penalty")?,
        step_tolerance: p.f64("step_tolerance")?,
        relative_tolerance: p.f64("relative_tolerance")?,
        feasibility_tolerance: p.f64("feasibility_tolerance")?,
        warm_start: p.choice("warm_start")?,
        curvature: p.choice("curvature")?,
    };
    validate_fields(&params).map_err(|(field, msg)| p.invalid(field, msg))?;
    Ok(Box::new(ClarabelSqp { params }))
}

inventory::submit! {
    Plugin::new(
        "clarabel-sqp",
        "sequential QPs in Clarabel: hard linearised clearances, Levenberg-Marquardt damping, l1 merit",
        PARAMS,
        Builder::Solver(build),
    )
}

impl MapSolver for ClarabelSqp {
    fn solve(&self, graph: &FactorGraph, initial: &DMatrix<f64>) -> Result<Solution> {
        self.params.validate()?;
        check_initial(graph, initial)?;
        let start = Instant::now();
        let mut sqp = Sqp::new(graph, &self.params, initial)?;
        let termination = sqp.run();
        let (states, iterations, cost, constraint_violation) = sqp.finish();
        let seconds = start.elapsed().as_secs_f64();
        Ok(Solution {
            states,
            report: SolveReport::new(
                "clarabel-sqp",
                termination,
                iterations,
                cost,
                constraint_violation,
                seconds,
            ),
        })
    }
}
