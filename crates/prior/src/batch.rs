//! The `batch` learner: weighted ridge regression per step (paper §IV-A, eqs. 7–8).
//!
//! For step `i` and every block of coordinates (the whole state, or one `[p; v]` axis):
//! `Φ̃* = X_{i+1} W X̃ᵀ (X̃ W X̃ᵀ + Λ)⁻¹`, `E = X_{i+1} − Φ̃* X̃`, `Q* = E W Eᵀ / z`,
//! `z = (tr(W)² − tr(WᵀW)) / tr(W)`, with `W = diag(w(x_i^k))`. The normal equations are
//! solved by Cholesky. `Λ = λ·diag(b, s_1², …)`: `b = 1` when the bias is ridged (the
//! paper's `λ‖Φ̃‖_F²`), and `s_j² = 1`, or with `ridge_relative` the data variance of input
//! `j`, which makes the estimate independent of units. Degenerate steps (module
//! [`crate::report::what`] names them in the report):
//!
//! - weak weights: a step whose weights sum to less than `min_weight` (default `1e-6`;
//!   all weights zero always counts) is fitted with uniform weights. Obstacle-hinge
//!   weights are `exp(−c²/2σ²)`, e.g. `e^-200` a few centimetres inside the danger zone:
//!   not zero, but so small that the ridge would dominate and shrink `Φ̃` to 0, so the
//!   prior's mean would collapse where every demo was near an obstacle. The first state's
//!   Gaussian falls back the same way. `min_weight = 0` falls back only when all weights
//!   are zero. Keep `min_weight` well above `λ`: with `Σw` near `λ` the ridge still shrinks
//!   the fit noticeably;
//! - `z ≤ 0` (one effective demo): `Q` from the unweighted residuals over `K − 1`;
//!   with `K = 1`, no residual spread: `Q` is the floor;
//! - normal equations that do not factor (only possible with `λ = 0`): the ridge is raised
//!   from `1e-12·tr(G)/(D+1)` by factors of 10 until they do;
//! - always: `Q` and `Σ0` raised to the variance floor ([`crate::floor`]).

#![allow(clippy::needless_range_loop)] // index loops read best in these kernels

use clamp_api::linalg::symmetrise;
use clamp_api::nalgebra::DMatrix;
use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{Error, Learned, PriorLearner, Result, Trajectory};

use crate::conjugate::{predictive_factor, qc_from, strength_into, CvPattern, DynamicsPrior};
use crate::dense::{cholesky_in_place, solve_in_place};
use crate::floor::{apply_floor_with, Floor, FloorScratch};
use crate::moments::{effective_count, Moments};
use crate::options::{
    floor_from, min_weight_from, prior_from, structure_from, weak_weights, DEFAULT_MIN_WEIGHT,
    DEFAULT_VARIANCE_FLOOR, KAPPA_PARAM, MIN_WEIGHT_PARAM, PRIOR_PARAM, STRUCTURE_PARAM,
    VARIANCE_FLOOR_ABS_PARAM, VARIANCE_FLOOR_PARAM,
};
use crate::report::{
    check_inputs, finish, initial_gaussian, report_uniform, scatter_block, what, zero_transition,
    Report,
};
use crate::scale::CoordinateScale;
use crate::structure::Structure;

/// Parameters of the batch learner.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchParams {
    /// Ridge coefficient `λ ≥ 0`; default `1e-6`.
    pub lambda: f64,
    /// Structure; default `per-axis`.
    pub structure: Structure,
    /// Ridge the bias column too (the paper's `‖Φ̃‖_F`); default `true`.
    pub ridge_on_bias: bool,
    /// Scale the ridge of each input by its data variance (unit-free); default `true`.
    pub ridge_relative: bool,
    /// Variance floor; default relative `1e-8`, absolute `0`.
    pub floor: Floor,
    /// Steps whose weights sum to less are fitted with uniform weights; default `1e-6`.
    pub min_weight: f64,
    /// The prior the fit shrinks toward: constant velocity (default, `κ` pseudo-demos;
    /// then `lambda`, `ridge_on_bias` and `ridge_relative` are unused) or the paper's
    /// ridge ([`BatchParams::paper`]).
    pub prior: DynamicsPrior,
}

