//! [`NoiseModel`]: whitening of a factor's residual, as GTSAM's noise models.

use nalgebra::DMatrix;

use crate::error::{Error, Result};

/// The noise of a factor: its cost is `½‖W e‖²` with `W` the whitening matrix.
#[derive(Debug, Clone, PartialEq)]
pub enum NoiseModel {
    /// `Σ = σ² I`.
    Isotropic {
        /// Standard deviation σ > 0.
        sigma: f64,
    },
    /// `Σ = diag(σ²)`.
    Diagonal {
        /// Standard deviations, each > 0.
        sigmas: Vec<f64>,
    },
    /// A full covariance, stored as its upper-triangular square-root information `R`
    /// (`RᵀR = Σ⁻¹`), so whitening is `e ↦ R e`.
    Gaussian {
        /// Upper-triangular `R` with `RᵀR = Σ⁻¹`.
        sqrt_information: DMatrix<f64>,
    },
}

impl NoiseModel {
    /// Isotropic noise of standard deviation `sigma`.
    pub fn isotropic(sigma: f64) -> Self {
        NoiseModel::Isotropic { sigma }
    }

    /// Full-covariance noise; fails when `cov` is not symmetric positive definite.
    pub fn from_covariance(cov: &DMatrix<f64>) -> Result<Self> {
        let info = cov
            .clone()
            .try_inverse()
            .ok_or_else(|| Error::Numerical("covariance is singular".into()))?;
        let info = (&info + info.transpose()) * 0.5;
        let l = info
            .cholesky()
            .ok_or_else(|| Error::Numerical("covariance is not positive definite".into()))?;
        Ok(NoiseModel::Gaussian {
            sqrt_information: l.l().transpose(),
        })
    }

    /// Whiten a residual in place: `e ← W e`.
    pub fn whiten(&self, e: &mut [f64]) {
        match self {
            // Unit noise (a factor that folded its noise in) is left as it is.
            NoiseModel::Isotropic { sigma } if *sigma == 1.0 => {}
            NoiseModel::Isotropic { sigma } => e.iter_mut().for_each(|v| *v /= sigma),
            NoiseModel::Diagonal { sigmas } => e.iter_mut().zip(sigmas).for_each(|(v, s)| *v /= s),
            NoiseModel::Gaussian {
                sqrt_information: r,
            } => {
                // Row i of an upper-triangular R reads only e[i..]: overwrite top down
                // (R column-major: entry (i, j) at i + j n).
                let n = e.len();
                let rs = r.as_slice();
                for i in 0..n {
                    e[i] = (i..n).map(|j| rs[i + j * n] * e[j]).sum();
                }
            }
        }
    }

    /// Whiten a Jacobian in place: `J ← W J`.
    pub fn whiten_jacobian(&self, jac: &mut DMatrix<f64>) {
        match self {
            NoiseModel::Isotropic { sigma } if *sigma == 1.0 => {}
            NoiseModel::Isotropic { sigma } => *jac /= *sigma,
            NoiseModel::Diagonal { sigmas } => {
                for (i, s) in sigmas.iter().enumerate() {
                    jac.row_mut(i).iter_mut().for_each(|v| *v /= s);
                }
            }
            NoiseModel::Gaussian {
                sqrt_information: r,
            } => {
                let n = jac.nrows();
                for c in 0..jac.ncols() {
                    for i in 0..n {
                        jac[(i, c)] = (i..n).map(|j| r[(i, j)] * jac[(j, c)]).sum();
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DVector;

    #[test]
    fn gaussian_whitening_gives_the_mahalanobis_norm() {
        let cov = DMatrix::from_row_slice(2, 2, &[2.0, 0.5, 0.5, 1.0]);
        let n = NoiseModel::from_covariance(&cov).unwrap();
        let e = DVector::from_vec(vec![0.3, -0.7]);
        let mut w = e.as_slice().to_vec();
        n.whiten(&mut w);
        let white: f64 = w.iter().map(|v| v * v).sum();
        let maha = (e.transpose() * cov.try_inverse().unwrap() * &e)[(0, 0)];
        assert!((white - maha).abs() < 1e-12);
        let mut j = DMatrix::from_column_slice(2, 1, &[0.3, -0.7]);
        n.whiten_jacobian(&mut j);
        assert!((j[(0, 0)] - w[0]).abs() < 1e-15 && (j[(1, 0)] - w[1]).abs() < 1e-15);
    }

    #[test]
    fn isotropic_and_diagonal() {
        let mut e = [1.0, 2.0];
        NoiseModel::isotropic(0.5).whiten(&mut e);
        assert_eq!(e, [2.0, 4.0]);
        NoiseModel::Diagonal {
            sigmas: vec![2.0, 4.0],
        }
        .whiten(&mut e);
        assert_eq!(e, [1.0, 1.0]);
    }
}
