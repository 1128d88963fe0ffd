//! [`Linearization`]: per-factor buffers for whitened residuals and Jacobians, set up once
//! per problem and reused by every iteration, and the cost `½ Σ ‖W h(x)‖²`.

use std::sync::Arc;

use clamp_api::{FactorGraph, NoiseModel};
use nalgebra::DMatrix;

/// Whitened residuals and Jacobians of the factors of a graph at one point, in flat
/// buffers (one allocation each for all factors: a solve makes, copies and drops a few
/// of these, and per-factor buffers made that a fifth of a small solve's time). The
/// affine factors' Jacobians are constant: they are evaluated once and shared by the
/// clones (copied only if a clone evaluates them again).
#[derive(Clone)]
pub struct Linearization {
    /// State dimension `D`.
    d: usize,
    /// Factor `k`'s rows are `rows[k]..rows[k + 1]` of the residual buffers.
    rows: Vec<usize>,
    /// Factor `k`'s Jacobian blocks (one `dim × D` column-major block per key, in key
    /// order) are `jac_start[k]..jac_end[k]` of `fixed` (an affine factor) or `jac`.
    jac_start: Vec<usize>,
    jac_end: Vec<usize>,
    /// Whether factor `k` is affine (its Jacobians live in `fixed`).
    affine: Vec<bool>,
    /// Whitened residuals `W h(x)`, all factors.
    res: Vec<f64>,
    /// Whitened Jacobians `W ∂h/∂x_key` of the other factors, all keys.
    jac: Vec<f64>,
    /// Those of the affine factors, shared with clones.
    fixed: Arc<Vec<f64>>,
    /// Per factor: whether its Jacobians hold a constant (affine factor) that is already
    /// evaluated, so later evaluations skip them.
    constant: Vec<bool>,
    /// Per factor: whether its zero rows are inactive (a hinge with a row-wise noise
    /// model), and then its rows with a nonzero residual at the last evaluation
    /// (`active[rows[k]..rows[k] + active_len[k]]`).
    sparse: Vec<bool>,
    active: Vec<usize>,
    active_len: Vec<usize>,
    /// The whitened arguments `W a(x)` of the hinge rows (laid out as `res`), kept for
    /// the factors marked by [`Self::want_arguments`] that give them
    /// ([`clamp_api::FactorStructure::hinge_arguments`]; `argued`); their Jacobians then
    /// hold every row's (nonzero also where the hinge is off). Empty until first wanted.
    arguments: Vec<f64>,
    argued: Vec<bool>,
    wanted: Vec<bool>,
    /// The `Factor::evaluate` interface's per-key matrices, one set per factor shape
    /// (`dim`, number of keys), copied into `jac` after each evaluation.
    scratch: Vec<ScratchSet>,
}

/// Per-key Jacobian matrices for factors of one shape: (`dim`, number of keys).
type ScratchSet = ((usize, usize), Vec<DMatrix<f64>>);

impl Linearization {
    /// Buffers for every factor of `graph`.
    pub fn new(graph: &FactorGraph) -> Self {
        let d = graph.state_dim;
        let nf = graph.factors.len();
        let mut rows = Vec::with_capacity(nf + 1);
        let (mut jac_start, mut jac_end) = (Vec::with_capacity(nf), Vec::with_capacity(nf));
        let affine: Vec<bool> = graph
            .factors
            .iter()
            .map(|f| f.structure().is_affine())
            .collect();
        let (mut r, mut j, mut fixed) = (0, 0, 0);
        for (f, &a) in graph.factors.iter().zip(&affine) {
            rows.push(r);
            r += f.dim();
            let end = if a { &mut fixed } else { &mut j };
            jac_start.push(*end);
            *end += f.dim() * d * f.keys().len();
            jac_end.push(*end);
        }
        rows.push(r);
        let sparse = graph
            .factors
            .iter()
            .map(|f| f.structure().is_hinge() && !matches!(f.noise(), NoiseModel::Gaussian { .. }))
            .collect();
        Linearization {
            d,
            rows,
            jac_start,
            jac_end,
            affine,
            res: vec![0.0; r],
            jac: vec![0.0; j],
            fixed: Arc::new(vec![0.0; fixed]),
            constant: vec![false; nf],
            sparse,
            active: vec![0; r],
            active_len: vec![0; nf],
            arguments: Vec::new(),
            argued: vec![false; nf],
            wanted: vec![false; nf],
            scratch: Vec::new(),
        }
    }

    /// The whitened residual of factor `k` at the last evaluation.
    pub fn residual(&self, k: usize) -> &[f64] {
        &self.res[self.rows[k]..self.rows[k + 1]]
    }