impl Default for BatchParams {
    fn default() -> Self {
        BatchParams {
            lambda: 1e-6,
            structure: Structure::PerAxis,
            ridge_on_bias: true,
            ridge_relative: true,
            floor: Floor {
                relative: DEFAULT_VARIANCE_FLOOR,
                absolute: 0.0,
            },
            min_weight: DEFAULT_MIN_WEIGHT,
            prior: DynamicsPrior::default(),
        }
    }
}

impl BatchParams {
    /// The paper's learner (eqs. 7–8): the ridge toward zero dynamics, everything else
    /// default.
    pub fn paper() -> Self {
        BatchParams {
            prior: DynamicsPrior::Paper,
            ..Default::default()
        }
    }
}

/// The batch learner (module docs).
///
/// Its default structure is `per-axis`: each axis has 6 unknowns per step instead of the
/// full model's `D(D+1)` (42 for a 3-D task), so a handful of demos already determines it,
/// while the full model is rank-deficient whenever `K ≤ D+1` and then fits cross-axis
/// couplings to noise. Choose `full` when there are many demos and axes really couple.
#[derive(Debug, Clone, Default)]
pub struct BatchLearner {
    params: BatchParams,
}

/// Per-block buffers, set up once per learning run: nothing is allocated per step.
struct Work {
    /// Every demo's `x̃ = [1; x_b]` at the step, `K × q` (demo `k` at `k·q`).
    x: Vec<f64>,
    /// Every demo's `x_b⁺`, `K × p`.
    y: Vec<f64>,
    /// Every demo's weight at the step.
    wk: Vec<f64>,
    /// `w x̃` of one demo.
    wx: Vec<f64>,
    e: Vec<f64>,
    g: DMatrix<f64>,
    l: DMatrix<f64>,
    /// `X̃ W X₊ᵀ`, then solved in place to `Φ̃ᵀ` (`q × p`).
    phit: DMatrix<f64>,
    phi_tilde: DMatrix<f64>,
    s: DMatrix<f64>,
    s_plain: DMatrix<f64>,
    floor: FloorScratch,
    cv: CvWork,
}

/// The constant-velocity fit's buffers of one block.
struct CvWork {
    m0: DMatrix<f64>,
    q_cv: DMatrix<f64>,
    c_hat: DMatrix<f64>,
    lam: DMatrix<f64>,
    dm: DMatrix<f64>,
    dml: DMatrix<f64>,
    s2: Vec<f64>,
    xbar: Vec<f64>,
    /// Where `m0` and `q_cv` depend on `Δt` (built at the block's first step, with `s2`).
    pattern: Option<CvPattern>,
}

impl Work {
    fn new(p: usize, demos: usize) -> Self {
        let q = p + 1;
        Work {
            x: vec![0.0; demos * q],
            y: vec![0.0; demos * p],
            wk: vec![0.0; demos],
            wx: vec![0.0; q],
            e: vec![0.0; p],
            g: DMatrix::zeros(q, q),
            l: DMatrix::zeros(q, q),
            phit: DMatrix::zeros(q, p),
            phi_tilde: DMatrix::zeros(p, q),
            s: DMatrix::zeros(p, p),
            s_plain: DMatrix::zeros(p, p),
            floor: FloorScratch::new(p),
            cv: CvWork {
                m0: DMatrix::zeros(p, q),
                q_cv: DMatrix::zeros(p, p),
                c_hat: DMatrix::zeros(q, q),
                lam: DMatrix::zeros(q, q),
                dm: DMatrix::zeros(p, q),
                dml: DMatrix::zeros(p, q),
                s2: vec![0.0; p],
                xbar: vec![0.0; q],
                pattern: None,
            },
        }
    }
}

/// What the constant-velocity fit of every block needs besides the step's data.
struct CvContext<'a> {
    /// Number of position coordinates.
    d: usize,
    /// `Q_c` per position coordinate.
    qc: &'a [f64],
    /// Variances of every state coordinate over the whole data.
    scales: &'a [f64],
    /// `κ`.
    kappa: f64,
}

/// Add `x̃ x̃ᵀ` (lower triangle) to the column-major `q × q` moment `m`, `x̃ = [1; x_b]`
/// of length `q`; written out for the per-axis `q = 3`, where the loops' own cost is
/// most of the arithmetic.
fn add_moment(m: &mut [f64], xr: &[f64]) {
    if let ([_, x1, x2], [m00, m10, m20, _, m11, m21, _, _, m22]) = (xr, &mut *m) {
        *m00 += 1.0;
        *m10 += x1;
        *m20 += x2;
        *m11 += x1 * x1;
        *m21 += x2 * x1;
        *m22 += x2 * x2;
        return;
    }
    let q = xr.len();
    for (a, col) in m.chunks_exact_mut(q).enumerate() {
        let xa = xr[a];
        for (cb, &xb) in col[a..].iter_mut().zip(&xr[a..]) {
            *cb += xa * xb;
        }
    }
}

