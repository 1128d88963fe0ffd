//! The informative conjugate prior of both learners (`prior = "constant-velocity"`): the
//! dynamics of every step shrink toward constant velocity, and its noise toward the
//! constant-velocity process noise, with a strength counted in pseudo-demonstrations `κ`.
//!
//! For a block of `p` coordinates with inputs `x̃ = [1; x_b]` at step `i` (`Δt = t_{i+1} −
//! t_i`), the matrix-normal inverse-Wishart prior is
//!
//! - `M₀ = [0, Φ_cv]`, `Φ_cv = [[I, Δt I], [0, I]]` restricted to the block: no bias, the
//!   position carried forward by the velocity, the velocity kept;
//! - `Λ = κ (Ĉ + diag(0, s²))`: `κ` pseudo-demos at the step's own states (`Ĉ = (1/K) Σ_k
//!   x̃_k x̃_kᵀ` over every demo, unweighted), spread in each coordinate by its variance over
//!   the whole data (`s²`), so that `Λ` is positive definite and no direction is left to
//!   a ridge toward zero;
//! - `V₀ = κ Q_cv(Δt; Q_c)`, `ν₀ = κ`: `Q_cv = Q_c ⊗ [[Δt³/3, Δt²/2], [Δt²/2, Δt]]`, with
//!   the white-acceleration density `Q_c,j = mean over demos and steps of (Δv_j)²/Δt`
//!   estimated from the demos' own velocity changes (unweighted).
//!
//! With the weighted data (`S = Σ w x̃x̃ᵀ`, `P = Σ w x⁺x̃ᵀ`) the posterior is `R = Λ + S`,
//! `M = (M₀Λ + P) R⁻¹`, `V = V₀ + Σ w e eᵀ + (M − M₀) Λ (M − M₀)ᵀ` (`e = x⁺ − M x̃`),
//! `ν = κ + Σw`: each demo counts its weight, so where the weights leave few effective
//! demos the prior speaks. The noise the prior is built with is the posterior
//! predictive's at the step's mean input `x̄`: `Q = V/ν · (1 + x̄ᵀ R⁻¹ x̄)`, larger where
//! the dynamics are uncertain, so a reproduction far from the data may bend.
//!
//! The batch learner solves this as a weighted ridge regression toward `M₀`; the
//! incremental learner keeps the paper's posterior (`R⁰ = I/α`, `V⁰ = I/β`) and combines
//! it with this prior when the prior is built ([`combine`]), so that its state does not
//! depend on the prior and both learners agree to within `1/α`.

use clamp_api::nalgebra::DMatrix;

use crate::dense::{cholesky_in_place, forward_in_place, solve_in_place};
use crate::mniw::Mniw;
use crate::options::DEFAULT_KAPPA;

/// Which prior the learners shrink toward; the default is constant velocity with
/// [`DEFAULT_KAPPA`] pseudo-demos (README, "Priors on held-out demonstrations").
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DynamicsPrior {
    /// The paper's: `M₀ = 0` with the learner's ridge (`λ`, or `α`, `β`).
    Paper,
    /// Constant velocity with `κ > 0` pseudo-demonstrations (module docs).
    ConstantVelocity {
        /// Strength in pseudo-demonstrations.
        kappa: f64,
    },
}

impl Default for DynamicsPrior {
    fn default() -> Self {
        DynamicsPrior::ConstantVelocity {
            kappa: DEFAULT_KAPPA,
        }
    }
}

