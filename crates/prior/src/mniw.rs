//! One matrix-normal inverse-Wishart posterior `(M, R, V, ν)` over the dynamics of one
//! block at one step (paper §IV-B), updated one weighted pair `(x̃, x⁺)` at a time.
//!
//! The updates of DESIGN.md, computed stably and in `O(q²)` per pair (`q` inputs):
//!
//! - `Rᵏ = w x̃ x̃ᵀ + Rᵏ⁻¹` is kept as its Cholesky factor `L` and updated by a rank-one
//!   update (never an explicit inverse, so `R⁰ = I/α` with `α = 1e10` is harmless);
//! - `Mᵏ = (w x⁺ x̃ᵀ + Mᵏ⁻¹Rᵏ⁻¹)(Rᵏ)⁻¹`: the product `Mᵏ⁻¹Rᵏ⁻¹` equals the running sum
//!   `P = Σ w x⁺ x̃ᵀ` (since `M⁰ = 0`), which is kept exactly; `M` itself is never stored
//!   but solved from `M L Lᵀ = P` when it is needed ([`Mniw::mean`]) — the batch normal
//!   equations with `λ = 1/α`;
//! - `Vᵏ = Vᵏ⁻¹ + w (x⁺ − Mᵏx̃)(x⁺ − Mᵏx̃)ᵀ + (Mᵏ − Mᵏ⁻¹) Rᵏ⁻¹ (Mᵏ − Mᵏ⁻¹)ᵀ`. With
//!   `c = x̃ᵀ(Rᵏ⁻¹)⁻¹x̃ = ‖L⁻¹x̃‖²` and the predictive residual `e = x⁺ − Mᵏ⁻¹x̃`, the
//!   normal equations give `Mᵏ − Mᵏ⁻¹ = w e x̃ᵀ(Rᵏ)⁻¹` and `x⁺ − Mᵏx̃ = e / (1 + w c)`, so
//!   the two terms add up to the rank-one `w/(1 + w c) · e eᵀ`, which is what is added
//!   (`V` only ever grows by PSD terms, and `Mᵏ⁻¹x̃ = P (Rᵏ⁻¹)⁻¹ x̃` needs one solve with
//!   one right-hand side instead of `p`);
//! - `νᵏ = νᵏ⁻¹ + 1`.
//!
//! The estimate is `Φ̃ = M`, `Q = V / (ν + p + 1)` for a block of `p` coordinates (the mode
//! of the inverse Wishart of a `p × p` matrix; `p = D` for the full structure).

use clamp_api::nalgebra::DMatrix;

use crate::dense::{backward_in_place, forward_in_place, rank_one_update, solve_in_place};

/// The posterior of one block (`p` outputs, `q = p + 1` inputs).
#[derive(Debug, Clone, PartialEq)]
pub struct Mniw {
    /// Cholesky factor `L` of `R` (`q × q`, lower).
    pub l: DMatrix<f64>,
    /// `P = Σ w x⁺ x̃ᵀ = M R` (`p × q`).
    pub p: DMatrix<f64>,
    /// Scale `V` (`p × p`).
    pub v: DMatrix<f64>,
    /// Degrees of freedom `ν`.
    pub nu: f64,
}

/// Scratch buffers for [`Mniw::assimilate`], reused across calls (no allocation there).
#[derive(Debug, Clone)]
pub struct MniwScratch {
    k: Vec<f64>,
    x: Vec<f64>,
    e: Vec<f64>,
}

impl MniwScratch {
    /// Buffers for blocks of `p` outputs.
    pub fn new(p: usize) -> Self {
        let q = p + 1;
        MniwScratch {
            k: vec![0.0; q],
            x: vec![0.0; q],
            e: vec![0.0; p],
        }
    }
}

impl Mniw {
    /// The prior `M⁰ = 0`, `R⁰ = I/α`, `V⁰ = I/β`, `ν⁰ = 1/β` for `p` outputs.
    pub fn prior(p: usize, alpha: f64, beta: f64) -> Self {
        let q = p + 1;
        Mniw {
            l: DMatrix::identity(q, q) / alpha.sqrt(),
            p: DMatrix::zeros(p, q),
            v: DMatrix::identity(p, p) / beta,
            nu: 1.0 / beta,
        }
    }

