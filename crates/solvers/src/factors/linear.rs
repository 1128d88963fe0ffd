//! [`LinearFactor`]: an affine residual `h(x) = Σ_k A_k x_{key_k} − b`, the form of the
//! prior factors and of the start, goal and via-point events.

use clamp_api::{Factor, FactorRole, FactorStructure, NoiseModel};
use nalgebra::{DMatrix, DVector};

/// An affine factor `h(x) = Σ_k A_k x_{key_k} − b` with a noise model. Its Jacobians are
/// the constant `A_k`, so Gauss-Newton is exact for it.
pub struct LinearFactor {
    kind: String,
    keys: Vec<usize>,
    a: Vec<DMatrix<f64>>,
    b: DVector<f64>,
    noise: NoiseModel,
    role: FactorRole,
}

impl LinearFactor {
    /// A factor of the given kind over `keys`, with one `dim × D` matrix `a[k]` per key and
    /// target `b` (`dim`). Panics when the shapes disagree (a programming error: events
    /// check user data before they build factors).
    pub fn new(
        kind: &str,
        keys: Vec<usize>,
        a: Vec<DMatrix<f64>>,
        b: DVector<f64>,
        noise: NoiseModel,
    ) -> Self {
        assert_eq!(keys.len(), a.len(), "one matrix per key");
        assert!(a.iter().all(|m| m.nrows() == b.len()), "rows of A = dim");
        LinearFactor {
            kind: kind.to_string(),
            keys,
            a,
            b,
            noise,
            role: FactorRole::Cost,
        }
    }

    /// The factor `‖Σ_k A_k x_{key_k} − b‖²_{Σ⁻¹}` with its noise folded in: `A_k ← R A_k`,
    /// `b ← R b` with `RᵀR = Σ⁻¹` ([`NoiseModel::from_covariance`]) and unit noise. The
    /// cost and the whitened residuals and Jacobians are those of the factor with noise
    /// `Σ`; no evaluation whitens again. Fails when `cov` is not positive definite.
    pub fn whitened(
        kind: &str,
        keys: Vec<usize>,
        mut a: Vec<DMatrix<f64>>,
        mut b: DVector<f64>,
        cov: &DMatrix<f64>,
    ) -> clamp_api::Result<Self> {
        let noise = NoiseModel::from_covariance(cov)?;
        for m in &mut a {
            noise.whiten_jacobian(m);
        }
        noise.whiten(b.as_mut_slice());
        Ok(LinearFactor::new(
            kind,
            keys,
            a,
            b,
            NoiseModel::isotropic(1.0),
        ))
    }

    /// The same factor, marked as one that a constrained solver may hold at zero
    /// ([`FactorRole::Equality`]).
    pub fn equality(mut self) -> Self {
        self.role = FactorRole::Equality;
        self
    }

    /// Whether it is only a cost or an equality a constrained solver may hold.
    pub fn role(&self) -> FactorRole {
        self.role
    }

    /// The coefficient matrices `A_k`, one per key.
    pub fn coefficients(&self) -> &[DMatrix<f64>] {
        &self.a
    }

    /// The target `b`.
    pub fn target(&self) -> &DVector<f64> {
        &self.b
    }
}

impl Factor for LinearFactor {
    fn kind(&self) -> &str {
        &self.kind
    }

    fn keys(&self) -> &[usize] {
        &self.keys
    }

    fn dim(&self) -> usize {
        self.b.len()
    }

    fn noise(&self) -> &NoiseModel {
        &self.noise
    }

    fn structure(&self) -> FactorStructure<'_> {
        FactorStructure::Affine(self.role)
    }

    fn evaluate(
        &self,
        states: &DMatrix<f64>,
        residual: &mut [f64],
        jacobians: Option<&mut [DMatrix<f64>]>,
    ) {
        for (r, b) in residual.iter_mut().zip(self.b.iter()) {
            *r = -b;
        }
        let m = residual.len();
        let d = states.nrows();
        let xs = states.as_slice();
        for (a, &key) in self.a.iter().zip(&self.keys).filter(|_| m > 0) {
            let x = &xs[key * d..(key + 1) * d];
            match (m, d) {
                // The prior's blocks: sizes known, the loops unroll.
                (6, 6) => add_product::<6, 6>(residual, a.as_slice(), x),
                (14, 14) => add_product::<14, 14>(residual, a.as_slice(), x),
                _ => {
                    for (col, &xj) in a.as_slice().chunks_exact(m).zip(x) {
                        for (r, v) in residual.iter_mut().zip(col) {
                            *r += v * xj;
                        }
                    }
                }
            }
        }
        if let Some(jac) = jacobians {
            for (j, a) in jac.iter_mut().zip(&self.a) {
                j.copy_from(a);
            }
        }
    }
}

/// `r += A x` for a column-major `M × N` matrix `a` (one axpy per column).
#[inline(always)]
fn add_product<const M: usize, const N: usize>(r: &mut [f64], a: &[f64], x: &[f64]) {
    let r: &mut [f64; M] = r.try_into().expect("M rows");
    let x: &[f64; N] = x.try_into().expect("N columns");
    for (col, &xj) in a.chunks_exact(M).zip(x) {
        let col: &[f64; M] = col.try_into().expect("M rows");
        for i in 0..M {
            r[i] += col[i] * xj;
        }
    }
}

/// A `rows × D` selection matrix that picks state components `offset..offset+rows`.
pub fn selection(rows: usize, offset: usize, state_dim: usize) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(rows, state_dim);
    for i in 0..rows {
        m[(i, offset + i)] = 1.0;
    }
    m
}
