//! The elastic (Sℓ1) quadratic subproblem of the SQP, solved by Clarabel:
//!
//! ```text
//! min  ½Δᵀ(P + λD)Δ + qᵀΔ + μ (Σ e⁺ + Σ e⁻ + t)
//! s.t. h + JΔ = e⁺ − e⁻                 (equalities)
//!      c + GΔ + t ≥ ε                    (linearised clearances, one shared slack)
//!      e⁺, e⁻, t ≥ 0
//! ```
//! `P` and `q` are the cost's Gauss-Newton `H` and `g`, or the Lagrangian's
//! ([`Objective::subproblem`]). The slacks make it feasible whatever the linearisation;
//! the penalty `μ` is that of the merit function (ℓ1 over the equalities plus the largest
//! clearance violation); `λD` (`D` the diagonal of `H`) is the Levenberg-Marquardt form
//! of the trust region, so it needs no rows. [`QpModel`] keeps one Clarabel problem with
//! a fixed sparsity pattern for a whole solve — every clearance row is present, the ones
//! out of reach relaxed to `0 ≥ −1` — and updates its data in place per subproblem.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// The subproblem's solution.
pub struct Step {
    /// `Δ`.
    pub delta: Vec<f64>,
    /// Sum of the slacks (the linearised violation at `Δ`, as in the merit function).
    pub slack_sum: f64,
    /// The model value `½ΔᵀHΔ + gᵀΔ + μ Σ slacks` (without the damping term; `H` the
    /// model's Hessian, [`Objective::h_values`]).
    pub model: f64,
    /// The multipliers `z ≥ 0` of the inequality rows (`c + GΔ + t ≥ ε`).
    pub duals: Vec<f64>,
}

/// Outcome of a subproblem that Clarabel could not solve.
pub struct QpFailure(pub String);

/// The data of one subproblem besides the constraint rows.
pub struct Objective<'a> {
    /// Upper triangle of `H` in the pattern given to [`QpModel::new`]: values.
    pub h_values: &'a [f64],
    /// The subproblem's Hessian (values in the pattern of `H`) and gradient when they
    /// differ from `H` and `g` (the Lagrangian's, with the constraints' curvature); the
    /// model value and the damping's diagonal `D` still use `H` and `g`.
    pub subproblem: Option<(&'a [f64], &'a [f64])>,
    /// Slots of the diagonal of `H` in `h_values`.
    pub diagonal_slots: &'a [usize],
    /// Gradient `g`.
    pub gradient: &'a [f64],
    /// Damping `λ` (the trust region in Levenberg-Marquardt form).
    pub damping: f64,
    /// Floor of the damped diagonal.
    pub floor: f64,
    /// ℓ1 penalty `μ`.
    pub penalty: f64,
}

/// One Clarabel problem of fixed pattern, updated in place.
pub struct QpModel {
    n: usize,
    me: usize,
    h_col_ptr: Vec<usize>,
    h_row_idx: Vec<usize>,
    p: CscMatrix<f64>,
    q: Vec<f64>,
    a: CscMatrix<f64>,
    b: Vec<f64>,
    /// Per constraint row (equalities, then inequalities): the slots in `a` of its
    /// coefficients, in the order of the columns given to [`QpModel::new`].
    slots: Vec<Vec<usize>>,
    cones: Vec<SupportedConeT<f64>>,
    solver: Option<DefaultSolver<f64>>,
}

impl QpModel {
    /// A model over `n` step variables with `H`'s upper-triangular pattern, and constraint
    /// rows reading the given columns (equalities, then inequalities).
    pub fn new(
        h_col_ptr: &[usize],
        h_row_idx: &[usize],
        equalities: &[Vec<usize>],
        inequalities: &[Vec<usize>],
    ) -> Self {
        let n = h_col_ptr.len() - 1;
        let me = equalities.len();
        let mi = inequalities.len();
        // One slack `t` shared by all inequalities (an ℓ∞ elastic term): a slack per
        // row would add a column and a row each to every interior-point factorisation.
        let mt = usize::from(mi > 0);
        let nz = n + 2 * me + mt;
        let rows = me + mi + 2 * me + mt;
        // Entries (column, row, coefficient id or usize::MAX for the fixed slack entries).
        let mut entries: Vec<(usize, usize, usize, f64)> = Vec::new();
        let mut ids = 0;
        let mut slots: Vec<Vec<usize>> = Vec::with_capacity(me + mi);
        for (row, cols) in equalities.iter().chain(inequalities).enumerate() {
            let mut s = Vec::with_capacity(cols.len());
            for &c in cols {
                entries.push((c, row, ids, 0.0));
                s.push(ids);
                ids += 1;
            }
            slots.push(s);
        }
        for k in 0..me {
            entries.push((n + k, k, usize::MAX, -1.0));
            entries.push((n + me + k, k, usize::MAX, 1.0));
        }
        for k in 0..mi {
            entries.push((n + 2 * me, me + k, usize::MAX, -1.0));
        }
        for k in 0..2 * me + mt {
            entries.push((n + k, me + mi + k, usize::MAX, -1.0));
        }
        entries.sort_unstable_by_key(|e| (e.0, e.1));
        let mut col_ptr = vec![0; nz + 1];
        let mut row_idx = Vec::with_capacity(entries.len());
        let mut values = Vec::with_capacity(entries.len());
        let mut position = vec![0; ids];
        let mut last = None;
        for &(c, r, id, v) in &entries {
            // A repeated key puts two coefficients on one entry: they share its slot.
            if last != Some((c, r)) {
                row_idx.push(r);
                values.push(v);
                col_ptr[c + 1] += 1;
                last = Some((c, r));
            }
            if id != usize::MAX {
                position[id] = row_idx.len() - 1;
            }
        }
        for c in 0..nz {
            col_ptr[c + 1] += col_ptr[c];
        }
        for s in &mut slots {
            s.iter_mut().for_each(|id| *id = position[*id]);
        }
        let a = CscMatrix::new(rows, nz, col_ptr, row_idx, values);
        let mut p_col_ptr = h_col_ptr.to_vec();
        let end = *p_col_ptr.last().unwrap_or(&0);
        p_col_ptr.resize(nz + 1, end);
        let p = CscMatrix::new(
            nz,
            nz,
            p_col_ptr,
            h_row_idx.to_vec(),
            vec![0.0; h_row_idx.len()],
        );
        let mut cones = Vec::new();
        if me > 0 {
            cones.push(SupportedConeT::ZeroConeT(me));
        }
        cones.push(SupportedConeT::NonnegativeConeT(rows - me));
        QpModel {
            n,
            me,
            h_col_ptr: h_col_ptr.to_vec(),
            h_row_idx: h_row_idx.to_vec(),
            p,
            q: vec![0.0; nz],
            a,
            b: vec![0.0; rows],
            slots,
            cones,
            solver: None,
        }
    }