    /// The whitened Jacobian of factor `k` with respect to its `p`-th key at the last
    /// evaluation with Jacobians: `dim × D`, column-major. For a hinge with a row-wise
    /// noise model only its [`Self::active_rows`] are defined (all, when its arguments
    /// are kept).
    pub fn jacobian(&self, k: usize, p: usize) -> &[f64] {
        let size = (self.rows[k + 1] - self.rows[k]) * self.d;
        &self.jacobians(k)[p * size..(p + 1) * size]
    }

    /// All of factor `k`'s Jacobian blocks, one `dim × D` column-major block per key in
    /// key order.
    pub fn jacobians(&self, k: usize) -> &[f64] {
        let range = self.jac_start[k]..self.jac_end[k];
        if self.affine[k] {
            &self.fixed[range]
        } else {
            &self.jac[range]
        }
    }

    /// Keep the hinge arguments of factor `k` from its next evaluation with Jacobians
    /// on (a hinge whose noise is row-wise; others are ignored). Returns whether it is
    /// newly marked.
    pub fn want_arguments(&mut self, k: usize) -> bool {
        let new = self.sparse[k] && !self.wanted[k];
        self.wanted[k] |= self.sparse[k];
        new
    }

    /// Keep no hinge arguments any more.
    pub fn forget_arguments(&mut self) {
        self.wanted.iter_mut().for_each(|w| *w = false);
        self.argued.iter_mut().for_each(|a| *a = false);
    }

    /// The whitened hinge arguments of factor `k` at the last evaluation with
    /// Jacobians, when kept ([`Self::want_arguments`]).
    pub fn arguments(&self, k: usize) -> Option<&[f64]> {
        self.argued[k].then(|| &self.arguments[self.rows[k]..self.rows[k + 1]])
    }

    /// The rows of factor `k` that can be nonzero at the last evaluation, when the
    /// factor is a hinge ([`clamp_api::FactorStructure::is_hinge`]) with a row-wise noise
    /// model; `None`: every row.
    pub fn active_rows(&self, k: usize) -> Option<&[usize]> {
        let start = self.rows[k];
        self.sparse[k].then(|| &self.active[start..start + self.active_len[k]])
    }

    /// Evaluate the whitened residuals (and Jacobians when `with_jacobians`) of the
    /// factors selected by `mask` (all when `None`) at `states`; returns their cost
    /// `½ Σ ‖W h‖²`. The constant Jacobians of affine factors are evaluated once.
    pub fn evaluate(
        &mut self,
        graph: &FactorGraph,
        states: &DMatrix<f64>,
        mask: Option<&[bool]>,
        with_jacobians: bool,
    ) -> f64 {
        let d = self.d;
        let mut cost = 0.0;
        for (k, f) in graph.factors.iter().enumerate() {
            if mask.is_some_and(|m| !m[k]) {
                continue;
            }
            let rows = self.rows[k]..self.rows[k + 1];
            if with_jacobians && !self.constant[k] {
                self.constant[k] = self.affine[k];
                let (m, nkeys) = (rows.len(), f.keys().len());
                let j = scratch(&mut self.scratch, m, nkeys, d);
                let r = &mut self.res[rows.clone()];
                let argued = self.wanted[k] && {
                    if self.arguments.is_empty() {
                        self.arguments = vec![0.0; self.active.len()];
                    }
                    let a = &mut self.arguments[rows.clone()];
                    let given = f.structure().hinge_arguments(states, a, j);
                    if given {
                        r.iter_mut()
                            .zip(a.iter())
                            .for_each(|(ri, ai)| *ri = ai.max(0.0));
                    } else {
                        self.wanted[k] = false;
                    }
                    given
                };
                self.argued[k] = argued;
                if !argued {
                    f.evaluate(states, r, Some(j));
                }
                if self.sparse[k] {
                    // Whiten only the rows that can be nonzero (the noise is row-wise).
                    let active = &mut self.active[rows.clone()];
                    let mut n = 0;
                    for (i, v) in r.iter().enumerate() {
                        if *v != 0.0 {
                            active[n] = i;
                            n += 1;
                        }
                    }
                    self.active_len[k] = n;
                    let scale = |i: usize| match f.noise() {
                        NoiseModel::Isotropic { sigma } => 1.0 / sigma,
                        NoiseModel::Diagonal { sigmas } => 1.0 / sigmas[i],
                        NoiseModel::Gaussian { .. } => unreachable!("not row-wise"),
                    };
                    // Row i of a column-major m × D block: entries i, i + m, ….
                    let scale_row = |j: &mut [DMatrix<f64>], i: usize, w: f64| {
                        for jk in j.iter_mut() {
                            jk.as_mut_slice()
                                .iter_mut()
                                .skip(i)
                                .step_by(m)
                                .for_each(|v| *v *= w);
                        }
                    };
                    if argued {
                        // Every row has its argument's gradient.
                        let a = &mut self.arguments[rows.clone()];
                        for (i, ai) in a.iter_mut().enumerate() {
                            let w = scale(i);
                            *ai *= w;
                            scale_row(j, i, w);
                        }
                    } else {
                        for &i in &active[..n] {
                            scale_row(j, i, scale(i));
                        }
                    }
                } else {
                    for jk in j.iter_mut() {
                        f.noise().whiten_jacobian(jk);
                    }
                }
                let range = self.jac_start[k]..self.jac_end[k];
                let out = if self.affine[k] {
                    &mut Arc::make_mut(&mut self.fixed)[range]
                } else {
                    &mut self.jac[range]
                };
                let blocks = out.chunks_exact_mut(m * d).zip(j.iter());
                if self.sparse[k] && !argued {
                    // Only the rows that can be nonzero are read: copy those (a body's
                    // hinge has a row per sphere and check, most of them off).
                    let active = &self.active[rows.start..rows.start + self.active_len[k]];
                    for (o, jk) in blocks {
                        let src = jk.as_slice();
                        for c in 0..d {
                            for &i in active {
                                o[c * m + i] = src[c * m + i];
                            }
                        }
                    }
                } else {
                    blocks.for_each(|(o, jk)| o.copy_from_slice(jk.as_slice()));
                }
            } else {
                f.evaluate(states, &mut self.res[rows.clone()], None);
            }
            let r = &mut self.res[rows];
            f.noise().whiten(r);
            cost += 0.5 * r.iter().map(|v| v * v).sum::<f64>();
        }
        cost
    }

