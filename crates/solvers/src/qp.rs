//! The elastic (Sℓ1) quadratic subproblem of the SQP, solved by Clarabel:
//!
//! ```text
//! min  ½ΔᵀHΔ + gᵀΔ + μ (Σ e⁺ + Σ e⁻ + Σ s)
//! s.t. h + JΔ = e⁺ − e⁻                 (equalities)
//!      c + GΔ + s ≥ ε                    (linearised clearances)
//!      e⁺, e⁻, s ≥ 0,   −ρ ≤ Δ ≤ ρ       (trust region box)
//! ```
//! The slacks make it feasible for every trust region; the penalty `μ` is that of the
//! ℓ1 merit function.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Linearised constraint rows at the current point: one sparse row per constraint, as
/// `(column, value)` pairs, and its value (`h` or `c − ε`).
#[derive(Default)]
pub struct Rows {
    /// Per row: its nonzeros.
    pub coefficients: Vec<Vec<(usize, f64)>>,
    /// Per row: the value at `Δ = 0`.
    pub values: Vec<f64>,
}

impl Rows {
    /// Remove every row.
    pub fn clear(&mut self) {
        self.coefficients.clear();
        self.values.clear();
    }
}

/// The data of one subproblem.
pub struct Subproblem<'a> {
    /// Upper triangle of `H` (CSC over the `n` step variables): column pointers.
    pub h_col_ptr: &'a [usize],
    /// Row indices of `H`.
    pub h_row_idx: &'a [usize],
    /// Values of `H`.
    pub h_values: &'a [f64],
    /// Gradient `g`.
    pub gradient: &'a [f64],
    /// Equality rows: `h + JΔ = 0` wanted.
    pub equalities: &'a Rows,
    /// Inequality rows: `(c − ε) + GΔ ≥ 0` wanted.
    pub inequalities: &'a Rows,
    /// Trust region radius `ρ`.
    pub radius: f64,
    /// ℓ1 penalty `μ`.
    pub penalty: f64,
}

/// The subproblem's solution.
pub struct Step {
    /// `Δ`.
    pub delta: Vec<f64>,
    /// Sum of the slacks (the linearised ℓ1 violation at `Δ`).
    pub slack_sum: f64,
    /// The model value `½ΔᵀHΔ + gᵀΔ + μ Σ slacks`.
    pub model: f64,
}

/// Outcome of a subproblem that Clarabel could not solve.
pub struct QpFailure(pub String);

/// Solve one subproblem.
pub fn solve(sp: &Subproblem<'_>) -> Result<Step, QpFailure> {
    let n = sp.gradient.len();
    let me = sp.equalities.values.len();
    let mi = sp.inequalities.values.len();
    let nz = n + 2 * me + mi;
    // P: H in the top-left corner, zero columns for the slacks.
    let mut colptr = sp.h_col_ptr.to_vec();
    let last = *colptr.last().unwrap_or(&0);
    colptr.resize(nz + 1, last);
    let p = CscMatrix::new(nz, nz, colptr, sp.h_row_idx.to_vec(), sp.h_values.to_vec());
    let mut q = sp.gradient.to_vec();
    q.resize(nz, sp.penalty);

    let (mut ri, mut ci, mut vi) = (Vec::new(), Vec::new(), Vec::new());
    let mut b = Vec::with_capacity(me + 2 * mi + 2 * me + 2 * n);
    let mut row = 0;
    for (k, coeffs) in sp.equalities.coefficients.iter().enumerate() {
        for &(c, v) in coeffs {
            ri.push(row);
            ci.push(c);
            vi.push(v);
        }
        ri.extend([row, row]);
        ci.extend([n + k, n + me + k]);
        vi.extend([-1.0, 1.0]);
        b.push(-sp.equalities.values[k]);
        row += 1;
    }
    for (k, coeffs) in sp.inequalities.coefficients.iter().enumerate() {
        for &(c, v) in coeffs {
            ri.push(row);
            ci.push(c);
            vi.push(-v);
        }
        ri.push(row);
        ci.push(n + 2 * me + k);
        vi.push(-1.0);
        b.push(sp.inequalities.values[k]);
        row += 1;
    }
    for k in 0..2 * me + mi {
        ri.push(row);
        ci.push(n + k);
        vi.push(-1.0);
        b.push(0.0);
        row += 1;
    }
    for sign in [1.0, -1.0] {
        for k in 0..n {
            ri.push(row);
            ci.push(k);
            vi.push(sign);
            b.push(sp.radius);
            row += 1;
        }
    }
    let a = CscMatrix::new_from_triplets(row, nz, ri, ci, vi);
    let mut cones = Vec::new();
    if me > 0 {
        cones.push(SupportedConeT::ZeroConeT(me));
    }
    cones.push(SupportedConeT::NonnegativeConeT(row - me));
    let settings = DefaultSettings {
        verbose: false,
        presolve_enable: false,
        input_sparse_dropzeros: false,
        max_iter: 200,
        ..DefaultSettings::default()
    };
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings)
        .map_err(|e| QpFailure(format!("QP setup: {e}")))?;
    solver.solve();
    let sol = &solver.solution;
    match sol.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        other => return Err(QpFailure(format!("QP status {other:?}"))),
    }
    let delta = sol.x[..n].to_vec();
    let slack_sum = sol.x[n..].iter().map(|s| s.max(0.0)).sum::<f64>();
    if delta.iter().any(|v| !v.is_finite()) {
        return Err(QpFailure("QP step is not finite".into()));
    }
    let mut quad = 0.0;
    for c in 0..n {
        for idx in sp.h_col_ptr[c]..sp.h_col_ptr[c + 1] {
            let r = sp.h_row_idx[idx];
            let v = sp.h_values[idx] * delta[r] * delta[c];
            quad += if r == c { 0.5 * v } else { v };
        }
    }
    let lin: f64 = sp.gradient.iter().zip(&delta).map(|(g, d)| g * d).sum();
    Ok(Step {
        model: quad + lin + sp.penalty * slack_sum,
        delta,
        slack_sum,
    })
}
