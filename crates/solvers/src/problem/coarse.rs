//! Coarse-to-fine reproduction. On a fine grid Gauss-Newton takes more iterations (its
//! Marquardt damping holds back the path's smooth deformations ever more as `N` grows,
//! see [`crate::Damping`]) and each costs in proportion to `N`. Solving the same
//! reproduction first on every `s`-th state, under the prior's exact marginal on those
//! states and the same events ([`CoarseGrid`]), finds the path's shape for a fraction of
//! the cost; interpolated by the prior's conditional mean between those states, it starts
//! the fine solve, which is then left with local corrections (the solvers README has
//! the iteration counts of the growth bench).
//!
//! The answer is the fine problem's: the fine solve runs to its own stopping rule. It
//! is a local optimum of a non-convex problem, so it may differ from the one reached
//! from the conditional mean.

use std::sync::Arc;
use std::time::Instant;

use clamp_api::linalg::symmetrise;
use clamp_api::{
    Body, Error, FactorGraph, GaussMarkovPrior, InputKind, Likelihood, Location, MapSolver, Result,
    SignedDistance, Solution, SolveReport, Transition,
};
use nalgebra::{Cholesky, DMatrix, DVector, Dyn};
use serde::Serialize;

use super::assemble;
use super::initial::conditional_mean;

/// The first stage of a coarse-to-fine solve: the same problem on every `stride`-th
/// state of the grid (and the last), under the prior's exact marginal there, whose
/// solution, interpolated by the prior's conditional mean, started the fine solve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CoarseStage {
    /// Every `stride`-th state of the fine grid was kept.
    pub stride: usize,
    /// Number of states of the coarse grid.
    pub states: usize,
    /// Wall-clock time of the stage (s): the coarse problem's assembly, its initial
    /// guess, its solve and the interpolation onto the fine grid.
    pub seconds: f64,
    /// The coarse solve's report; `None` when the stage was skipped.
    pub report: Option<SolveReport>,
    /// Why the stage was skipped and the fine problem solved from the conditional mean
    /// instead (the coarse problem could not be built or solved).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skipped: Option<String>,
}

/// A coarse-to-fine solve's answer: the fine solution and the stage that started it.
#[derive(Debug, Clone)]
pub struct Staged {
    /// The fine problem's solution; its report's `seconds` covers the whole (initial
    /// guess, coarse stage and fine solve).
    pub solution: Solution,
    /// The coarse stage; `None` when the problem was solved directly.
    pub stage: Option<CoarseStage>,
}

/// A solve report with the coarse stage that started the solve, serialised as the
/// report with a `coarse` field (left out when the problem was solved directly).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StagedReport {
    /// The fine solve's report.
    #[serde(flatten)]
    pub solve: SolveReport,
    /// The coarse stage.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coarse: Option<CoarseStage>,
}

/// Whether and how coarsely to solve a reproduction on a coarser grid first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coarsening {
    /// Solve the fine problem directly from the conditional mean.
    Off,
    /// Coarsen grids of at least [`Coarsening::AUTO_MIN_STEPS`] steps to at most
    /// [`Coarsening::AUTO_INTERVALS`] intervals (stride `⌈N / 25⌉`); solve smaller
    /// ones directly. The default.
    #[default]
    Auto,
    /// Keep every `s`-th state (and the last); `s ≤ 1`, or a grid of fewer than `2 s`
    /// steps, solves directly.
    Stride(usize),
}

impl Coarsening {
    /// The number of intervals [`Coarsening::Auto`] aims at: coarse enough that the
    /// stage costs a fraction of one fine iteration's worth at `N ≥ 200`, fine enough
    /// that the fine solve is left with a few local corrections (the solvers README has
    /// the scan of strides that chose it).
    pub const AUTO_INTERVALS: usize = 25;

    /// The smallest grid [`Coarsening::Auto`] coarsens: below it the stage's set-up
    /// (a second graph, its conditional mean) costs more than the fine iterations it
    /// saves on problems a direct solve takes in a few iterations.
    pub const AUTO_MIN_STEPS: usize = 200;

