//! [`Sqp`]: the state of one `clarabel-sqp` solve and its iteration, in the shape of the
//! `gauss-newton` loop: [`Sqp::iterate`] builds the subproblem's model at the iterate
//! ([`Sqp::model`]) and tries dampings ([`Sqp::try_damping`]) until a point lowers the
//! merit enough ([`Sqp::accept`]) or the solve stops.

use clamp_api::{ConstraintKind, FactorGraph, MapSolver, Result, Termination};
use nalgebra::DMatrix;

use super::lagrangian::is_positive_definite;
use super::merit::{Constraints, Role};
use super::pattern::QpPattern;
use super::qp::{Objective, Step};
use super::subproblem::{blocks_of, clearance_blocks, FactorRows, Subproblem};
use super::{Curvature, Endpoints, SqpParams, WarmStart};
use crate::damping::{Nielsen, DIAGONAL_FLOOR};
use crate::gauss_newton::GaussNewton;
use crate::linear::NormalEquations;
use crate::linearize::Linearization;
use crate::memory::require_graph;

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

/// A trial point that lowers the merit enough: its cost, violations, decrease and gain
/// ratio, and whether the step was below the tolerance.
struct Accepted {
    step: Step,
    cost: f64,
    violation_max: f64,
    decrease: f64,
    ratio: f64,
    small: bool,
}

/// One solve: the problem split into cost and constraints, the subproblem's storage, the
/// iterate, its multipliers, the damping and the penalty.
pub(super) struct Sqp<'a> {
    graph: &'a FactorGraph,
    p: &'a SqpParams,
    /// Which factors are costs.
    mask: Vec<bool>,
    ne: NormalEquations,
    lin: Linearization,
    cons: Constraints<'a>,
    eq_cols: Vec<Vec<usize>>,
    ineq_cols: Vec<Vec<usize>>,
    rows: FactorRows,
    sub: Subproblem,
    /// Clearance factors active outside the stored pattern (scratch).
    uncovered: Vec<usize>,
    /// The augmented-Lagrangian weight of the last curved subproblem (0: none).
    rho: f64,
    /// Multipliers of the clearance rows, from the last accepted subproblem (none before
    /// the first: its model is the Gauss-Newton one).
    z: Vec<f64>,
    x: DMatrix<f64>,
    trial: DMatrix<f64>,
    damping: Nielsen,
    penalty: f64,
    iterations: usize,
    /// Cost, merit violation and largest violation at the iterate.
    f: f64,
    viol: f64,
    viol_max: f64,
    costs: Vec<f64>,
    violations: Vec<f64>,
}

impl<'a> Sqp<'a> {
    /// Set up the solve of `graph` from `initial` (checked by the caller), warm-started
    /// by `gauss-newton` when asked.
    pub(super) fn new(
        graph: &'a FactorGraph,
        p: &'a SqpParams,
        initial: &DMatrix<f64>,
    ) -> Result<Self> {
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
        // A failed or non-finite warm start falls back to the given guess.
        let x = if p.warm_start == WarmStart::GaussNewton && has_clearance {
            match GaussNewton::default().solve(graph, initial) {
                Ok(s) if s.states.iter().all(|v| v.is_finite()) => s.states,
                _ => initial.clone(),
            }
        } else {
            initial.clone()
        };
        let f = lin.evaluate(graph, &x, Some(&mask), true);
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
        let (viol, viol_max) = cons.evaluate(&x, Some((&mut sub.qp, p.activation)));
        Ok(Sqp {
            graph,
            p,
            mask,
            ne,
            lin,
            cons,
            z: vec![0.0; ineq_cols.len()],
            eq_cols,
            ineq_cols,
            rows,
            sub,
            uncovered: Vec::new(),
            rho: 0.0,
            trial: x.clone(),
            x,
            damping: Nielsen::new(p.initial_damping, p.damping_factor),
            penalty: p.penalty,
            iterations: 0,
            f,
            viol,
            viol_max,
            costs: vec![f],
            violations: vec![viol_max],
        })
    }

    /// Iterate until the solve stops.
    pub(super) fn run(&mut self) -> Termination {
        loop {
            if let Err(t) = self.iterate() {
                return t;
            }
        }
    }

