//! [`NormalEquations`]: the Gauss-Newton system `(JᵀJ + λ D) Δ = −Jᵀr` in sparse form.
//! The pattern (upper triangle, state blocks) and its symbolic Cholesky analysis are
//! made once per problem; each iteration only refills values through a precomputed slot
//! map and runs faer's numeric factorisation into reused buffers.

use clamp_api::{Error, FactorGraph, Result};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::{Pair, SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};

use crate::linearize::Linearization;

/// One block `(key a, key b)` of a factor with `a ≤ b` in state order: for every column
/// `c` of the block, the value slot of its first row.
struct BlockSlots {
    /// Position of the row key among the factor's keys.
    row_key: usize,
    /// Position of the column key among the factor's keys.
    col_key: usize,
    /// Whether this is a diagonal block (only its upper triangle is stored).
    diagonal: bool,
    /// Slot of entry `(row_block_start, col_block_start + c)` for each `c`.
    col_start: Vec<usize>,
}

/// The sparse normal equations of a subset of a graph's factors.
pub struct NormalEquations {
    n: usize,
    d: usize,
    mask: Vec<bool>,
    pattern: SymbolicSparseColMat<usize>,
    blocks: Vec<Vec<BlockSlots>>,
    diag_slots: Vec<usize>,
    /// Assembled `JᵀJ` (upper triangle, CSC values).
    values: Vec<f64>,
    /// Assembled gradient `Jᵀr`.
    gradient: Vec<f64>,
    damped: Vec<f64>,
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    mem: MemBuffer,
    scratch: faer::Mat<f64>,
}

impl NormalEquations {
    /// The pattern and symbolic analysis for the factors of `graph` selected by `mask`.
    pub fn new(graph: &FactorGraph, mask: Vec<bool>) -> Result<Self> {
        let d = graph.state_dim;
        let n = d * graph.num_states;
        let mut idx: Vec<Pair<usize, usize>> = Vec::new();
        for i in 0..n {
            idx.push(Pair { row: i, col: i });
        }
        for (f, on) in graph.factors.iter().zip(&mask) {
            if !on {
                continue;
            }
            for &ka in f.keys() {
                for &kb in f.keys() {
                    if ka <= kb {
                        for c in 0..d {
                            let rows = if ka == kb { c + 1 } else { d };
                            for r in 0..rows {
                                idx.push(Pair {
                                    row: ka * d + r,
                                    col: kb * d + c,
                                });
                            }
                        }
                    }
                }
            }
        }
        let (pattern, _argsort) = SymbolicSparseColMat::try_new_from_indices(n, n, &idx)
            .map_err(|e| Error::Numerical(format!("sparse pattern: {e:?}")))?;
        let slot = |row: usize, col: usize| -> usize {
            let start = pattern.col_ptr()[col];
            let rows = &pattern.row_idx()[start..pattern.col_ptr()[col + 1]];
            start + rows.binary_search(&row).expect("entry is in the pattern")
        };
        let mut blocks = Vec::with_capacity(graph.factors.len());
        for (f, on) in graph.factors.iter().zip(&mask) {
            let mut fb = Vec::new();
            if *on {
                for (pa, &ka) in f.keys().iter().enumerate() {
                    for (pb, &kb) in f.keys().iter().enumerate() {
                        if ka <= kb && !(ka == kb && pa > pb) {
                            fb.push(BlockSlots {
                                row_key: pa,
                                col_key: pb,
                                diagonal: ka == kb,
                                col_start: (0..d).map(|c| slot(ka * d, kb * d + c)).collect(),
                            });
                        }
                    }
                }
            }
            blocks.push(fb);
        }
        let diag_slots = (0..n).map(|i| slot(i, i)).collect();
        // Factors on at most two consecutive states (the prior, the events, the hinges
        // between states) make the natural order block tridiagonal, which has no fill:
        // keep it. Anything else gets a fill-reducing AMD order.
        let banded = graph.factors.iter().zip(&mask).all(|(f, on)| {
            let k = f.keys();
            !on || k
                .iter()
                .max()
                .zip(k.iter().min())
                .is_none_or(|(a, b)| a - b <= 1)
        });
        let ordering = if banded {
            SymmetricOrdering::Identity
        } else {
            SymmetricOrdering::Amd
        };
        let symbolic = factorize_symbolic_cholesky(
            pattern.as_ref(),
            Side::Upper,
            ordering,
            CholeskySymbolicParams::default(),
        )
        .map_err(|e| Error::Numerical(format!("symbolic Cholesky: {e:?}")))?;
        let nnz = pattern.row_idx().len();
        let req = StackReq::any_of(&[
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
            symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
        ]);
        let mem = MemBuffer::try_new(req)
            .map_err(|_| Error::Numerical("out of memory for the Cholesky scratch".into()))?;
        Ok(NormalEquations {
            n,
            d,
            mask,
            l_values: vec![0.0; symbolic.len_val()],
            symbolic,
            pattern,
            blocks,
            diag_slots,
            values: vec![0.0; nnz],
            gradient: vec![0.0; n],
            damped: vec![0.0; nnz],
            mem,
            scratch: faer::Mat::zeros(n, 1),
        })
    }