    /// Become a copy of `other` (of the same shape) without allocating.
    pub fn copy_from(&mut self, other: &Mniw) {
        self.l.copy_from(&other.l);
        self.p.copy_from(&other.p);
        self.v.copy_from(&other.v);
        self.nu = other.nu;
    }

    /// Number of outputs `p`.
    pub fn outputs(&self) -> usize {
        self.v.nrows()
    }

    /// Assimilate input `xt = x̃` (`q`) and target `y = x⁺` (`p`) with weight `w ≥ 0`.
    pub fn assimilate(&mut self, xt: &[f64], y: &[f64], w: f64, s: &mut MniwScratch) {
        self.nu += 1.0;
        if w <= 0.0 {
            return;
        }
        let (p, q) = (self.outputs(), xt.len());
        // k = (Rᵏ⁻¹)⁻¹ x̃ through z = L⁻¹ x̃, c = ‖z‖² ≥ 0.
        let k = &mut s.k[..q];
        k.copy_from_slice(xt);
        let l = self.l.as_slice();
        forward_in_place(l, q, k);
        let c: f64 = k.iter().map(|z| z * z).sum();
        backward_in_place(l, q, k);
        // e = y − P k (P is p × q column-major).
        let e = &mut s.e[..p];
        e.copy_from_slice(y);
        for (pc, &kc) in self.p.as_slice().chunks_exact(p).zip(k.iter()) {
            for (er, &prc) in e.iter_mut().zip(pc) {
                *er -= prc * kc;
            }
        }
        let g = w / (1.0 + w * c);
        for (vb, &eb) in self.v.as_mut_slice().chunks_exact_mut(p).zip(e.iter()) {
            for (vab, &ea) in vb.iter_mut().zip(e.iter()) {
                *vab += g * (ea * eb);
            }
        }
        let sw = w.sqrt();
        for (a, v) in s.x.iter_mut().zip(xt) {
            *a = sw * v;
        }
        rank_one_update(&mut self.l, &mut s.x);
        for (pc, &xc) in self.p.as_mut_slice().chunks_exact_mut(p).zip(xt) {
            let wx = w * xc;
            for (prc, &yr) in pc.iter_mut().zip(y) {
                *prc += wx * yr;
            }
        }
    }

    /// The mean `M` (`p × q`), solved from `M L Lᵀ = P`.
    pub fn mean(&self) -> DMatrix<f64> {
        let mut mt = self.p.transpose();
        solve_in_place(&self.l, &mut mt);
        mt.transpose()
    }

    /// `Q = V / (ν + p + 1)`.
    pub fn q(&self) -> DMatrix<f64> {
        &self.v / (self.nu + self.outputs() as f64 + 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// The literal DESIGN.md updates with dense inverses, for a well-conditioned prior.
    #[test]
    fn matches_the_literal_updates() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(11);
        let (p, q) = (2, 3);
        let (alpha, beta) = (2.0, 3.0);
        let mut post = Mniw::prior(p, alpha, beta);
        let mut s = MniwScratch::new(p);
        let mut r = DMatrix::<f64>::identity(q, q) / alpha;
        let mut m = DMatrix::<f64>::zeros(p, q);
        let mut v = DMatrix::<f64>::identity(p, p) / beta;
        for _ in 0..6 {
            let xt = [
                1.0,
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            ];
            let y = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
            let w: f64 = rng.random_range(0.0..1.0);
            post.assimilate(&xt, &y, w, &mut s);
            let xv = DMatrix::from_column_slice(q, 1, &xt);
            let yv = DMatrix::from_column_slice(p, 1, &y);
            let r_new = &r + &xv * xv.transpose() * w;
            let m_new = (&yv * xv.transpose() * w + &m * &r) * r_new.clone().try_inverse().unwrap();
            let e = &yv - &m_new * &xv;
            let dm = &m_new - &m;
            v = &v + &e * e.transpose() * w + &dm * &r * dm.transpose();
            r = r_new;
            m = m_new;
        }
        assert!((&post.mean() - &m).amax() < 1e-12);
        assert!((&post.v - &v).amax() < 1e-12);
        assert!((&post.l * post.l.transpose() - &r).amax() < 1e-12);
        assert_eq!(post.nu, 1.0 / beta + 6.0);
    }
}