/// `Q_c` of the demos: per position coordinate `j`, the mean over demos and steps of
/// `(v_{i+1,j} − v_{i,j})² / Δt_i` (unweighted).
fn white_acceleration(demos: &[Trajectory]) -> Vec<f64> {
    let d = demos[0].position_dim();
    let mut sums = vec![0.0; d];
    let mut count = 0.0;
    for demo in demos {
        let t = demo.times();
        for i in 0..demo.len() - 1 {
            let (v0, v1) = (demo.velocity(i), demo.velocity(i + 1));
            let inv_dt = 1.0 / (t[i + 1] - t[i]);
            for ((s, a), b) in sums.iter_mut().zip(v0).zip(v1) {
                *s += (b - a) * (b - a) * inv_dt;
            }
            count += 1.0;
        }
    }
    qc_from(&sums, count)
}

impl BatchLearner {
    /// A batch learner with the given parameters.
    pub fn new(params: BatchParams) -> Self {
        BatchLearner { params }
    }

    /// Its parameters.
    pub fn params(&self) -> &BatchParams {
        &self.params
    }

    /// Gather block `idx` of every demo at `step` into `w.x`, `w.y`, `w.wk` and accumulate
    /// the normal equations `G = X̃ W X̃ᵀ` (lower triangle) and `X̃ W X₊ᵀ` (in `w.phit`);
    /// with `MOMENT` also the unweighted `Σ x̃ x̃ᵀ` (lower triangle, in `w.cv.c_hat`).
    fn normal_equations<const MOMENT: bool>(
        demos: &[Trajectory],
        weights: &[Vec<f64>],
        uniform: bool,
        step: usize,
        idx: &[usize],
        w: &mut Work,
    ) {
        let p = idx.len();
        let q = p + 1;
        for (k, demo) in demos.iter().enumerate() {
            let (x, y) = (demo.state(step), demo.state(step + 1));
            let (xr, yr) = (&mut w.x[k * q..(k + 1) * q], &mut w.y[k * p..(k + 1) * p]);
            xr[0] = 1.0;
            for (j, &gi) in idx.iter().enumerate() {
                xr[j + 1] = x[gi];
                yr[j] = y[gi];
            }
            w.wk[k] = if uniform { 1.0 } else { weights[k][step] };
        }
        w.g.fill(0.0);
        w.phit.fill(0.0);
        let (g, ct) = (w.g.as_mut_slice(), w.phit.as_mut_slice());
        let ch = w.cv.c_hat.as_mut_slice();
        if MOMENT {
            ch.fill(0.0);
        }
        let wx = &mut w.wx;
        for ((xr, yr), &wk) in w.x.chunks_exact(q).zip(w.y.chunks_exact(p)).zip(&w.wk) {
            if MOMENT {
                add_moment(ch, xr);
            }
            if wk == 0.0 {
                continue;
            }
            for (a, &xa) in wx.iter_mut().zip(xr) {
                *a = wk * xa;
            }
            // The lower triangle of G, column by column.
            for (a, col) in g.chunks_exact_mut(q).enumerate() {
                let wa = wx[a];
                for (gb, &xb) in col[a..].iter_mut().zip(&xr[a..]) {
                    *gb += wa * xb;
                }
            }
            // X̃ W X₊ᵀ is q × p: column r is Σ w x̃ y_r.
            for (col, &yv) in ct.chunks_exact_mut(q).zip(yr) {
                for (c, &wa) in col.iter_mut().zip(wx.iter()) {
                    *c += wa * yv;
                }
            }
        }
    }