    /// Parse `off`, `auto` or a stride (an integer ≥ 1), as given in `origin` (a flag
    /// or a file) at `location` (both named in the error).
    pub fn parse(text: &str, origin: &str, location: Location) -> Result<Self> {
        match text.trim() {
            "off" => Ok(Coarsening::Off),
            "auto" => Ok(Coarsening::Auto),
            t => match t.parse::<usize>() {
                Ok(s) if s >= 1 => Ok(Coarsening::Stride(s)),
                _ => Err(Error::input(
                    origin,
                    location,
                    InputKind::InvalidValue,
                    format!("found `{text}`, expected `off`, `auto` or a stride (an integer ≥ 1)"),
                )),
            },
        }
    }

    /// The stride to use on a grid of `steps` intervals, or `None` to solve directly.
    pub fn stride(self, steps: usize) -> Option<usize> {
        let s = match self {
            Coarsening::Off => return None,
            Coarsening::Auto if steps >= Self::AUTO_MIN_STEPS => {
                steps.div_ceil(Self::AUTO_INTERVALS)
            }
            Coarsening::Auto => return None,
            Coarsening::Stride(s) => s,
        };
        (s >= 2 && s <= steps / 2).then_some(s)
    }
}

impl std::fmt::Display for Coarsening {
    /// The form [`Coarsening::parse`] reads: `off`, `auto` or the stride.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Coarsening::Off => f.write_str("off"),
            Coarsening::Auto => f.write_str("auto"),
            Coarsening::Stride(s) => write!(f, "{s}"),
        }
    }
}

/// The prior on every `stride`-th state of a fine prior's grid (and the last): its exact
/// marginal, a Gauss-Markov chain again, whose transitions compose the fine ones (from
/// kept state `a` to `b`: `Φ = Φ_{b−1} ⋯ Φ_a`, `u` and `Q = Σ Φ Q Φᵀ` likewise, where
/// `transitions()[j]` takes state `j` to `j + 1`); and the conditional mean of the fine
/// states between, given the coarse ones.
pub struct CoarseGrid<'a> {
    fine: &'a GaussMarkovPrior,
    knots: Vec<usize>,
    coarse: GaussMarkovPrior,
    /// `D × D` blocks, column-major, one per fine state: the covariance of state `j`
    /// given the knot at or before it (zero at knots).
    given_left: Vec<f64>,
    /// The Cholesky factor of each coarse interval's composed `Q`.
    interval_cov: Vec<Cholesky<f64, Dyn>>,
}

impl<'a> CoarseGrid<'a> {
    /// The grid of every `stride`-th state of `fine` (`stride ≥ 1`, at most the number of
    /// steps). A composed covariance that is not positive definite (a prior whose `Q`
    /// are near singular) is an `Err`.
    pub fn new(fine: &'a GaussMarkovPrior, stride: usize) -> Result<Self> {
        let n = fine.steps();
        if stride == 0 || stride > n {
            return Err(Error::Numerical(format!(
                "a coarse grid of stride {stride} on {n} steps (expected 1..={n})"
            )));
        }
        let d = fine.state_dim();
        let mut knots: Vec<usize> = (0..n).step_by(stride).collect();
        knots.push(n);
        let mut given_left = vec![0.0; (n + 1) * d * d];
        let mut transitions = Vec::with_capacity(knots.len() - 1);
        let mut interval_cov = Vec::with_capacity(knots.len() - 1);
        // Column-major D × D buffers: the composed Φ and Q, and a product's scratch.
        let dd = d * d;
        let (mut phi, mut q, mut tmp) = (vec![0.0; dd], vec![0.0; dd], vec![0.0; dd]);
        let (mut u, mut tmp_v) = (vec![0.0; d], vec![0.0; d]);
        for w in knots.windows(2) {
            phi.fill(0.0);
            (0..d).for_each(|i| phi[i * (d + 1)] = 1.0);
            u.fill(0.0);
            q.fill(0.0);
            for j in w[0]..w[1] {
                let t = &fine.transitions()[j];
                let f = t.phi.as_slice();
                // Φ ← Φ_j Φ, u ← Φ_j u + u_j, Q ← Φ_j Q Φ_jᵀ + Q_j.
                mul(f, &phi, &mut tmp, d);
                std::mem::swap(&mut phi, &mut tmp);
                mul(f, &u, &mut tmp_v, d);
                for ((ui, ti), bi) in u.iter_mut().zip(&tmp_v).zip(t.u.iter()) {
                    *ui = ti + bi;
                }
                mul(f, &q, &mut tmp, d);
                mul_transposed(&tmp, f, &mut q, d);
                for (qi, ci) in q.iter_mut().zip(t.q.iter()) {
                    *qi += ci;
                }
                symmetrise(&mut q, d);
                if j + 1 < w[1] {
                    given_left[(j + 1) * dd..(j + 2) * dd].copy_from_slice(&q);
                }
            }
            let (phi, q) = (
                DMatrix::from_column_slice(d, d, &phi),
                DMatrix::from_column_slice(d, d, &q),
            );
            let chol = q.clone().cholesky().ok_or_else(|| {
                Error::Numerical(format!(
                    "the prior's covariance composed over states {}..{} is not positive \
                     definite",
                    w[0], w[1]
                ))
            })?;
            interval_cov.push(chol);
            transitions.push(Transition {
                phi,
                u: DVector::from_column_slice(&u),
                q,
            });
        }
        let coarse = GaussMarkovPrior::new(
            &format!("the prior's marginal on a coarse grid of stride {stride}"),
            fine.names().to_vec(),
            knots.iter().map(|&k| fine.times()[k]).collect(),
            fine.initial_mean().clone(),
            fine.initial_cov().clone(),
            transitions,
        )?;
        Ok(CoarseGrid {
            fine,
            knots,
            coarse,
            given_left,
            interval_cov,
        })
    }