    /// The iterate, the iteration count, and the cost and largest violation per
    /// accepted iterate.
    pub(super) fn finish(self) -> (DMatrix<f64>, usize, Vec<f64>, Vec<f64>) {
        (self.x, self.iterations, self.costs, self.violations)
    }

    /// One iteration: the subproblem's model at the iterate, then dampings until a point
    /// is accepted (`Ok`) or the solve stops (`Err`, with why).
    fn iterate(&mut self) -> std::result::Result<(), Termination> {
        if !self.f.is_finite() || !self.viol.is_finite() {
            return Err(Termination::NumericalFailure(
                "the cost is not finite".into(),
            ));
        }
        let mut curved = self.model();
        loop {
            if self.iterations >= self.p.max_iterations {
                return Err(Termination::MaxIterations);
            }
            self.iterations += 1;
            if let Some(a) = self.try_damping(&mut curved)? {
                return self.accept(a);
            }
        }
    }

    /// Assemble the cost's model at the iterate, store the blocks that became active,
    /// and convexify the Lagrangian's curvature; returns whether the subproblem is
    /// curved (else the Gauss-Newton model alone).
    fn model(&mut self) -> bool {
        let (graph, p) = (self.graph, self.p);
        self.ne.assemble(graph, &self.lin);
        let (cp, ri) = self.ne.pattern();
        let mut curved = false;
        // A second pass sees every active factor stored (its blocks were just added).
        for _ in 0..2 {
            self.uncovered.clear();
            curved = p.curvature == Curvature::Lagrangian
                && self.sub.lagrangian.linearize(
                    graph,
                    &mut self.x,
                    &self.z,
                    p.epsilon,
                    &mut self.uncovered,
                );
            // Store the blocks of newly active clearance factors (and any nonzero of the
            // cost left out): a new Clarabel problem, rows refilled.
            let mut blocks =
                self.sub
                    .pattern
                    .dropped_nonzero_blocks(cp, ri, self.ne.hessian_values());
            blocks.extend(
                self.uncovered
                    .iter()
                    .flat_map(|&k| clearance_blocks(graph.factors[k].keys())),
            );
            if !self.sub.pattern.add_dense(blocks, cp, ri) {
                break;
            }
            let pattern = std::mem::replace(&mut self.sub.pattern, QpPattern::empty());
            self.sub = Subproblem::new(graph, pattern, &self.eq_cols, &self.ineq_cols, &self.rows);
            self.cons
                .evaluate(&self.x, Some((&mut self.sub.qp, p.activation)));
        }
        self.sub
            .pattern
            .gather(self.ne.hessian_values(), &mut self.sub.h);
        curved && self.convexify()
    }

    /// The smallest tried augmented-Lagrangian weight `ρ` (from a tenth of the last one)
    /// that makes the curved subproblem convex; returns whether one did (else the
    /// Gauss-Newton model alone).
    fn convexify(&mut self) -> bool {
        let ne = &self.ne;
        let sub = &mut self.sub;
        let scale = ne
            .diagonal_slots()
            .iter()
            .fold(0.0f64, |m, &s| m.max(ne.hessian_values()[s]));
        let (lo, hi) = (RHO_RANGE.0 * scale, RHO_RANGE.1 * scale);
        let mut r = (self.rho / 10.0).max(lo);
        let (sp, si) = sub.pattern.pattern();
        let curved = loop {
            sub.lagrangian
                .combine(&sub.h, ne.gradient(), r, &mut sub.p, &mut sub.q);
            match is_positive_definite(sp, si, &sub.p, self.graph.state_dim) {
                Some(true) => break true,
                Some(false) if r < hi => r *= 10.0,
                _ => break false,
            }
        };
        self.rho = if curved { r } else { 0.0 };
        curved
    }

