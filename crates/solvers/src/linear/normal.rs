//! [`NormalEquations`]: the Gauss-Newton system `(JᵀJ + λ D) Δ = −Jᵀr` in sparse form.
//! The pattern (upper triangle, state blocks) and its symbolic Cholesky analysis are
//! made once per problem; each iteration only refills values through a precomputed slot
//! map and runs faer's numeric factorisation into reused buffers. The blocks of the affine
//! factors are constant: they are summed once, on the first assembly, and copied after.

use clamp_api::{Error, FactorGraph, Result};
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMat};
use faer::{Conj, MatMut, Par, Side};

use super::banded::BlockTridiagonal;
use crate::linearize::Linearization;
use crate::memory::require_graph;

/// One block `(key a, key b)` of a factor with `a ≤ b` in state order: column `c` of the
/// block starts at value slot `col_ptr[first_col + c] + offset`.
struct BlockSlots {
    /// Position of the row key among the factor's keys.
    row_key: usize,
    /// Position of the column key among the factor's keys.
    col_key: usize,
    /// Whether this is a diagonal block (only its upper triangle is stored).
    diagonal: bool,
    /// First matrix column of the block (`b · D`).
    first_col: usize,
    /// Offset of the block's rows within each of its columns (`D ·` its position among
    /// the blocks of state `b`'s columns).
    offset: usize,
}

/// The sparse normal equations of a subset of a graph's factors.
pub struct NormalEquations {
    n: usize,
    d: usize,
    mask: Vec<bool>,
    /// Whether each factor is affine (its blocks are summed once, into `base`).
    linear: Vec<bool>,
    pattern: SymbolicSparseColMat<usize>,
    /// The blocks of every factor, flat; factor `k`'s are `blocks[block_range[k]..]`.
    blocks: Vec<BlockSlots>,
    block_range: Vec<std::ops::Range<usize>>,
    diag_slots: Vec<usize>,
    /// `JᵀJ` of the selected affine factors, once the first assembly has made it.
    base: Option<Vec<f64>>,
    /// Assembled `JᵀJ` (upper triangle, CSC values).
    values: Vec<f64>,
    /// Assembled gradient `Jᵀr`.
    gradient: Vec<f64>,
    /// The undamped diagonal while [`Self::factor`] runs.
    saved_diagonal: Vec<f64>,
    cholesky: Cholesky,
    /// The damping metric `D` of `λ D` when set ([`Self::set_damping_metric`]);
    /// `None`: Marquardt's `max(diag JᵀJ, floor)`.
    metric: Option<Vec<f64>>,
}

/// The factorisation: a block-tridiagonal kernel when every factor touches at most two
/// consecutive states, faer's sparse Cholesky (AMD order) otherwise.
enum Cholesky {
    Banded(BlockTridiagonal),
    Sparse {
        symbolic: Box<SymbolicCholesky<usize>>,
        l_values: Vec<f64>,
        mem: MemBuffer,
        scratch: faer::Mat<f64>,
    },
}

/// `aᵀb` of two equal-length slices, in two interleaved sums (the dots are short: a
/// factor's dimension).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (mut s0, mut s1) = (0.0, 0.0);
    let (a2, b2) = (a.chunks_exact(2), b.chunks_exact(2));
    let tail = a2
        .remainder()
        .iter()
        .zip(b2.remainder())
        .map(|(x, y)| x * y)
        .sum::<f64>();
    for (x, y) in a2.zip(b2) {
        s0 += x[0] * y[0];
        s1 += x[1] * y[1];
    }
    s0 + s1 + tail
}

/// The upper-triangular block pattern: for every state `b`, the states `a ≤ b` that
/// share a selected factor with it, ascending (`b` itself last).
fn block_columns(graph: &FactorGraph, mask: &[bool]) -> Vec<Vec<usize>> {
    let mut cols: Vec<Vec<usize>> = (0..graph.num_states).map(|b| vec![b]).collect();
    for (f, on) in graph.factors.iter().zip(mask) {
        if !on {
            continue;
        }
        for &ka in f.keys() {
            for &kb in f.keys() {
                if ka < kb {
                    cols[kb].push(ka);
                }
            }
        }
    }
    for c in &mut cols {
        c.sort_unstable();
        c.dedup();
    }
    cols
}

