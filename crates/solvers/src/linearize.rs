//! [`Linearization`]: per-factor buffers for whitened residuals and Jacobians, set up once
//! per problem and reused by every iteration, and the cost `½ Σ ‖W h(x)‖²`.

use clamp_api::{FactorGraph, NoiseModel};
use nalgebra::DMatrix;

/// Whitened residuals and Jacobians of the factors of a graph at one point.
#[derive(Clone)]
pub struct Linearization {
    /// Per factor: whitened residual `W h(x)`.
    pub residuals: Vec<Vec<f64>>,
    /// Per factor, per key: whitened Jacobian `W ∂h/∂x_key` (`dim × D`).
    pub jacobians: Vec<Vec<DMatrix<f64>>>,
    /// Per factor: whether its Jacobians hold a constant (affine factor) that is already
    /// evaluated, so later evaluations skip them.
    constant: Vec<bool>,
    /// Per factor: whether its zero rows are inactive (a hinge with a row-wise noise
    /// model), and then its rows with a nonzero residual at the last evaluation.
    sparse: Vec<bool>,
    active: Vec<Vec<usize>>,
    /// Per factor: the whitened arguments `W a(x)` of its hinge rows, kept for the
    /// factors marked by [`Self::want_arguments`] that give them
    /// ([`clamp_api::FactorStructure::hinge_arguments`]); their Jacobians then hold every row's
    /// (nonzero also where the hinge is off).
    arguments: Vec<Option<Vec<f64>>>,
    wanted: Vec<bool>,
}

impl Linearization {
    /// Buffers for every factor of `graph`.
    pub fn new(graph: &FactorGraph) -> Self {
        let d = graph.state_dim;
        let residuals = graph.factors.iter().map(|f| vec![0.0; f.dim()]).collect();
        let jacobians = graph
            .factors
            .iter()
            .map(|f| vec![DMatrix::zeros(f.dim(), d); f.keys().len()])
            .collect();
        let sparse = graph
            .factors
            .iter()
            .map(|f| f.structure().is_hinge() && !matches!(f.noise(), NoiseModel::Gaussian { .. }))
            .collect();
        Linearization {
            residuals,
            jacobians,
            constant: vec![false; graph.factors.len()],
            sparse,
            active: graph.factors.iter().map(|_| Vec::new()).collect(),
            arguments: graph.factors.iter().map(|_| None).collect(),
            wanted: vec![false; graph.factors.len()],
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
        self.arguments.iter_mut().for_each(|a| *a = None);
    }

    /// The whitened hinge arguments of factor `k` at the last evaluation with
    /// Jacobians, when kept ([`Self::want_arguments`]).
    pub fn arguments(&self, k: usize) -> Option<&[f64]> {
        self.arguments[k].as_deref()
    }

    /// The rows of factor `k` that can be nonzero at the last evaluation, when the
    /// factor is a hinge ([`clamp_api::FactorStructure::is_hinge`]) with a row-wise noise
    /// model; `None`: every row.
    pub fn active_rows(&self, k: usize) -> Option<&[usize]> {
        self.sparse[k].then(|| self.active[k].as_slice())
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
        let mut cost = 0.0;
        for (k, f) in graph.factors.iter().enumerate() {
            if mask.is_some_and(|m| !m[k]) {
                continue;
            }
            let r = &mut self.residuals[k];
            if with_jacobians && !self.constant[k] {
                self.constant[k] = f.structure().is_affine();
                let j = &mut self.jacobians[k];
                let argued = self.wanted[k] && {
                    let a = self.arguments[k].get_or_insert_with(|| vec![0.0; r.len()]);
                    let given = f.structure().hinge_arguments(states, a, j);
                    if given {
                        r.iter_mut()
                            .zip(a.iter())
                            .for_each(|(ri, ai)| *ri = ai.max(0.0));
                    } else {
                        self.wanted[k] = false;
                        self.arguments[k] = None;
                    }
                    given
                };
                if !argued {
                    f.evaluate(states, r, Some(j));
                }
                if self.sparse[k] {
                    // Whiten only the rows that can be nonzero (the noise is row-wise).
                    let active = &mut self.active[k];
                    active.clear();
                    active.extend((0..r.len()).filter(|&i| r[i] != 0.0));
                    let scale = |i: usize| match f.noise() {
                        NoiseModel::Isotropic { sigma } => 1.0 / sigma,
                        NoiseModel::Diagonal { sigmas } => 1.0 / sigmas[i],
                        NoiseModel::Gaussian { .. } => unreachable!("not row-wise"),
                    };
                    if let Some(a) = self.arguments[k].as_mut().filter(|_| argued) {
                        // Every row has its argument's gradient.
                        for (i, ai) in a.iter_mut().enumerate() {
                            let w = scale(i);
                            *ai *= w;
                            for jk in j.iter_mut() {
                                jk.row_mut(i).iter_mut().for_each(|v| *v *= w);
                            }
                        }
                    } else {
                        for &i in active.iter() {
                            let w = scale(i);
                            for jk in j.iter_mut() {
                                jk.row_mut(i).iter_mut().for_each(|v| *v *= w);
                            }
                        }
                    }
                } else {
                    for jk in j.iter_mut() {
                        f.noise().whiten_jacobian(jk);
                    }
                }
            } else {
                f.evaluate(states, r, None);
            }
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
            for (jk, &key) in self.jacobians[k].iter().zip(f.keys()) {
                let s = &step[key * d..(key + 1) * d];
                let j = jk.as_slice();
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