    /// Factor `w.g` (its lower triangle) into `w.l`, raising a ridge when it does not
    /// factor (reported), then solve `w.phit` in place to `Φ̃ᵀ` and copy it to `w.phi_tilde`.
    fn solve_normal(step: usize, w: &mut Work, report: &mut Report) -> Result<()> {
        let q = w.g.nrows();
        w.l.copy_from(&w.g);
        if !cholesky_in_place(&mut w.l) {
            let trace: f64 = (0..q).map(|a| w.g[(a, a)]).sum();
            let mut eps = (1e-12 * trace / q as f64).max(f64::MIN_POSITIVE);
            let mut ok = false;
            for _ in 0..40 {
                w.l.copy_from(&w.g);
                for a in 0..q {
                    w.l[(a, a)] += eps;
                }
                if cholesky_in_place(&mut w.l) {
                    ok = true;
                    break;
                }
                eps *= 10.0;
            }
            if !ok {
                return Err(Error::Numerical(format!(
                    "step {step}: the normal equations do not factor even with a ridge of {eps}"
                )));
            }
            report.add(Some(step), what::RIDGE, eps);
        }
        solve_in_place(&w.l, &mut w.phit);
        w.phi_tilde.tr_copy_from(&w.phit);
        Ok(())
    }

    /// Fit one block at one step with the paper's ridge toward 0; returns `Q_b` in `w.s`,
    /// `Φ̃_b` in `w.phi_tilde`.
    #[allow(clippy::too_many_arguments)]
    fn fit_block(
        &self,
        demos: &[Trajectory],
        weights: &[Vec<f64>],
        uniform: bool,
        step: usize,
        idx: &[usize],
        scales: &[f64],
        w: &mut Work,
        report: &mut Report,
    ) -> Result<()> {
        let p = idx.len();
        let q = p + 1;
        Self::normal_equations::<false>(demos, weights, uniform, step, idx, w);
        let p_ = &self.params;
        if p_.ridge_on_bias {
            w.g[(0, 0)] += p_.lambda;
        }
        for (j, &g) in idx.iter().enumerate() {
            w.g[(j + 1, j + 1)] += p_.lambda * if p_.ridge_relative { scales[g] } else { 1.0 };
        }
        Self::solve_normal(step, w, report)?;
        // Residual scatter, weighted and plain (lower triangles).
        w.s.fill(0.0);
        w.s_plain.fill(0.0);
        let (mut sw, mut sw2) = (0.0, 0.0);
        {
            let phit = w.phit.as_slice();
            let (s, sp) = (w.s.as_mut_slice(), w.s_plain.as_mut_slice());
            let e = &mut w.e;
            for ((xr, yr), &wk) in w.x.chunks_exact(q).zip(w.y.chunks_exact(p)).zip(&w.wk) {
                sw += wk;
                sw2 += wk * wk;
                for ((er, &yv), col) in e.iter_mut().zip(yr).zip(phit.chunks_exact(q)) {
                    let mut v = yv;
                    for (&pa, &xa) in col.iter().zip(xr) {
                        v -= pa * xa;
                    }
                    *er = v;
                }
                for b in 0..p {
                    let eb = e[b];
                    let (sc, pc) = (&mut s[b * p..(b + 1) * p], &mut sp[b * p..(b + 1) * p]);
                    for ((sa, pa), &ea) in sc[b..].iter_mut().zip(&mut pc[b..]).zip(&e[b..]) {
                        let ee = ea * eb;
                        *sa += wk * ee;
                        *pa += ee;
                    }
                }
            }
        }
        let kk = demos.len();
        match effective_count(sw, sw2) {
            Some(z) => w.s /= z,
            None if kk >= 2 => {
                report.add(Some(step), what::UNWEIGHTED_Q, 0.0);
                w.s.copy_from(&w.s_plain);
                w.s /= (kk - 1) as f64;
            }
            None => {
                report.add(Some(step), what::SINGLE_Q, 0.0);
                w.s.fill(0.0);
            }
        }
        for a in 0..p {
            for b in 0..a {
                w.s[(b, a)] = w.s[(a, b)];
            }
        }
        Ok(())
    }