    /// The linearised change of every factor's whitened residual along `step` (`D (N+1)`,
    /// state-major): `J_k Δ` per factor into `out` (one vector per factor, of its
    /// dimension), zero for the factors `mask` leaves out and for the rows a hinge has
    /// inactive here.
    pub fn jacobian_times(
        &self,
        graph: &FactorGraph,
        step: &[f64],
        mask: Option<&[bool]>,
        out: &mut [Vec<f64>],
    ) {
        let d = graph.state_dim;
        for (k, f) in graph.factors.iter().enumerate() {
            let o = &mut out[k];
            o.iter_mut().for_each(|v| *v = 0.0);
            if mask.is_some_and(|m| !m[k]) {
                continue;
            }
            let m = o.len();
            let rows = self.active_rows(k);
            for (p, &key) in f.keys().iter().enumerate() {
                let s = &step[key * d..(key + 1) * d];
                let j = self.jacobian(k, p);
                for (c, &sc) in s.iter().enumerate() {
                    let col = &j[c * m..(c + 1) * m];
                    match rows {
                        Some(rows) => rows.iter().for_each(|&i| o[i] += col[i] * sc),
                        None if sc != 0.0 => {
                            o.iter_mut().zip(col).for_each(|(v, a)| *v += a * sc);
                        }
                        None => {}
                    }
                }
            }
        }
    }
}

/// `dim × D` matrices, one per key, for a factor of that shape (made once per shape and
/// reused; a factor fills its Jacobians whole, as [`clamp_api::Factor::evaluate`] says).
fn scratch(pool: &mut Vec<ScratchSet>, dim: usize, keys: usize, d: usize) -> &mut [DMatrix<f64>] {
    let i = match pool.iter().position(|(shape, _)| *shape == (dim, keys)) {
        Some(i) => i,
        None => {
            pool.push(((dim, keys), vec![DMatrix::zeros(dim, d); keys]));
            pool.len() - 1
        }
    };
    &mut pool[i].1
}

/// The cost `½ Σ ‖W h(x)‖²` of every factor of `graph` at `states`, split by factor kind
/// (in order of first appearance).
pub fn cost_by_kind(graph: &FactorGraph, states: &DMatrix<f64>) -> Vec<(String, f64)> {
    let mut out: Vec<(String, f64)> = Vec::new();
    for f in &graph.factors {
        let mut r = vec![0.0; f.dim()];
        f.evaluate(states, &mut r, None);
        f.noise().whiten(&mut r);
        let c = 0.5 * r.iter().map(|v| v * v).sum::<f64>();
        match out.iter_mut().find(|(k, _)| k == f.kind()) {
            Some((_, v)) => *v += c,
            None => out.push((f.kind().to_string(), c)),
        }
    }
    out
}

/// The total cost `½ Σ ‖W h(x)‖²` of `graph` at `states`.
pub fn total_cost(graph: &FactorGraph, states: &DMatrix<f64>) -> f64 {
    cost_by_kind(graph, states).iter().map(|(_, c)| c).sum()
}
