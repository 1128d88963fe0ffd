//! The `clarabel-sqp` solver: sequential quadratic programs in Clarabel. The factors kept
//! as costs form a Gauss-Newton quadratic model; clearance factors become hard linearised
//! constraints `sdf(c) + ∇sdf·J Δ ≥ r + ε_hard` (for spheres within an activation
//! distance), equality factors (start, goal) become equalities or stay costs; a box trust
//! region is updated on the ℓ1 merit function `f(x) + μ · violation(x)`.

use std::time::Instant;

use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{
    ConstraintKind, FactorGraph, MapSolver, Result, Solution, SolveReport, Termination,
};
use nalgebra::DMatrix;

use crate::check::check_initial;
use crate::linearize::Linearization;
use crate::normal::NormalEquations;
use crate::qp::{self, Rows, Subproblem};

/// Parameters of [`ClarabelSqp`].
#[derive(Debug, Clone, PartialEq)]
pub struct SqpParams {
    /// Iteration limit, counting rejected trial steps (default 100).
    pub max_iterations: usize,
    /// Hard clearance `ε_hard` (m): `sdf − r ≥ ε_hard` wanted (default 0.05).
    pub epsilon: f64,
    /// Spheres whose clearance exceeds `ε_hard` by more than this (m) are left out of a
    /// subproblem (default 0.2).
    pub activation: f64,
    /// Hold equality factors (start, goal) exactly (`true`, default) or keep them as costs.
    pub hard_endpoints: bool,
    /// Initial trust region radius, in state units (default 0.1).
    pub trust_radius: f64,
    /// Largest trust region radius (default 10).
    pub max_trust_radius: f64,
    /// Initial ℓ1 penalty `μ` (default 1e3); raised while the subproblems cannot meet
    /// their linearised constraints.
    pub penalty: f64,
    /// Stop when `‖Δ‖∞ ≤ tol · (1 + ‖x‖∞)` and the iterate is feasible (default 1e-8).
    pub step_tolerance: f64,
    /// Stop when a step lowers the merit by less than this fraction and the iterate is
    /// feasible (default 1e-9).
    pub relative_tolerance: f64,
    /// Largest constraint violation counted as feasible (m, default 1e-7).
    pub feasibility_tolerance: f64,
}