    /// Solve the subproblem at the current damping and penalty (raising the penalty while
    /// the model leaves constraints it could meet); `None` when it failed and the
    /// damping was raised.
    fn solve_subproblem(&mut self, curved: bool) -> std::result::Result<Option<Step>, Termination> {
        let sub = &mut self.sub;
        let mut objective = Objective {
            h_values: &sub.h,
            subproblem: curved.then_some((&sub.p[..], &sub.q[..])),
            diagonal_slots: sub.pattern.diagonal_slots(),
            gradient: self.ne.gradient(),
            damping: self.damping.lambda,
            floor: DIAGONAL_FLOOR,
            penalty: self.penalty,
        };
        let mut step = match sub.qp.solve(&objective) {
            Ok(s) => s,
            Err(e) => {
                if !self.damping.rejected() {
                    return Err(Termination::NumericalFailure(e.0));
                }
                return Ok(None);
            }
        };
        while step.slack_sum > self.p.feasibility_tolerance && self.penalty < MAX_PENALTY {
            self.penalty = (self.penalty * 10.0).min(MAX_PENALTY);
            objective.penalty = self.penalty;
            match sub.qp.solve(&objective) {
                Ok(s) => step = s,
                Err(_) => break,
            }
        }
        Ok(Some(step))
    }

    /// One trial at the current damping: `Some` point to accept, `None` to try again
    /// (at a higher damping, or with the Gauss-Newton model when the curved one found
    /// no descent), `Err` to stop.
    fn try_damping(
        &mut self,
        curved: &mut bool,
    ) -> std::result::Result<Option<Accepted>, Termination> {
        let p = self.p;
        let Some(step) = self.solve_subproblem(*curved)? else {
            return Ok(None);
        };
        let merit = self.f + self.penalty * self.viol;
        let predicted = self.penalty * self.viol - step.model;
        let feasible = self.viol_max <= p.feasibility_tolerance;
        let small = inf_norm(&step.delta) <= p.step_tolerance * (1.0 + inf_norm(self.x.as_slice()));
        let flat = predicted <= 1e-14 * (1.0 + merit.abs());
        if *curved && !small && flat {
            // The curved model's step does not lower the cost's model: retry with the
            // Gauss-Newton model alone before calling it converged.
            *curved = false;
            return Ok(None);
        }
        let stop = |t: Termination| if feasible { t } else { Termination::Infeasible };
        if flat {
            return Err(stop(Termination::RelativeDecrease));
        }
        for ((t, xi), s) in self.trial.iter_mut().zip(self.x.iter()).zip(&step.delta) {
            *t = xi + s;
        }
        let f_trial = self
            .lin
            .evaluate(self.graph, &self.trial, Some(&self.mask), false);
        let (v_trial, vmax_trial) = self.cons.evaluate(&self.trial, None);
        let merit_trial = f_trial + self.penalty * v_trial;
        let ratio = (merit - merit_trial) / predicted;
        if ratio.is_finite() && ratio >= ETA {
            return Ok(Some(Accepted {
                step,
                cost: f_trial,
                violation_max: vmax_trial,
                decrease: (merit - merit_trial) / merit.abs().max(f64::MIN_POSITIVE),
                ratio,
                small,
            }));
        }
        if small {
            return Err(stop(Termination::SmallStep));
        }
        if !self.damping.rejected() {
            return Err(stop(Termination::DampingLimit));
        }
        Ok(None)
    }

    /// Move to the accepted point; stop (`Err`) when the stopping rule holds, else
    /// linearise there.
    fn accept(&mut self, a: Accepted) -> std::result::Result<(), Termination> {
        let p = self.p;
        self.z.copy_from_slice(&a.step.duals);
        std::mem::swap(&mut self.x, &mut self.trial);
        self.f = a.cost;
        self.viol_max = a.violation_max;
        self.costs.push(a.cost);
        self.violations.push(a.violation_max);
        // Nielsen's update of the damping on the gain ratio.
        self.damping.accepted(a.ratio);
        let feasible = self.viol_max <= p.feasibility_tolerance;
        if feasible && a.small {
            return Err(Termination::SmallStep);
        }
        if feasible && a.decrease < p.relative_tolerance {
            return Err(Termination::RelativeDecrease);
        }
        self.f = self
            .lin
            .evaluate(self.graph, &self.x, Some(&self.mask), true);
        let (viol, viol_max) = self
            .cons
            .evaluate(&self.x, Some((&mut self.sub.qp, p.activation)));
        self.viol = viol;
        self.viol_max = viol_max;
        Ok(())
    }
}