impl DynamicsPrior {
    /// The choice names of the `prior` parameter.
    pub const NAMES: &'static [&'static str] = &["constant-velocity", "paper"];

    /// The prior of the choice `name` with strength `kappa`; `None` for a name not in
    /// [`Self::NAMES`].
    pub fn from_name(name: &str, kappa: f64) -> Option<Self> {
        match name {
            "paper" => Some(DynamicsPrior::Paper),
            "constant-velocity" => Some(DynamicsPrior::ConstantVelocity { kappa }),
            _ => None,
        }
    }

    /// The choice name.
    pub fn name(&self) -> &'static str {
        match self {
            DynamicsPrior::Paper => "paper",
            DynamicsPrior::ConstantVelocity { .. } => "constant-velocity",
        }
    }

    /// `κ`, or 0 for the paper's prior.
    pub fn kappa(&self) -> f64 {
        match self {
            DynamicsPrior::Paper => 0.0,
            DynamicsPrior::ConstantVelocity { kappa } => *kappa,
        }
    }
}

/// `M₀ = [0, Φ_cv]` of the block `idx` (state indices; `d` positions), `p × (p+1)`.
pub fn cv_mean(idx: &[usize], d: usize, dt: f64) -> DMatrix<f64> {
    let (mut m0, mut q) = CvPattern::zeros(idx.len());
    CvPattern::new(idx, d, &vec![0.0; d]).fill(dt, &mut m0, &mut q);
    m0
}

/// `Q_cv(Δt; Q_c)` of the block `idx`, `p × p` (`qc` per position coordinate).
pub fn cv_noise(idx: &[usize], d: usize, dt: f64, qc: &[f64]) -> DMatrix<f64> {
    let (mut m0, mut q) = CvPattern::zeros(idx.len());
    CvPattern::new(idx, d, qc).fill(dt, &mut m0, &mut q);
    q
}

/// The nonzero entries of a block's `M₀` and `Q_cv` as functions of `Δt`, found once per
/// block so that a step only writes them (`Φ_cv` has a 1 per coordinate and a `Δt` per
/// position whose velocity is in the block; `Q_cv` is `Q_c,j` times `Δt³/3`, `Δt²/2` or
/// `Δt` for position-position, position-velocity and velocity-velocity pairs of axis `j`).
#[derive(Debug, Clone)]
pub struct CvPattern {
    /// Column-major indices in `M₀` holding 1.
    ones: Vec<usize>,
    /// Column-major indices in `M₀` holding `Δt`.
    dts: Vec<usize>,
    /// Column-major index in `Q_cv`, `Q_c,j`, and the power of `Δt` (1, 2 or 3).
    noise: Vec<(usize, f64, u8)>,
}

impl CvPattern {
    /// The pattern of block `idx` (state indices; `d` positions; `qc` per position).
    pub fn new(idx: &[usize], d: usize, qc: &[f64]) -> Self {
        let p = idx.len();
        // The axis of state index g, and whether it is a position.
        let axis = |g: usize| if g < d { (g, true) } else { (g - d, false) };
        let (mut ones, mut dts, mut noise) = (Vec::new(), Vec::new(), Vec::new());
        for (b, &gb) in idx.iter().enumerate() {
            // Column b + 1 of M₀ multiplies input gb.
            for (a, &ga) in idx.iter().enumerate() {
                if ga == gb {
                    ones.push(a + (b + 1) * p);
                } else if ga < d && gb == ga + d {
                    dts.push(a + (b + 1) * p);
                }
                let ((ja, pa), (jb, pb)) = (axis(ga), axis(gb));
                if ja == jb {
                    let power = match (pa, pb) {
                        (true, true) => 3,
                        (false, false) => 1,
                        _ => 2,
                    };
                    noise.push((a + b * p, qc[ja], power));
                }
            }
        }
        CvPattern { ones, dts, noise }
    }

    /// Zero `M₀` (`p × (p+1)`) and `Q_cv` (`p × p`) buffers for [`CvPattern::fill`].
    pub fn zeros(p: usize) -> (DMatrix<f64>, DMatrix<f64>) {
        (DMatrix::zeros(p, p + 1), DMatrix::zeros(p, p))
    }