    /// The fine states kept: `0, s, 2s, …` and the last.
    pub fn knots(&self) -> &[usize] {
        &self.knots
    }

    /// The prior's marginal on the kept states.
    pub fn prior(&self) -> &GaussMarkovPrior {
        &self.coarse
    }

    /// All fine states given the kept ones (`D × knots().len()`): the kept ones as they
    /// are, those between two kept states `a < j < b` at the prior's conditional mean
    /// `E[x_j | x_a, x_b] = m_j + P_j Φ_{b←j}ᵀ Q_{b←a}⁻¹ (x_b − m_b)`, with `m_j`, `P_j`
    /// the mean and covariance of `x_j` given `x_a` alone and
    /// `Φ_{b←j} = Φ_{b−1} ⋯ Φ_j` (0-based: `transitions()[j]` takes `j` to `j + 1`).
    pub fn interpolate(&self, coarse_states: &DMatrix<f64>) -> Result<DMatrix<f64>> {
        let d = self.fine.state_dim();
        if coarse_states.shape() != (d, self.knots.len()) {
            return Err(Error::Numerical(format!(
                "{} × {} coarse states, expected {d} × {}",
                coarse_states.nrows(),
                coarse_states.ncols(),
                self.knots.len()
            )));
        }
        let trs = self.fine.transitions();
        let mut x = DMatrix::zeros(d, self.fine.steps() + 1);
        let (mut m, mut next, mut v) = (DVector::zeros(d), DVector::zeros(d), DVector::zeros(d));
        for (c, w) in self.knots.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            // Forward: the means given x_a, written into the columns.
            m.copy_from(&coarse_states.column(c));
            for (j, t) in trs.iter().enumerate().take(b).skip(a) {
                x.set_column(j, &m);
                t.phi.mul_to(&m, &mut next);
                next += &t.u;
                std::mem::swap(&mut m, &mut next);
            }
            // Backward: v_j = Φ_{b←j}ᵀ Q_{b←a}⁻¹ (x_b − m_b), x_j += P_j v_j.
            v.copy_from(&coarse_states.column(c + 1));
            v -= &m;
            self.interval_cov[c].solve_mut(&mut v);
            x.set_column(b, &coarse_states.column(c + 1));
            for j in (a + 1..b).rev() {
                trs[j].phi.tr_mul_to(&v, &mut next);
                std::mem::swap(&mut v, &mut next);
                let p = nalgebra::DMatrixView::from_slice(
                    &self.given_left[j * d * d..(j + 1) * d * d],
                    d,
                    d,
                );
                let mut col = x.column_mut(j);
                col.gemv(1.0, &p, &v, 1.0);
            }
        }
        if x.iter().any(|v| !v.is_finite()) {
            return Err(Error::Numerical(
                "the interpolated states are not finite".into(),
            ));
        }
        Ok(x)
    }
}