    /// Fit one block at one step toward constant velocity ([`crate::conjugate`]): the
    /// weighted ridge `Φ̃ = (X₊WX̃ᵀ + M₀Λ)(X̃WX̃ᵀ + Λ)⁻¹` and the posterior predictive
    /// noise; returns `Q_b` in `w.s`, `Φ̃_b` in `w.phi_tilde`.
    #[allow(clippy::too_many_arguments)]
    fn fit_block_cv(
        demos: &[Trajectory],
        weights: &[Vec<f64>],
        uniform: bool,
        step: usize,
        idx: &[usize],
        cv: &CvContext<'_>,
        w: &mut Work,
        report: &mut Report,
    ) -> Result<()> {
        let p = idx.len();
        let q = p + 1;
        Self::normal_equations::<true>(demos, weights, uniform, step, idx, w);
        let dt = demos[0].times()[step + 1] - demos[0].times()[step];
        let c = &mut w.cv;
        // What depends on the block only, set at its first step: the pattern of `M₀` and
        // `Q_cv`, and the block's data variances.
        if c.pattern.is_none() {
            c.pattern = Some(CvPattern::new(idx, cv.d, cv.qc));
            for (s, &g) in c.s2.iter_mut().zip(idx) {
                *s = cv.scales[g];
            }
        }
        if let Some(pattern) = &c.pattern {
            pattern.fill(dt, &mut c.m0, &mut c.q_cv);
        }
        // Ĉ: the unweighted moment over every demo, mirrored and divided by K.
        let ch = c.c_hat.as_mut_slice();
        let inv_k = 1.0 / demos.len() as f64;
        for a in 0..q {
            for b in a..q {
                let v = ch[a * q + b] * inv_k;
                ch[a * q + b] = v;
                ch[b * q + a] = v;
            }
        }
        strength_into(&mut c.lam, &c.c_hat, &c.s2, cv.kappa);
        let (lam, m0) = (c.lam.as_slice(), c.m0.as_slice());
        // G += Λ (lower triangle), X̃ W X₊ᵀ += Λ M₀ᵀ (column r: Σ_b Λ[:, b] M₀[r, b]).
        for (gc, lc) in
            w.g.as_mut_slice()
                .chunks_exact_mut(q)
                .zip(lam.chunks_exact(q))
        {
            for (g, l) in gc.iter_mut().zip(lc) {
                *g += l;
            }
        }
        for (r, col) in w.phit.as_mut_slice().chunks_exact_mut(q).enumerate() {
            for (b, lc) in lam.chunks_exact(q).enumerate() {
                let m = m0[r + b * p];
                if m != 0.0 {
                    for (cv_, &l) in col.iter_mut().zip(lc) {
                        *cv_ += l * m;
                    }
                }
            }
        }
        Self::solve_normal(step, w, report)?;
        // V = κ Q_cv + Σ w e eᵀ + (Φ̃ − M₀) Λ (Φ̃ − M₀)ᵀ, ν = κ + Σw.
        let c = &mut w.cv;
        let (lam, m0) = (c.lam.as_slice(), c.m0.as_slice());
        let phit = w.phit.as_slice();
        // Row r of Φ̃ − M₀ is column r of Φ̃ᵀ less row r of M₀; `dml` row r is it times Λ.
        let (dm, dml) = (c.dm.as_mut_slice(), c.dml.as_mut_slice());
        for r in 0..p {
            for b in 0..q {
                dm[r * q + b] = phit[r * q + b] - m0[r + b * p];
            }
        }
        for r in 0..p {
            let dr = &dm[r * q..(r + 1) * q];
            for (j, lc) in lam.chunks_exact(q).enumerate() {
                dml[r * q + j] = dr.iter().zip(lc).map(|(a, b)| a * b).sum();
            }
        }
        let qcv = c.q_cv.as_slice();
        let sv = w.s.as_mut_slice();
        for b in 0..p {
            let db = &dm[b * q..(b + 1) * q];
            for a in 0..p {
                let cross: f64 = dml[a * q..(a + 1) * q]
                    .iter()
                    .zip(db)
                    .map(|(x, y)| x * y)
                    .sum();
                sv[a + b * p] = cv.kappa * qcv[a + b * p] + cross;
            }
        }
        let mut sw = 0.0;
        let e = &mut w.e;
        for ((xr, yr), &wk) in w.x.chunks_exact(q).zip(w.y.chunks_exact(p)).zip(&w.wk) {
            sw += wk;
            // e = y − Φ̃ x̃, with Φ̃ᵀ (q × p) column by column.
            for ((er, &yv), col) in e.iter_mut().zip(yr).zip(phit.chunks_exact(q)) {
                *er = yv - col.iter().zip(xr).map(|(a, b)| a * b).sum::<f64>();
            }
            for (b, sc) in sv.chunks_exact_mut(p).enumerate() {
                let web = wk * e[b];
                for (sa, &ea) in sc.iter_mut().zip(e.iter()) {
                    *sa += web * ea;
                }
            }
        }
        c.xbar.copy_from_slice(&c.c_hat.as_slice()[..q]);
        let factor = predictive_factor(&w.l, &mut c.xbar) / (cv.kappa + sw);
        symmetrise(w.s.as_mut_slice(), p);
        w.s *= factor;
        Ok(())
    }
}

