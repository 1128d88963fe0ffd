//! A finite-difference check of a [`Factor`]'s Jacobians, for the tests of the crates that
//! add factors (an event's, a body's): every block `∂r/∂x_k` that [`Factor::evaluate`]
//! returns is compared, entry by entry, with central differences of the residual.
//!
//! ```
//! use clamp_api::jacobian_check::{check_jacobians, JacobianCheck};
//! # use clamp_api::{Factor, FactorRole, FactorStructure, NoiseModel};
//! # use clamp_api::nalgebra::DMatrix;
//! # struct Norm { keys: [usize; 1], noise: NoiseModel }
//! # impl Factor for Norm {
//! #     fn kind(&self) -> &str { "norm" }
//! #     fn keys(&self) -> &[usize] { &self.keys }
//! #     fn dim(&self) -> usize { 1 }
//! #     fn noise(&self) -> &NoiseModel { &self.noise }
//! #     fn structure(&self) -> FactorStructure<'_> { FactorStructure::Smooth(FactorRole::Cost) }
//! #     fn evaluate(&self, x: &DMatrix<f64>, r: &mut [f64], j: Option<&mut [DMatrix<f64>]>) {
//! #         let p = x.column(self.keys[0]).rows(0, 2).into_owned();
//! #         r[0] = p.norm();
//! #         if let Some(j) = j {
//! #             j[0].fill(0.0);
//! #             j[0][(0, 0)] = p[0] / p.norm();
//! #             j[0][(0, 1)] = p[1] / p.norm();
//! #         }
//! #     }
//! # }
//! let factor = Norm { keys: [1], noise: NoiseModel::isotropic(0.1) };
//! // Three 4-D states ([p; v] of a 2-D task); the factor reads state 1.
//! let x = DMatrix::from_element(4, 3, 0.3);
//! let worst = check_jacobians(&factor, &x, &JacobianCheck::default()).unwrap();
//! assert!(worst < 1e-6);
//! ```

use nalgebra::DMatrix;

use crate::factor::Factor;

/// How [`check_jacobians`] differentiates and what it accepts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JacobianCheck {
    /// Central-difference step, relative to `max(1, |x|)` of the entry moved; default 1e-6.
    pub step: f64,
    /// Largest accepted difference `|analytic − numeric| / max(1, |numeric|)`; default
    /// 1e-5.
    pub tolerance: f64,
}

impl Default for JacobianCheck {
    fn default() -> Self {
        JacobianCheck {
            step: 1e-6,
            tolerance: 1e-5,
        }
    }
}

/// The worst entry of a Jacobian that differs from its finite differences by more than
/// the tolerance.
#[derive(Debug, Clone, PartialEq)]
pub struct JacobianMismatch {
    /// The factor's kind ([`Factor::kind`]).
    pub kind: String,
    /// Which of the factor's keys (its position in [`Factor::keys`]) and that state index.
    pub key: (usize, usize),
    /// Residual row and state coordinate of the entry.
    pub entry: (usize, usize),
    /// What [`Factor::evaluate`] returned there.
    pub analytic: f64,
    /// The central difference there.
    pub numeric: f64,
    /// `|analytic − numeric| / max(1, |numeric|)`.
    pub error: f64,
}

impl std::fmt::Display for JacobianMismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "`{}` factor: ∂r[{}]/∂x[{}] of key {} (state {}) is {:e}, its central difference {:e} \
             (error {:e})",
            self.kind,
            self.entry.0,
            self.entry.1,
            self.key.0,
            self.key.1,
            self.analytic,
            self.numeric,
            self.error
        )
    }
}

impl std::error::Error for JacobianMismatch {}

/// Compare the Jacobians of `factor` at the states `x` (`D × N`, one column per state)
/// with central differences of its residual (unwhitened, as `evaluate` returns it).
/// Returns the worst error (`|analytic − numeric| / max(1, |numeric|)`) when every entry
/// is within `check.tolerance`, the worst entry otherwise. Choose `x` away from a hinge's
/// kink (where the residual is not differentiable) and from where it is inactive, if the
/// active rows are what is to be checked.
///
/// # Panics
///
/// If a key of the factor is not a column of `x`.
pub fn check_jacobians(
    factor: &dyn Factor,
    x: &DMatrix<f64>,
    check: &JacobianCheck,
) -> Result<f64, JacobianMismatch> {
    let (m, d) = (factor.dim(), x.nrows());
    let keys = factor.keys();
    let mut r = vec![0.0; m];
    let mut jac = vec![DMatrix::zeros(m, d); keys.len()];
    factor.evaluate(x, &mut r, Some(&mut jac));
    let (mut rp, mut rm) = (vec![0.0; m], vec![0.0; m]);
    let mut moved = x.clone();
    let mut worst: Option<JacobianMismatch> = None;
    for (k, (&key, block)) in keys.iter().zip(&jac).enumerate() {
        for c in 0..d {
            let x0 = x[(c, key)];
            let h = check.step * x0.abs().max(1.0);
            moved[(c, key)] = x0 + h;
            factor.evaluate(&moved, &mut rp, None);
            moved[(c, key)] = x0 - h;
            factor.evaluate(&moved, &mut rm, None);
            moved[(c, key)] = x0;
            for row in 0..m {
                let numeric = (rp[row] - rm[row]) / (2.0 * h);
                let analytic = block[(row, c)];
                let error = (analytic - numeric).abs() / numeric.abs().max(1.0);
                let error = if error.is_nan() { f64::INFINITY } else { error };
                if worst.as_ref().is_none_or(|w| error > w.error) {
                    worst = Some(JacobianMismatch {
                        kind: factor.kind().to_string(),
                        key: (k, key),
                        entry: (row, c),
                        analytic,
                        numeric,
                        error,
                    });
                }
            }
        }
    }
    match worst {
        Some(w) if w.error > check.tolerance => Err(w),
        Some(w) => Ok(w.error),
        None => Ok(0.0),
    }
}