    /// Write the step's `M₀` and `Q_cv` into `m0` and `q`, which hold zeros (or this
    /// pattern's values) everywhere else; no allocation.
    pub fn fill(&self, dt: f64, m0: &mut DMatrix<f64>, q: &mut DMatrix<f64>) {
        let (m, qs) = (m0.as_mut_slice(), q.as_mut_slice());
        for &i in &self.ones {
            m[i] = 1.0;
        }
        for &i in &self.dts {
            m[i] = dt;
        }
        let powers = [0.0, dt, dt * dt / 2.0, dt * dt * dt / 3.0];
        for &(i, qc, power) in &self.noise {
            qs[i] = qc * powers[power as usize];
        }
    }
}

/// `Λ = κ (Ĉ + diag(0, s²))` from the step's uniform second moment `c_hat` (`q × q`) and
/// the variances `s2` of the block's coordinates.
pub fn strength(c_hat: &DMatrix<f64>, s2: &[f64], kappa: f64) -> DMatrix<f64> {
    let mut lam = c_hat.clone();
    strength_into(&mut lam, c_hat, s2, kappa);
    lam
}

/// [`strength`] into `lam` (of its shape), without allocating.
pub fn strength_into(lam: &mut DMatrix<f64>, c_hat: &DMatrix<f64>, s2: &[f64], kappa: f64) {
    for (l, c) in lam.as_mut_slice().iter_mut().zip(c_hat.as_slice()) {
        *l = kappa * c;
    }
    for (j, s) in s2.iter().enumerate() {
        lam[(j + 1, j + 1)] += kappa * s;
    }
}

/// `Q_c,j` from the sums of `(Δv_j)²/Δt` over `count` pairs (0 without pairs).
pub fn qc_from(sums: &[f64], count: f64) -> Vec<f64> {
    sums.iter()
        .map(|s| if count > 0.0 { s.max(0.0) / count } else { 0.0 })
        .collect()
}

/// `1 + x̄ᵀ R⁻¹ x̄` with `R = L Lᵀ`; `xbar` is overwritten.
pub fn predictive_factor(l: &DMatrix<f64>, xbar: &mut [f64]) -> f64 {
    forward_in_place(l.as_slice(), l.nrows(), xbar);
    1.0 + xbar.iter().map(|v| v * v).sum::<f64>()
}

/// What [`combine`] needs besides the two posteriors.
pub struct Combine<'a> {
    /// `M₀`.
    pub m0: &'a DMatrix<f64>,
    /// `V₀ / κ = Q_cv`.
    pub q_cv: &'a DMatrix<f64>,
    /// Variances of the block's coordinates over the whole data.
    pub s2: &'a [f64],
    /// `κ`.
    pub kappa: f64,
    /// `α`, `β` of the paper's posterior (its `R⁰ = I/α`, `V⁰ = I/β`).
    pub alpha: f64,
    /// See `alpha`.
    pub beta: f64,
}

/// The uniform second moment `Ĉ = (R_u − I/α)/count` of an unweighted paper posterior.
pub fn second_moment(uniform: &Mniw, count: f64, alpha: f64) -> DMatrix<f64> {
    let mut c = &uniform.l * uniform.l.transpose();
    for a in 0..c.nrows() {
        c[(a, a)] -= 1.0 / alpha;
    }
    c / count.max(1.0)
}

/// Per output of a paper posterior, `Σ w (x⁺ − M₀x̃)²` (clamped at 0): from `V − V⁰ =
/// Σ w e eᵀ` of its own fit and `(M − M₀) R (M − M₀)ᵀ`, less the `M₀ R⁰ M₀ᵀ` of its ridge.
pub fn scatter_about(post: &Mniw, m0: &DMatrix<f64>, alpha: f64, beta: f64) -> Vec<f64> {
    let dm = post.mean() - m0;
    let dl = &dm * &post.l;
    (0..post.outputs())
        .map(|a| {
            let ridge: f64 = m0.row(a).iter().map(|v| v * v).sum::<f64>() / alpha;
            let s = post.v[(a, a)] - 1.0 / beta + dl.row(a).norm_squared() - ridge;
            s.max(0.0)
        })
        .collect()
}