impl PriorLearner for BatchLearner {
    fn learn(&self, demos: &[Trajectory], weights: &[Vec<f64>]) -> Result<Learned> {
        check_inputs(demos, weights)?;
        let first = &demos[0];
        let dim = first.state_dim();
        let mut scale = CoordinateScale::new(dim);
        let mut initial = Moments::new(dim);
        for (demo, w) in demos.iter().zip(weights) {
            for i in 0..demo.len() {
                scale.add(demo.state(i));
            }
            initial.add(demo.state(0), w[0]);
        }
        let scales = scale.variances();
        let floor = self.params.floor.values(&scales)?;
        let mut report = Report::default();
        let (mean, cov) = initial_gaussian(&initial, &floor, self.params.min_weight, &mut report);
        let blocks = self.params.structure.blocks(first.position_dim());
        let mut work: Vec<Work> = blocks
            .iter()
            .map(|b| Work::new(b.len(), demos.len()))
            .collect();
        let block_floors: Vec<Vec<f64>> = blocks
            .iter()
            .map(|b| b.iter().map(|&g| floor[g]).collect())
            .collect();
        let steps = first.len() - 1;
        let qc = match self.params.prior {
            DynamicsPrior::Paper => Vec::new(),
            DynamicsPrior::ConstantVelocity { .. } => white_acceleration(demos),
        };
        let cv = match self.params.prior {
            DynamicsPrior::Paper => None,
            DynamicsPrior::ConstantVelocity { kappa } => Some(CvContext {
                d: first.position_dim(),
                qc: &qc,
                scales: &scales,
                kappa,
            }),
        };
        let mut transitions = Vec::with_capacity(steps);
        for i in 0..steps {
            let sum_w: f64 = weights.iter().map(|w| w[i]).sum();
            let uniform = weak_weights(sum_w, self.params.min_weight);
            if uniform {
                report_uniform(&mut report, Some(i), sum_w, demos.len() as f64);
            }
            let mut tr = zero_transition(dim);
            for ((idx, w), f) in blocks.iter().zip(&mut work).zip(&block_floors) {
                match &cv {
                    Some(c) => {
                        Self::fit_block_cv(demos, weights, uniform, i, idx, c, w, &mut report)?
                    }
                    None => {
                        self.fit_block(demos, weights, uniform, i, idx, &scales, w, &mut report)?
                    }
                }
                if let Some(a) = apply_floor_with(&mut w.s, f, &mut w.floor) {
                    report.add(Some(i), what::FLOOR_Q, a);
                }
                scatter_block(&mut tr, idx, &w.phi_tilde, &w.s);
            }
            transitions.push(tr);
        }
        finish(
            first,
            mean,
            cov,
            transitions,
            report.finish("batch", demos.len()),
        )
    }
}

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "lambda",
        ParamType::Float,
        ParamDefault::Float(1e-6),
        "ridge coefficient λ ≥ 0 of eq. 7 (times each input's data variance when ridge_relative)",
    ),
    STRUCTURE_PARAM,
    ParamSpec::new(
        "ridge_on_bias",
        ParamType::Bool,
        ParamDefault::Bool(true),
        "ridge the bias u too, as the paper's λ‖Φ̃‖²_F does",
    ),
    ParamSpec::new(
        "ridge_relative",
        ParamType::Bool,
        ParamDefault::Bool(true),
        "scale the ridge of each input coordinate by its data variance (unit-free); false: the paper's plain λ",
    ),
    VARIANCE_FLOOR_PARAM,
    VARIANCE_FLOOR_ABS_PARAM,
    MIN_WEIGHT_PARAM,
    PRIOR_PARAM,
    KAPPA_PARAM,
];

fn build(params: &Params) -> Result<Box<dyn PriorLearner>> {
    Ok(Box::new(BatchLearner::new(BatchParams {
        lambda: params.non_negative("lambda")?,
        structure: structure_from(params)?,
        ridge_on_bias: params.bool("ridge_on_bias")?,
        ridge_relative: params.bool("ridge_relative")?,
        floor: floor_from(params)?,
        min_weight: min_weight_from(params)?,
        prior: prior_from(params)?,
    })))
}

inventory::submit! {
    Plugin::new(
        "batch",
        "weighted ridge regression of every step's transition over all demos (paper §IV-A)",
        PARAMS,
        Builder::Learner(build),
    )
}