    /// Number of unknowns `D (N+1)`.
    pub fn size(&self) -> usize {
        self.n
    }

    /// Which factors take part.
    pub fn mask(&self) -> &[bool] {
        &self.mask
    }

    /// The sparsity pattern (upper triangle, CSC): column pointers and row indices.
    pub fn pattern(&self) -> (&[usize], &[usize]) {
        (self.pattern.col_ptr(), self.pattern.row_idx())
    }

    /// Assembled `JᵀJ` values (upper triangle, in the order of [`Self::pattern`]).
    pub fn hessian_values(&self) -> &[f64] {
        &self.values
    }

    /// Assembled gradient `Jᵀr`.
    pub fn gradient(&self) -> &[f64] {
        &self.gradient
    }

    /// Refill `JᵀJ` and `Jᵀr` from a linearisation (whitened, with Jacobians).
    pub fn assemble(&mut self, graph: &FactorGraph, lin: &Linearization) {
        let d = self.d;
        self.values.iter_mut().for_each(|v| *v = 0.0);
        self.gradient.iter_mut().for_each(|v| *v = 0.0);
        for (k, f) in graph.factors.iter().enumerate() {
            if !self.mask[k] {
                continue;
            }
            let jac = &lin.jacobians[k];
            let r = &lin.residuals[k];
            // An inactive factor (a hinge far from every obstacle) adds nothing.
            if r.iter().all(|v| *v == 0.0) && jac.iter().all(|j| j.iter().all(|v| *v == 0.0)) {
                continue;
            }
            let m = f.dim();
            for (p, &key) in f.keys().iter().enumerate() {
                let j = &jac[p];
                let g = &mut self.gradient[key * d..(key + 1) * d];
                for (c, gc) in g.iter_mut().enumerate() {
                    let col = j.column(c);
                    *gc += (0..m).map(|i| col[i] * r[i]).sum::<f64>();
                }
            }
            for b in &self.blocks[k] {
                let ja = &jac[b.row_key];
                let jb = &jac[b.col_key];
                for c in 0..d {
                    let cb = jb.column(c);
                    let rows = if b.diagonal { c + 1 } else { d };
                    let base = b.col_start[c];
                    for rr in 0..rows {
                        let ca = ja.column(rr);
                        self.values[base + rr] += ca.dot(&cb);
                    }
                }
            }
        }
    }

    /// Factor `JᵀJ + λ · diag(max(JᵀJ_ii, floor))` (Marquardt damping; `λ = 0`: plain
    /// Gauss-Newton). Returns `false` when it is not numerically positive definite.
    pub fn factor(&mut self, lambda: f64, floor: f64) -> bool {
        self.damped.copy_from_slice(&self.values);
        if lambda > 0.0 {
            for &s in &self.diag_slots {
                self.damped[s] += lambda * self.values[s].max(floor);
            }
        }
        let a = SparseColMatRef::new(self.pattern.as_ref(), &self.damped);
        self.symbolic
            .factorize_numeric_llt(
                &mut self.l_values,
                a,
                Side::Upper,
                LltRegularization::default(),
                Par::Seq,
                MemStack::new(&mut self.mem),
                Default::default(),
            )
            .is_ok()
    }

    /// Solve the last factored system for the step `Δ = −(H + λD)⁻¹ Jᵀr` into `step`.
    pub fn solve_step(&mut self, step: &mut [f64]) {
        for (i, g) in self.gradient.iter().enumerate() {
            self.scratch[(i, 0)] = -g;
        }
        self.solve_in_place();
        for (i, s) in step.iter_mut().enumerate() {
            *s = self.scratch[(i, 0)];
        }
    }

    fn solve_in_place(&mut self) {
        let llt = faer::sparse::linalg::cholesky::LltRef::new(&self.symbolic, &self.l_values);
        let rhs: MatMut<'_, f64> = self.scratch.as_mut();
        llt.solve_in_place_with_conj(Conj::No, rhs, Par::Seq, MemStack::new(&mut self.mem));
    }
}