    /// Equality row `k`: `value + coefficients · Δ = 0` wanted (coefficients in the
    /// order of the row's columns).
    pub fn set_equality(&mut self, k: usize, coefficients: &[f64], value: f64) {
        self.set_row(k, coefficients, 1.0);
        self.b[k] = -value;
    }

    /// Inequality row `k`: `value + coefficients · Δ ≥ 0` wanted.
    pub fn set_inequality(&mut self, k: usize, coefficients: &[f64], value: f64) {
        self.set_row(self.me + k, coefficients, -1.0);
        self.b[self.me + k] = value;
    }

    /// Relax inequality row `k` to `0 ≥ −1` (a sphere out of reach of this subproblem).
    pub fn relax_inequality(&mut self, k: usize) {
        self.set_row(self.me + k, &[], 0.0);
        self.b[self.me + k] = 1.0;
    }

    fn set_row(&mut self, r: usize, coefficients: &[f64], sign: f64) {
        for &s in &self.slots[r] {
            self.a.nzval[s] = 0.0;
        }
        for (&s, v) in self.slots[r].iter().zip(coefficients) {
            self.a.nzval[s] += sign * v;
        }
    }

    /// Solve the subproblem with the rows set so far and `objective`.
    pub fn solve(&mut self, objective: &Objective<'_>) -> Result<Step, QpFailure> {
        let n = self.n;
        self.p
            .nzval
            .copy_from_slice(objective.subproblem.map_or(objective.h_values, |s| s.0));
        if objective.damping > 0.0 {
            for &s in objective.diagonal_slots {
                let v = objective.h_values[s];
                self.p.nzval[s] += objective.damping * v.max(objective.floor);
            }
        }
        self.q[..n].copy_from_slice(objective.subproblem.map_or(objective.gradient, |s| s.1));
        self.q[n..].iter_mut().for_each(|v| *v = objective.penalty);
        let solver = match self.solver.as_mut() {
            Some(s) => {
                let updated = s
                    .update_P(&self.p.nzval)
                    .and_then(|_| s.update_q(&self.q))
                    .and_then(|_| s.update_A(&self.a.nzval))
                    .and_then(|_| s.update_b(&self.b));
                updated.map_err(|e| QpFailure(format!("QP update: {e}")))?;
                s
            }
            None => {
                let settings = DefaultSettings {
                    verbose: false,
                    presolve_enable: false,
                    input_sparse_dropzeros: false,
                    max_iter: 200,
                    // Refinement doubles the cost of an interior-point iteration; the
                    // regularised LDLᵀ solves are accurate enough for steps (checked
                    // against the dense reference in tests/linear.rs).
                    iterative_refinement_enable: false,
                    ..DefaultSettings::default()
                };
                let s =
                    DefaultSolver::new(&self.p, &self.q, &self.a, &self.b, &self.cones, settings)
                        .map_err(|e| QpFailure(format!("QP setup: {e}")))?;
                self.solver.insert(s)
            }
        };
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {}
            other => return Err(QpFailure(format!("QP status {other:?}"))),
        }
        let delta = sol.x[..n].to_vec();
        let mi = self.slots.len() - self.me;
        let duals = sol.z[self.me..self.me + mi].to_vec();
        let slack_sum = sol.x[n..].iter().map(|s| s.max(0.0)).sum::<f64>();
        if delta.iter().any(|v| !v.is_finite()) {
            return Err(QpFailure("QP step is not finite".into()));
        }
        let mut quad = 0.0;
        for c in 0..n {
            for idx in self.h_col_ptr[c]..self.h_col_ptr[c + 1] {
                let r = self.h_row_idx[idx];
                let v = objective.h_values[idx] * delta[r] * delta[c];
                quad += if r == c { 0.5 * v } else { v };
            }
        }
        let lin: f64 = objective
            .gradient
            .iter()
            .zip(&delta)
            .map(|(g, d)| g * d)
            .sum();
        Ok(Step {
            model: quad + lin + objective.penalty * slack_sum,
            delta,
            slack_sum,
            duals,
        })
    }
}