/// `out = a b` for column-major `a` (`d × d`) and `b` (`d × c`, `c = b.len() / d`):
/// the transitions are small (D = 6, 14), where a general product's packing dominates.
fn mul(a: &[f64], b: &[f64], out: &mut [f64], d: usize) {
    out.fill(0.0);
    for (oc, bc) in out.chunks_exact_mut(d).zip(b.chunks_exact(d)) {
        for (ac, &bkj) in a.chunks_exact(d).zip(bc) {
            for (o, &aik) in oc.iter_mut().zip(ac) {
                *o += aik * bkj;
            }
        }
    }
}

/// `out = a bᵀ` for column-major `d × d` matrices.
fn mul_transposed(a: &[f64], b: &[f64], out: &mut [f64], d: usize) {
    out.fill(0.0);
    for (j, oc) in out.chunks_exact_mut(d).enumerate() {
        for (k, ac) in a.chunks_exact(d).enumerate() {
            let bjk = b[j + k * d];
            for (o, &aik) in oc.iter_mut().zip(ac) {
                *o += aik * bjk;
            }
        }
    }
}

/// Solve `graph` — the problem [`assemble`]d from `prior`, `sdf`, `body` and `events` —
/// with `solver`, coarse to fine as `coarsening` says: on a coarse grid first (the same
/// events on the marginal prior, from its conditional mean), then the fine problem from
/// the interpolated coarse solution. A problem without nonlinear factors, or a grid too
/// small to coarsen, is solved directly from the conditional mean, as is one whose coarse
/// stage fails (its [`CoarseStage::skipped`] says why). The fine report's `seconds` is
/// the whole: initial guess, coarse stage and fine solve.
pub fn solve(
    graph: &FactorGraph,
    prior: &GaussMarkovPrior,
    sdf: Arc<dyn SignedDistance>,
    body: Arc<dyn Body>,
    events: &[Box<dyn Likelihood>],
    solver: &dyn MapSolver,
    coarsening: Coarsening,
) -> Result<Staged> {
    let start = Instant::now();
    let stride = coarsening
        .stride(prior.steps())
        .filter(|_| graph.factors.iter().any(|f| !f.structure().is_affine()));
    let (initial, stage) = match stride {
        None => (conditional_mean(graph)?, None),
        Some(s) => match coarse_stage(prior, sdf, body, events, solver, s) {
            Ok((x, stage)) => (x, Some(stage)),
            Err(e) => (
                conditional_mean(graph)?,
                Some(CoarseStage {
                    stride: s,
                    states: prior.steps().div_ceil(s) + 1,
                    seconds: start.elapsed().as_secs_f64(),
                    report: None,
                    skipped: Some(e.to_string()),
                }),
            ),
        },
    };
    let mut solution = solver.solve(graph, &initial)?;
    solution.report.seconds = start.elapsed().as_secs_f64();
    Ok(Staged { solution, stage })
}

/// The coarse solve and its interpolation onto the fine grid.
fn coarse_stage(
    prior: &GaussMarkovPrior,
    sdf: Arc<dyn SignedDistance>,
    body: Arc<dyn Body>,
    events: &[Box<dyn Likelihood>],
    solver: &dyn MapSolver,
    stride: usize,
) -> Result<(DMatrix<f64>, CoarseStage)> {
    let start = Instant::now();
    let grid = CoarseGrid::new(prior, stride)?;
    let graph = assemble(grid.prior(), sdf, body, events)?;
    let initial = conditional_mean(&graph)?;
    let solution = solver.solve(&graph, &initial)?;
    let x = grid.interpolate(&solution.states)?;
    Ok((
        x,
        CoarseStage {
            stride,
            states: grid.knots().len(),
            seconds: start.elapsed().as_secs_f64(),
            report: Some(solution.report),
            skipped: None,
        },
    ))
}