/// The constant-velocity posterior `(M, Q)` of one block from the paper posterior `post`
/// of its weighted data (`sum_w` its weights' sum) and `c_hat`, the step's uniform second
/// moment: `R = Λ + R_post`, `M = (M₀Λ + P) R⁻¹`, `V = V₀ + (V_post − V⁰) + (M_post − M₀)
/// (Λ − Λ R⁻¹ Λ) (M_post − M₀)ᵀ`, `Q = V/(κ + Σw) · (1 + x̄ᵀR⁻¹x̄)`. `None` when `R` does
/// not factor.
pub fn combine(
    post: &Mniw,
    sum_w: f64,
    c_hat: &DMatrix<f64>,
    c: &Combine<'_>,
) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    let lam = strength(c_hat, c.s2, c.kappa);
    let mut l = &lam + &post.l * post.l.transpose();
    if !cholesky_in_place(&mut l) {
        return None;
    }
    // Mᵀ = R⁻¹ (Λ M₀ᵀ + Pᵀ).
    let mut mt = &lam * c.m0.transpose() + post.p.transpose();
    solve_in_place(&l, &mut mt);
    // Λ − Λ R⁻¹ Λ, symmetrised.
    let mut rl = lam.clone();
    solve_in_place(&l, &mut rl);
    let shrink = &lam - &lam * &rl;
    let dm = post.mean() - c.m0;
    let mut v = c.q_cv * c.kappa + &post.v + &dm * &shrink * dm.transpose();
    for a in 0..v.nrows() {
        v[(a, a)] -= 1.0 / c.beta;
    }
    let v = (&v + v.transpose()) * 0.5;
    let mut xbar: Vec<f64> = c_hat.column(0).iter().copied().collect();
    let q = v * (predictive_factor(&l, &mut xbar) / (c.kappa + sum_w));
    Some((mt.transpose(), q))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mniw::MniwScratch;
    use rand::{Rng, SeedableRng};

    #[test]
    fn the_constant_velocity_model_moves_a_state_on_by_its_velocity() {
        // Per-axis block of axis 1 of 2: state indices [1, 3].
        let m0 = cv_mean(&[1, 3], 2, 0.1);
        let x = [1.0, 0.5, 2.0]; // [1; p; v]
        let next = &m0 * DMatrix::from_column_slice(3, 1, &x);
        assert!((next[0] - 0.7).abs() < 1e-15 && (next[1] - 2.0).abs() < 1e-15);
        let q = cv_noise(&[0, 1, 2, 3], 2, 0.1, &[2.0, 3.0]);
        assert!((q[(0, 0)] - 2.0 * 1e-3 / 3.0).abs() < 1e-15);
        assert!((q[(1, 3)] - 3.0 * 0.01 / 2.0).abs() < 1e-15);
        assert_eq!(q[(0, 1)], 0.0);
        assert!(q.clone().cholesky().is_some());
        // The whole state of 2 axes: M₀ = [0, [[I, Δt I], [0, I]]], Q_cv = Q_c ⊗ the
        // white-acceleration kernel, entry by entry; a pattern filled for one Δt and then
        // another gives the second's.
        let (dt, qc) = (0.05, [2.0, 3.0]);
        let idx = [0, 1, 2, 3];
        let phi = DMatrix::from_row_slice(
            4,
            4,
            &[
                1.0, 0.0, dt, 0.0, 0.0, 1.0, 0.0, dt, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
            ],
        );
        let kernel = |a: usize, b: usize| match (a < 2, b < 2) {
            (true, true) => dt * dt * dt / 3.0,
            (false, false) => dt,
            _ => dt * dt / 2.0,
        };
        let pattern = CvPattern::new(&idx, 2, &qc);
        let (mut m0, mut q) = CvPattern::zeros(4);
        pattern.fill(0.3, &mut m0, &mut q);
        pattern.fill(dt, &mut m0, &mut q);
        assert_eq!(m0, cv_mean(&idx, 2, dt));
        assert_eq!(q, cv_noise(&idx, 2, dt, &qc));
        for a in 0..4 {
            assert_eq!(m0[(a, 0)], 0.0);
            for b in 0..4 {
                assert_eq!(m0[(a, b + 1)], phi[(a, b)]);
                let want = if a % 2 == b % 2 {
                    qc[a % 2] * kernel(a, b)
                } else {
                    0.0
                };
                assert!((q[(a, b)] - want).abs() < 1e-18, "{a} {b}");
            }
        }
    }

    /// The combination of a paper posterior with the prior equals the closed-form
    /// posterior of the prior and the data, computed densely.
    #[test]
    fn combining_equals_the_closed_form_posterior() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(5);
        let (p, q, alpha, beta) = (2, 3, 1e10, 1e10);
        let mut post = Mniw::prior(p, alpha, beta);
        let mut s = MniwScratch::new(p);
        let (mut sxx, mut pxy, mut syy) = (
            DMatrix::<f64>::zeros(q, q),
            DMatrix::<f64>::zeros(p, q),
            DMatrix::<f64>::zeros(p, p),
        );
        let mut c_hat = DMatrix::<f64>::zeros(q, q);
        let mut sum_w = 0.0;
        for _ in 0..4 {
            let xt = [
                1.0,
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            ];
            let y = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
            let w: f64 = rng.random_range(0.1..1.0);
            post.assimilate(&xt, &y, w, &mut s);
            let (xv, yv) = (
                DMatrix::from_column_slice(q, 1, &xt),
                DMatrix::from_column_slice(p, 1, &y),
            );
            sxx += &xv * xv.transpose() * w;
            pxy += &yv * xv.transpose() * w;
            syy += &yv * yv.transpose() * w;
            c_hat += &xv * xv.transpose() / 4.0;
            sum_w += w;
        }
        let m0 = cv_mean(&[0, 1], 1, 0.05);
        let q_cv = cv_noise(&[0, 1], 1, 0.05, &[0.7]);
        let s2 = [0.3, 0.2];
        let kappa = 1.5;
        let c = Combine {
            m0: &m0,
            q_cv: &q_cv,
            s2: &s2,
            kappa,
            alpha,
            beta,
        };
        let (m, qq) = combine(&post, sum_w, &c_hat, &c).unwrap();
        let lam = strength(&c_hat, &s2, kappa);
        let r = &lam + &sxx;
        let ri = r.clone().try_inverse().unwrap();
        let m_ref = (&m0 * &lam + &pxy) * &ri;
        let v_ref =
            &q_cv * kappa + &syy + &m0 * &lam * m0.transpose() - &m_ref * &r * m_ref.transpose();
        let xbar = c_hat.column(0).into_owned();
        let factor = 1.0 + (xbar.transpose() * &ri * &xbar)[0];
        let q_ref = v_ref * (factor / (kappa + sum_w));
        assert!((&m - &m_ref).amax() < 1e-8, "{m} vs {m_ref}");
        assert!(
            (&qq - &q_ref).amax() < 1e-8 * q_ref.amax(),
            "{qq} vs {q_ref}"
        );
        // The scatter about M₀ from the posterior equals the direct sum.
        let scatter = scatter_about(&post, &m0, alpha, beta);
        let direct =
            &syy - &m0 * pxy.transpose() - &pxy * m0.transpose() + &m0 * &sxx * m0.transpose();
        for a in 0..p {
            assert!(
                (scatter[a] - direct[(a, a)]).abs() < 1e-8,
                "{scatter:?} vs {direct}"
            );
        }
    }
}