impl NormalEquations {
    /// The pattern and symbolic analysis for the factors of `graph` selected by `mask`.
    /// A graph above the memory budget ([`crate::memory`]) is refused first.
    pub fn new(graph: &FactorGraph, mask: Vec<bool>) -> Result<Self> {
        require_graph(graph, &|_| false)?;
        let d = graph.state_dim;
        let n = d * graph.num_states;
        let cols = block_columns(graph, &mask);
        // Column `b d + c` holds `d` rows of every block above the diagonal, then rows
        // `b d ..= b d + c` of the diagonal block.
        let mut col_ptr = Vec::with_capacity(n + 1);
        let mut row_idx = Vec::new();
        col_ptr.push(0);
        for (b, above) in cols.iter().enumerate() {
            for c in 0..d {
                for &a in &above[..above.len() - 1] {
                    row_idx.extend(a * d..(a + 1) * d);
                }
                row_idx.extend(b * d..=b * d + c);
                col_ptr.push(row_idx.len());
            }
        }
        let mut blocks = Vec::new();
        let mut block_range = Vec::with_capacity(graph.factors.len());
        for (f, on) in graph.factors.iter().zip(&mask) {
            let first = blocks.len();
            if *on {
                for (pa, &ka) in f.keys().iter().enumerate() {
                    for (pb, &kb) in f.keys().iter().enumerate() {
                        // A repeated key contributes both cross products to its diagonal.
                        if ka <= kb {
                            let pos = cols[kb]
                                .binary_search(&ka)
                                .expect("block is in the pattern");
                            blocks.push(BlockSlots {
                                row_key: pa,
                                col_key: pb,
                                diagonal: ka == kb,
                                first_col: kb * d,
                                offset: pos * d,
                            });
                        }
                    }
                }
            }
            block_range.push(first..blocks.len());
        }
        let diag_slots = (0..n).map(|i| col_ptr[i + 1] - 1).collect();
        // Factors on at most two consecutive states (the prior, the events, the hinges
        // between states) make the matrix block tridiagonal, which has no fill in the
        // natural order: a dense-block kernel factors it with no symbolic analysis.
        // Anything else goes to faer with a fill-reducing AMD order.
        let banded = cols
            .iter()
            .enumerate()
            .all(|(b, above)| above.first().is_some_and(|&a| b - a <= 1));
        let nnz = row_idx.len();
        let pattern = SymbolicSparseColMat::new_checked(n, n, col_ptr, None, row_idx);
        let cholesky = if banded {
            Cholesky::Banded(BlockTridiagonal::new(
                d,
                cols.iter().map(|c| c.len() == 2).collect(),
            ))
        } else {
            let symbolic = factorize_symbolic_cholesky(
                pattern.as_ref(),
                Side::Upper,
                SymmetricOrdering::Amd,
                CholeskySymbolicParams::default(),
            )
            .map_err(|e| Error::Numerical(format!("symbolic Cholesky: {e:?}")))?;
            let req = StackReq::any_of(&[
                symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
                symbolic.solve_in_place_scratch::<f64>(1, Par::Seq),
            ]);
            let mem = MemBuffer::try_new(req)
                .map_err(|_| Error::Numerical("out of memory for the Cholesky scratch".into()))?;
            Cholesky::Sparse {
                l_values: vec![0.0; symbolic.len_val()],
                symbolic: Box::new(symbolic),
                mem,
                scratch: faer::Mat::zeros(n, 1),
            }
        };
        Ok(NormalEquations {
            n,
            d,
            linear: graph
                .factors
                .iter()
                .map(|f| f.structure().is_affine())
                .collect(),
            mask,
            cholesky,
            pattern,
            blocks,
            block_range,
            diag_slots,
            base: None,
            values: vec![0.0; nnz],
            gradient: vec![0.0; n],
            saved_diagonal: vec![0.0; n],
            metric: None,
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

    /// The diagonal of the assembled `JᵀJ`, one entry per unknown.
    pub fn diagonal(&self) -> impl Iterator<Item = f64> + '_ {
        self.diag_slots.iter().map(|&k| self.values[k])
    }

    /// The model decrease `−gᵀs − ½ sᵀ JᵀJ s` of the Gauss-Newton model at the last
    /// assembly for any step `s`.
    pub fn model_decrease(&self, step: &[f64]) -> f64 {
        -self.directional_derivative(step) - 0.5 * self.quadratic_form(step, 0.0, 0.0)
    }

    /// `vᵀ (JᵀJ + λ D) v` of the last assembly, `D` the damping metric of
    /// [`Self::factor`].
    pub fn quadratic_form(&self, v: &[f64], lambda: f64, floor: f64) -> f64 {
        let (col_ptr, row_idx) = (self.pattern.col_ptr(), self.pattern.row_idx());
        let mut quad = 0.0;
        for (j, &vj) in v.iter().enumerate() {
            let range = col_ptr[j]..col_ptr[j + 1];
            for (&i, &h) in row_idx[range.clone()].iter().zip(&self.values[range]) {
                let x = h * v[i] * vj;
                quad += if i == j { x } else { 2.0 * x };
            }
        }
        if lambda > 0.0 {
            quad += lambda * self.damped_norm(v, floor);
        }
        quad
    }

    /// `vᵀ D v` with the damping metric `D` of [`Self::factor`].
    pub(crate) fn damped_norm(&self, v: &[f64], floor: f64) -> f64 {
        match &self.metric {
            Some(metric) => metric.iter().zip(v).map(|(m, x)| m * x * x).sum(),
            None => self
                .diag_slots
                .iter()
                .zip(v)
                .map(|(&k, x)| self.values[k].max(floor) * x * x)
                .sum(),
        }
    }

    /// Damp with `λ · metric` from now on instead of Marquardt's diagonal (`None`:
    /// back to Marquardt). `metric` holds one positive entry per unknown.
    pub(crate) fn set_damping_metric(&mut self, metric: Option<Vec<f64>>) {
        self.metric = metric;
    }

    /// The diagonal of `(JᵀJ)⁻¹` of the affine factors alone (from the first assembly
    /// on), when the matrix is block tridiagonal and positive definite: the marginal
    /// variances of the unknowns under the prior and the quadratic events. The next
    /// [`Self::factor`] replaces the factorisation it leaves.
    pub(crate) fn affine_variances(&mut self) -> Option<Vec<f64>> {
        let base = self.base.as_ref()?;
        let Cholesky::Banded(bt) = &mut self.cholesky else {
            return None;
        };
        if !bt.factor(self.pattern.col_ptr(), base, 0.0, 0.0) {
            return None;
        }
        let mut out = vec![0.0; self.n];
        bt.inverse_diagonal(&mut out);
        out.iter().all(|v| v.is_finite() && *v > 0.0).then_some(out)
    }

    /// Slots of the diagonal entries in [`Self::hessian_values`], one per unknown.
    pub fn diagonal_slots(&self) -> &[usize] {
        &self.diag_slots
    }

    /// Add factor `k`'s blocks `Jₐᵀ J_b`, times `scale`, into `values`, over all its
    /// rows or only `rows`; `jac` holds its `m × d` Jacobian blocks, one per key
    /// ([`Linearization::jacobians`]).
    #[allow(clippy::too_many_arguments)]
    fn add_blocks(
        blocks: &[BlockSlots],
        col_ptr: &[usize],
        jac: &[f64],
        m: usize,
        rows: Option<&[usize]>,
        d: usize,
        scale: f64,
        values: &mut [f64],
    ) {
        let size = m * d;
        for b in blocks {
            let ja = &jac[b.row_key * size..(b.row_key + 1) * size];
            let jb = &jac[b.col_key * size..(b.col_key + 1) * size];
            for (c, cb) in jb.chunks_exact(m).enumerate() {
                let len = if b.diagonal { c + 1 } else { d };
                let start = col_ptr[b.first_col + c] + b.offset;
                let out = &mut values[start..start + len];
                let pairs = out.iter_mut().zip(ja.chunks_exact(m));
                match rows {
                    None => pairs.for_each(|(v, ca)| *v += scale * dot(ca, cb)),
                    Some(rows) => pairs.for_each(|(v, ca)| {
                        *v += scale * rows.iter().map(|&i| ca[i] * cb[i]).sum::<f64>()
                    }),
                }
            }
        }
    }

    /// Move the assembly from one piece of the hinges' one-sided model to the next for
    /// factor `k`: add the rows `on` of its arguments ([`Linearization::arguments`]) and
    /// take out the rows `off`.
    pub(crate) fn switch_rows(
        &mut self,
        graph: &FactorGraph,
        lin: &Linearization,
        k: usize,
        on: &[usize],
        off: &[usize],
    ) {
        let Some(arguments) = lin.arguments(k) else {
            return;
        };
        let (d, jac, m) = (self.d, lin.jacobians(k), arguments.len());
        let blocks = &self.blocks[self.block_range[k].clone()];
        let col_ptr = self.pattern.col_ptr();
        let keys = graph.factors[k].keys();
        for (rows, scale) in [(on, 1.0), (off, -1.0)] {
            if !rows.is_empty() {
                Self::add_blocks(
                    blocks,
                    col_ptr,
                    jac,
                    m,
                    Some(rows),
                    d,
                    scale,
                    &mut self.values,
                );
                Self::add_gradient(
                    keys,
                    jac,
                    arguments,
                    Some(rows),
                    d,
                    scale,
                    &mut self.gradient,
                );
            }
        }
    }

    /// Refill `JᵀJ` and `Jᵀr` from a linearisation (whitened, with Jacobians). The
    /// affine factors' blocks are taken from the first call (their Jacobians are
    /// constant); their gradients, like everything else, from `lin`.
    pub fn assemble(&mut self, graph: &FactorGraph, lin: &Linearization) {
        let d = self.d;
        if self.base.is_none() {
            let mut base = vec![0.0; self.values.len()];
            for k in 0..graph.factors.len() {
                if self.mask[k] && self.linear[k] {
                    let blocks = &self.blocks[self.block_range[k].clone()];
                    let col_ptr = self.pattern.col_ptr();
                    let m = graph.factors[k].dim();
                    Self::add_blocks(
                        blocks,
                        col_ptr,
                        lin.jacobians(k),
                        m,
                        None,
                        d,
                        1.0,
                        &mut base,
                    );
                }
            }
            self.base = Some(base);
        }
        if let Some(base) = &self.base {
            self.values.copy_from_slice(base);
        }
        self.gradient.iter_mut().for_each(|v| *v = 0.0);
        for (k, f) in graph.factors.iter().enumerate() {
            if !self.mask[k] {
                continue;
            }
            let (jac, r) = (lin.jacobians(k), lin.residual(k));
            let m = r.len();
            let blocks = &self.blocks[self.block_range[k].clone()];
            let col_ptr = self.pattern.col_ptr();
            if let Some(rows) = lin.active_rows(k) {
                // Only the active rows of a hinge (the others are zero).
                if !rows.is_empty() {
                    Self::add_blocks(
                        blocks,
                        col_ptr,
                        jac,
                        m,
                        Some(rows),
                        d,
                        1.0,
                        &mut self.values,
                    );
                }
            } else if !self.linear[k]
                && (r.iter().any(|v| *v != 0.0) || jac.iter().any(|v| *v != 0.0))
            {
                Self::add_blocks(blocks, col_ptr, jac, m, None, d, 1.0, &mut self.values);
            }
            Self::add_gradient(
                f.keys(),
                jac,
                r,
                lin.active_rows(k),
                d,
                1.0,
                &mut self.gradient,
            );
        }
    }

    /// Add `Jᵀ r` of one factor (Jacobians `jac`, one `dim × d` block per key; over all
    /// rows or only `rows`) into `out`.
    fn add_gradient(
        keys: &[usize],
        jac: &[f64],
        r: &[f64],
        rows: Option<&[usize]>,
        d: usize,
        scale: f64,
        out: &mut [f64],
    ) {
        let nothing = match rows {
            Some(rows) => rows.is_empty(),
            None => r.iter().all(|v| *v == 0.0),
        };
        if nothing {
            return;
        }
        let m = r.len();
        for (j, &key) in jac.chunks_exact(m * d).zip(keys) {
            let pairs = out[key * d..(key + 1) * d]
                .iter_mut()
                .zip(j.chunks_exact(m));
            match rows {
                Some(rows) => pairs.for_each(|(gc, col)| {
                    *gc += scale * rows.iter().map(|&i| col[i] * r[i]).sum::<f64>()
                }),
                None => pairs.for_each(|(gc, col)| *gc += scale * dot(col, r)),
            }
        }
    }

    /// `Jᵀ v` for per-factor vectors `v` (one per factor, of its dimension) with the
    /// Jacobians of `lin`, over the factors this system holds; rows a hinge has
    /// inactive at `lin` are left out, as in the assembled gradient.
    pub fn transpose_times(
        &self,
        graph: &FactorGraph,
        lin: &Linearization,
        v: &[Vec<f64>],
        out: &mut [f64],
    ) {
        out.iter_mut().for_each(|o| *o = 0.0);
        for (k, f) in graph.factors.iter().enumerate() {
            if self.mask[k] {
                let rows = lin.active_rows(k);
                Self::add_gradient(f.keys(), lin.jacobians(k), &v[k], rows, self.d, 1.0, out);
            }
        }
    }

    /// Factor `JᵀJ + λ D`, `D` the damping metric when one is set
    /// (`set_damping_metric`), else `diag(max(JᵀJ_ii, floor))`
    /// (Marquardt damping; `λ = 0`: plain
    /// Gauss-Newton). Returns `false` when it is not numerically positive definite.
    pub fn factor(&mut self, lambda: f64, floor: f64) -> bool {
        let metric = if lambda > 0.0 {
            self.metric.take()
        } else {
            None
        };
        if let Some(metric) = metric {
            // λ D on the diagonal, restored exactly afterwards (the undamped factorisation
            // below does not use the saved diagonal).
            for ((saved, &k), m) in self
                .saved_diagonal
                .iter_mut()
                .zip(&self.diag_slots)
                .zip(&metric)
            {
                *saved = self.values[k];
                self.values[k] += lambda * m;
            }
            let ok = self.factor(0.0, floor);
            for (saved, &k) in self.saved_diagonal.iter().zip(&self.diag_slots) {
                self.values[k] = *saved;
            }
            self.metric = Some(metric);
            return ok;
        }
        let (symbolic, l_values, mem) = match &mut self.cholesky {
            Cholesky::Banded(bt) => {
                return bt.factor(self.pattern.col_ptr(), &self.values, lambda, floor)
            }
            Cholesky::Sparse {
                symbolic,
                l_values,
                mem,
                ..
            } => (symbolic, l_values, mem),
        };
        // Damp the diagonal in place and restore it afterwards (no copy of the values).
        if lambda > 0.0 {
            for (saved, &s) in self.saved_diagonal.iter_mut().zip(&self.diag_slots) {
                *saved = self.values[s];
                self.values[s] += lambda * self.values[s].max(floor);
            }
        }
        let a = SparseColMatRef::new(self.pattern.as_ref(), &self.values);
        let ok = symbolic
            .factorize_numeric_llt(
                l_values,
                a,
                Side::Upper,
                LltRegularization::default(),
                Par::Seq,
                MemStack::new(mem),
                Default::default(),
            )
            .is_ok();
        if lambda > 0.0 {
            for (saved, &s) in self.saved_diagonal.iter().zip(&self.diag_slots) {
                self.values[s] = *saved;
            }
        }
        ok
    }

    /// The decrease of the Gauss-Newton model `½‖r + JΔ‖²` that a step `Δ` solved with
    /// damping `λ` and diagonal floor `floor` predicts: `½ (−gᵀΔ + λ ΔᵀDΔ)`.
    pub fn predicted_decrease(&self, step: &[f64], lambda: f64, floor: f64) -> f64 {
        let g_step: f64 = self.gradient.iter().zip(step).map(|(g, s)| g * s).sum();
        let damped = if lambda > 0.0 {
            self.damped_norm(step, floor)
        } else {
            0.0
        };
        0.5 * (lambda * damped - g_step)
    }

    /// The slope `gᵀΔ` of the cost along `step` at the point of the last assembly.
    pub fn directional_derivative(&self, step: &[f64]) -> f64 {
        self.gradient.iter().zip(step).map(|(g, s)| g * s).sum()
    }

    /// Solve the last factored system for the step `Δ = −(H + λD)⁻¹ Jᵀr` into `step`.
    pub fn solve_step(&mut self, step: &mut [f64]) {
        for (s, g) in step.iter_mut().zip(&self.gradient) {
            *s = -g;
        }
        self.solve_in_place(step);
    }

    /// Solve the last factored system `(H + λD) y = rhs` in place.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        match &mut self.cholesky {
            Cholesky::Banded(bt) => bt.solve_in_place(rhs),
            Cholesky::Sparse {
                symbolic,
                l_values,
                mem,
                scratch,
            } => {
                for (i, v) in rhs.iter().enumerate() {
                    scratch[(i, 0)] = *v;
                }
                let llt = faer::sparse::linalg::cholesky::LltRef::new(symbolic, l_values);
                let m: MatMut<'_, f64> = scratch.as_mut();
                llt.solve_in_place_with_conj(Conj::No, m, Par::Seq, MemStack::new(mem));
                for (i, v) in rhs.iter_mut().enumerate() {
                    *v = scratch[(i, 0)];
                }
            }
        }
    }
}