impl Default for SqpParams {
    fn default() -> Self {
        SqpParams {
            max_iterations: 100,
            epsilon: 0.05,
            activation: 0.2,
            hard_endpoints: true,
            trust_radius: 0.1,
            max_trust_radius: 10.0,
            penalty: 1e3,
            step_tolerance: 1e-8,
            relative_tolerance: 1e-9,
            feasibility_tolerance: 1e-7,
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
        "trust_radius",
        ParamType::Float,
        ParamDefault::Float(0.1),
        "initial box trust region radius (state units, > 0)",
    ),
    ParamSpec::new(
        "max_trust_radius",
        ParamType::Float,
        ParamDefault::Float(10.0),
        "largest trust region radius (> 0)",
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
];

/// SQP with Clarabel subproblems.
#[derive(Debug, Clone, Default)]
pub struct ClarabelSqp {
    /// Its parameters.
    pub params: SqpParams,
}

fn build(p: &Params) -> Result<Box<dyn MapSolver>> {
    Ok(Box::new(ClarabelSqp {
        params: SqpParams {
            max_iterations: p.usize("max_iterations")?,
            epsilon: p.non_negative("epsilon")?,
            activation: p.non_negative("activation")?,
            hard_endpoints: p.str("endpoints")? == "equality",
            trust_radius: p.positive("trust_radius")?,
            max_trust_radius: p.positive("max_trust_radius")?,
            penalty: p.positive("penalty")?,
            step_tolerance: p.non_negative("step_tolerance")?,
            relative_tolerance: p.non_negative("relative_tolerance")?,
            feasibility_tolerance: p.non_negative("feasibility_tolerance")?,
        },
    }))
}

inventory::submit! {
    Plugin::new(
        "clarabel-sqp",
        "sequential QPs in Clarabel: hard linearised clearances, trust region, l1 merit",
        PARAMS,
        Builder::Solver(build),
    )
}

/// Largest penalty the solver raises `μ` to.
const MAX_PENALTY: f64 = 1e9;
/// Smallest trust region radius before the solver gives up.
const MIN_RADIUS: f64 = 1e-12;
/// Acceptance threshold of the ratio of actual to predicted merit decrease.
const ETA: f64 = 0.1;

/// Role of each factor in the SQP.
#[derive(Clone, Copy, PartialEq)]
enum Role {
    Cost,
    Equality,
    Clearance,
}

/// The constraint side of the problem: raw (unwhitened) evaluations of the factors
/// enforced as constraints.
struct Constraints<'g> {
    graph: &'g FactorGraph,
    roles: Vec<Role>,
    buf: Linearization,
    epsilon: f64,
}

impl Constraints<'_> {
    /// Evaluate at `x`: the ℓ1 violation, the largest violation, and (when `rows` is
    /// given) the linearised rows, inequalities only within `activation`.
    fn evaluate(
        &mut self,
        x: &DMatrix<f64>,
        rows: Option<(&mut Rows, &mut Rows, f64)>,
    ) -> (f64, f64) {
        let d = self.graph.state_dim;
        let with_jac = rows.is_some();
        let (mut sum, mut max) = (0.0f64, 0.0f64);
        let mut rows = rows;
        if let Some((eq, ineq, _)) = rows.as_mut() {
            eq.clear();
            ineq.clear();
        }
        for (k, f) in self.graph.factors.iter().enumerate() {
            let role = self.roles[k];
            if role == Role::Cost {
                continue;
            }
            let r = &mut self.buf.residuals[k];
            let jac = &mut self.buf.jacobians[k];
            let j = with_jac.then_some(&mut jac[..]);
            if role == Role::Equality {
                f.evaluate(x, r, j);
            } else {
                f.clearance(x, r, j);
            }
            for (row, &v) in r.iter().enumerate() {
                let (viol, value) = match role {
                    Role::Equality => (v.abs(), v),
                    _ => ((self.epsilon - v).max(0.0), v - self.epsilon),
                };
                sum += viol;
                max = max.max(viol);
                if let Some((eq, ineq, activation)) = rows.as_mut() {
                    if role == Role::Clearance && value > *activation {
                        continue;
                    }
                    let target: &mut Rows = if role == Role::Equality { eq } else { ineq };
                    let mut coeffs = Vec::new();
                    for (p, &key) in f.keys().iter().enumerate() {
                        for c in 0..d {
                            let a = jac[p][(row, c)];
                            if a != 0.0 {
                                coeffs.push((key * d + c, a));
                            }
                        }
                    }
                    target.coefficients.push(coeffs);
                    target.values.push(value);
                }
            }
        }
        (sum, max)
    }
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

impl MapSolver for ClarabelSqp {
    fn solve(&self, graph: &FactorGraph, initial: &DMatrix<f64>) -> Result<Solution> {
        check_initial(graph, initial)?;
        let start = Instant::now();
        let p = &self.params;
        let roles: Vec<Role> = graph
            .factors
            .iter()
            .map(|f| match f.constraint_kind() {
                Some(ConstraintKind::Clearance) => Role::Clearance,
                Some(ConstraintKind::Equality) if p.hard_endpoints => Role::Equality,
                _ => Role::Cost,
            })
            .collect();
        let mask: Vec<bool> = roles.iter().map(|r| *r == Role::Cost).collect();
        let mut ne = NormalEquations::new(graph, mask.clone())?;
        let mut lin = Linearization::new(graph);
        let mut cons = Constraints {
            graph,
            roles,
            buf: Linearization::new(graph),
            epsilon: p.epsilon,
        };
        let (mut eq, mut ineq) = (Rows::default(), Rows::default());
        let mut x = initial.clone();
        let mut trial = initial.clone();
        let mut radius = p.trust_radius;
        let mut penalty = p.penalty;
        let mut iterations = 0;
        let mut f = lin.evaluate(graph, &x, Some(&mask), true);
        let (mut viol, mut viol_max) = cons.evaluate(&x, Some((&mut eq, &mut ineq, p.activation)));
        let mut costs = vec![f];
        let mut violations = vec![viol_max];
        let termination = 'outer: loop {
            if !f.is_finite() || !viol.is_finite() {
                break Termination::NumericalFailure("the cost is not finite".into());
            }
            ne.assemble(graph, &lin);
            let (col_ptr, row_idx) = ne.pattern();
            loop {
                if iterations >= p.max_iterations {
                    break 'outer Termination::MaxIterations;
                }
                iterations += 1;
                let mut sp = Subproblem {
                    h_col_ptr: col_ptr,
                    h_row_idx: row_idx,
                    h_values: ne.hessian_values(),
                    gradient: ne.gradient(),
                    equalities: &eq,
                    inequalities: &ineq,
                    radius,
                    penalty,
                };
                let mut step = match qp::solve(&sp) {
                    Ok(s) => s,
                    Err(e) => {
                        radius *= 0.25;
                        if radius < MIN_RADIUS {
                            break 'outer Termination::NumericalFailure(e.0);
                        }
                        continue;
                    }
                };
                // Raise the penalty while the model leaves constraints it could meet.
                while step.slack_sum > p.feasibility_tolerance && penalty < MAX_PENALTY {
                    penalty = (penalty * 10.0).min(MAX_PENALTY);
                    sp.penalty = penalty;
                    match qp::solve(&sp) {
                        Ok(s) => step = s,
                        Err(_) => break,
                    }
                }
                let merit = f + penalty * viol;
                let predicted = penalty * viol - step.model;
                let step_inf = inf_norm(&step.delta);
                let feasible = viol_max <= p.feasibility_tolerance;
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
                    std::mem::swap(&mut x, &mut trial);
                    let decrease = (merit - merit_trial) / merit.abs().max(f64::MIN_POSITIVE);
                    f = f_trial;
                    viol_max = vmax_trial;
                    costs.push(f);
                    violations.push(viol_max);
                    if ratio > 0.75 && step_inf >= 0.99 * radius {
                        radius = (2.0 * radius).min(p.max_trust_radius);
                    } else if ratio < 0.25 {
                        radius = 0.25 * step_inf.max(MIN_RADIUS);
                    }
                    let feasible = viol_max <= p.feasibility_tolerance;
                    if feasible && step_inf <= p.step_tolerance * (1.0 + inf_norm(x.as_slice())) {
                        break 'outer Termination::SmallStep;
                    }
                    if feasible && decrease < p.relative_tolerance {
                        break 'outer Termination::RelativeDecrease;
                    }
                    f = lin.evaluate(graph, &x, Some(&mask), true);
                    let v = cons.evaluate(&x, Some((&mut eq, &mut ineq, p.activation)));
                    viol = v.0;
                    viol_max = v.1;
                    continue 'outer;
                }
                radius = 0.25 * step_inf;
                if radius < MIN_RADIUS {
                    break 'outer if feasible {
                        Termination::SmallStep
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
            },
        })
    }
}
