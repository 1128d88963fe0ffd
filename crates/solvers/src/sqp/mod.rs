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
use clamp_api::{
    ConstraintKind, FactorGraph, MapSolver, Result, Solution, SolveReport, Termination,
};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::check::{check_initial, non_negative, parameter_error, FieldProblem};
use crate::damping::{Nielsen, DIAGONAL_FLOOR};
use crate::gauss_newton::GaussNewton;
use crate::linear::NormalEquations;
use crate::linearize::Linearization;
use crate::memory::require_graph;
use lagrangian::is_positive_definite;
use pattern::QpPattern;
use qp::Objective;

mod lagrangian;
mod merit;
mod pattern;
mod qp;
mod subproblem;

use merit::{Constraints, Role};
use subproblem::{blocks_of, clearance_blocks, Subproblem};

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

/// Largest penalty the solver raises `μ` to.
const MAX_PENALTY: f64 = 1e9;
/// Range of the augmented-Lagrangian weight `ρ` tried to make a curved subproblem
/// convex, relative to the largest diagonal entry of the cost's Hessian.
const RHO_RANGE: (f64, f64) = (1e-4, 1e2);
/// Acceptance threshold of the ratio of actual to predicted merit decrease.
const ETA: f64 = 0.1;

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

impl MapSolver for ClarabelSqp {
    fn solve(&self, graph: &FactorGraph, initial: &DMatrix<f64>) -> Result<Solution> {
        self.params.validate()?;
        check_initial(graph, initial)?;
        let start = Instant::now();
        let p = &self.params;
        let roles: Vec<Role> = graph
            .factors
            .iter()
            .map(|f| match f.structure().constraint_kind() {
                Some(ConstraintKind::Clearance) => Role::Clearance,
                Some(ConstraintKind::Equality) if p.endpoints == Endpoints::Equality => {
                    Role::Equality
                }
                _ => Role::Cost,
            })
            .collect();
        let has_clearance = roles.contains(&Role::Clearance);
        let mask: Vec<bool> = roles.iter().map(|r| *r == Role::Cost).collect();
        // The constraint rows cost far more than cost rows (Clarabel's KKT system).
        require_graph(graph, &|k| roles[k] != Role::Cost)?;
        let mut ne = NormalEquations::new(graph, mask.clone())?;
        let mut lin = Linearization::new(graph);
        let mut cons = Constraints::new(graph, roles, p.epsilon);
        let (eq_cols, ineq_cols) = cons.row_columns();
        let rows_of = |role: Role| -> Vec<(usize, usize)> {
            (0..graph.factors.len())
                .filter(|&k| cons.roles[k] == role)
                .map(|k| (k, cons.first_row[k]))
                .collect()
        };
        let rows = (rows_of(Role::Equality), rows_of(Role::Clearance));
        let mut rho = 0.0f64;
        let warm;
        let initial = if p.warm_start == WarmStart::GaussNewton && has_clearance {
            // A failed or non-finite warm start falls back to the given guess.
            match GaussNewton::default().solve(graph, initial) {
                Ok(s) if s.states.iter().all(|v| v.is_finite()) => {
                    warm = s.states;
                    &warm
                }
                _ => initial,
            }
        } else {
            initial
        };
        // Multipliers of the clearance rows, from the last accepted subproblem (none
        // before the first: its model is the Gauss-Newton one).
        let mut z = vec![0.0; ineq_cols.len()];
        let mut x = initial.clone();
        let mut trial = initial.clone();
        let mut damping = Nielsen::new(p.initial_damping, p.damping_factor);
        let mut penalty = p.penalty;
        let mut iterations = 0;
        let mut f = lin.evaluate(graph, &x, Some(&mask), true);
        ne.assemble(graph, &lin);
        // Stored whole: the blocks of the nonlinear cost factors, of the equalities
        // (their augmented term) and of the clearance factors violated at the start
        // (likely active: their curvature); other clearance factors' blocks are added
        // when their rows become active.
        cons.evaluate(&x, None);
        let dense = (0..graph.factors.len())
            .filter(|&k| match cons.roles[k] {
                Role::Cost => !graph.factors[k].structure().is_affine(),
                Role::Equality => true,
                Role::Clearance => cons.buf.residuals[k].iter().any(|&c| c <= p.epsilon),
            })
            .flat_map(|k| blocks_of(graph.factors[k].keys()))
            .collect();
        let (col_ptr, row_idx) = ne.pattern();
        let pattern = QpPattern::new(
            col_ptr,
            row_idx,
            ne.hessian_values(),
            dense,
            graph.state_dim,
        );
        let mut sub = Subproblem::new(graph, pattern, &eq_cols, &ineq_cols, &rows);
        let (mut viol, mut viol_max) = cons.evaluate(&x, Some((&mut sub.qp, p.activation)));
        let mut uncovered = Vec::new();
        let mut costs = vec![f];
        let mut violations = vec![viol_max];
        let termination = 'outer: loop {
            if !f.is_finite() || !viol.is_finite() {
                break Termination::NumericalFailure("the cost is not finite".into());
            }
            ne.assemble(graph, &lin);
            let (cp, ri) = ne.pattern();
            let mut curved = false;
            // A second pass sees every active factor stored (its blocks were just added).
            for _ in 0..2 {
                uncovered.clear();
                curved = p.curvature == Curvature::Lagrangian
                    && sub
                        .lagrangian
                        .linearize(graph, &mut x, &z, p.epsilon, &mut uncovered);
                // Store the blocks of newly active clearance factors (and any nonzero of
                // the cost left out): a new Clarabel problem, rows refilled.
                let mut blocks = sub
                    .pattern
                    .dropped_nonzero_blocks(cp, ri, ne.hessian_values());
                blocks.extend(
                    uncovered
                        .iter()
                        .flat_map(|&k| clearance_blocks(graph.factors[k].keys())),
                );
                if !sub.pattern.add_dense(blocks, cp, ri) {
                    break;
                }
                let pattern = std::mem::replace(&mut sub.pattern, QpPattern::empty());
                sub = Subproblem::new(graph, pattern, &eq_cols, &ineq_cols, &rows);
                cons.evaluate(&x, Some((&mut sub.qp, p.activation)));
            }
            sub.pattern.gather(ne.hessian_values(), &mut sub.h);
            if curved {
                // The smallest tried ρ (from a tenth of the last one) that makes the
                // subproblem convex; none: the Gauss-Newton model alone.
                let scale = ne
                    .diagonal_slots()
                    .iter()
                    .fold(0.0f64, |m, &s| m.max(ne.hessian_values()[s]));
                let (lo, hi) = (RHO_RANGE.0 * scale, RHO_RANGE.1 * scale);
                let mut r = (rho / 10.0).max(lo);
                let (sp, si) = sub.pattern.pattern();
                curved = loop {
                    sub.lagrangian
                        .combine(&sub.h, ne.gradient(), r, &mut sub.p, &mut sub.q);
                    match is_positive_definite(sp, si, &sub.p, graph.state_dim) {
                        Some(true) => break true,
                        Some(false) if r < hi => r *= 10.0,
                        _ => break false,
                    }
                };
                rho = if curved { r } else { 0.0 };
            }
            loop {
                if iterations >= p.max_iterations {
                    break 'outer Termination::MaxIterations;
                }
                iterations += 1;
                let mut objective = Objective {
                    h_values: &sub.h,
                    subproblem: curved.then_some((&sub.p[..], &sub.q[..])),
                    diagonal_slots: sub.pattern.diagonal_slots(),
                    gradient: ne.gradient(),
                    damping: damping.lambda,
                    floor: DIAGONAL_FLOOR,
                    penalty,
                };
                let mut step = match sub.qp.solve(&objective) {
                    Ok(s) => s,
                    Err(e) => {
                        if !damping.rejected() {
                            break 'outer Termination::NumericalFailure(e.0);
                        }
                        continue;
                    }
                };
                // Raise the penalty while the model leaves constraints it could meet.
                while step.slack_sum > p.feasibility_tolerance && penalty < MAX_PENALTY {
                    penalty = (penalty * 10.0).min(MAX_PENALTY);
                    objective.penalty = penalty;
                    match sub.qp.solve(&objective) {
                        Ok(s) => step = s,
                        Err(_) => break,
                    }
                }
                let merit = f + penalty * viol;
                let predicted = penalty * viol - step.model;
                let step_inf = inf_norm(&step.delta);
                let feasible = viol_max <= p.feasibility_tolerance;
                let small = step_inf <= p.step_tolerance * (1.0 + inf_norm(x.as_slice()));
                if curved && !small && predicted <= 1e-14 * (1.0 + merit.abs()) {
                    // The curved model's step does not lower the cost's model: retry
                    // with the Gauss-Newton model alone before calling it converged.
                    curved = false;
                    continue;
                }
                if predicted <= 1e-14 * (1.0 + merit.abs()) {
                    break 'outer if feasible {
                        Termination::RelativeDecrease
                    } else {
                        Termination::Infeasible
                    };
                }
                for ((t, xi), s) in trial.iter_mut().zip(x.iter()).zip(&step.delta) {
                    *t = xi + s;
                }
                let f_trial = lin.evaluate(graph, &trial, Some(&mask), false);
                let (v_trial, vmax_trial) = cons.evaluate(&trial, None);
                let merit_trial = f_trial + penalty * v_trial;
                let ratio = (merit - merit_trial) / predicted;
                if ratio.is_finite() && ratio >= ETA {
                    z.copy_from_slice(&step.duals);
                    std::mem::swap(&mut x, &mut trial);
                    let decrease = (merit - merit_trial) / merit.abs().max(f64::MIN_POSITIVE);
                    f = f_trial;
                    viol_max = vmax_trial;
                    costs.push(f);
                    violations.push(viol_max);
                    // Nielsen's update of the damping on the gain ratio.
                    damping.accepted(ratio);
                    let feasible = viol_max <= p.feasibility_tolerance;
                    if feasible && small {
                        break 'outer Termination::SmallStep;
                    }
                    if feasible && decrease < p.relative_tolerance {
                        break 'outer Termination::RelativeDecrease;
                    }
                    f = lin.evaluate(graph, &x, Some(&mask), true);
                    let v = cons.evaluate(&x, Some((&mut sub.qp, p.activation)));
                    viol = v.0;
                    viol_max = v.1;
                    continue 'outer;
                }
                if small {
                    break 'outer if feasible {
                        Termination::SmallStep
                    } else {
                        Termination::Infeasible
                    };
                }
                if !damping.rejected() {
                    break 'outer if feasible {
                        Termination::DampingLimit
                    } else {
                        Termination::Infeasible
                    };
                }
            }
        };
        let converged = termination.converged();
        Ok(Solution {
            states: x,
            report: SolveReport {
                solver: "clarabel-sqp".into(),
                iterations,
                cost: costs,
                constraint_violation: violations,
                seconds: start.elapsed().as_secs_f64(),
                termination,
                converged,
                coarse: None,
            },
        })
    }
}
