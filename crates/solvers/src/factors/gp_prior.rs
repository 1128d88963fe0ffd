//! The joint-space constant-velocity Gaussian-process prior of GPMP2 (white-noise
//! acceleration): between states `i` and `i+1`, `Δt` apart, the factor
//! `‖x_{i+1} − Φ(Δt) x_i‖²_{Q⁻¹}` with `Φ(Δt) = [[I, Δt I], [0, I]]` and
//! `Q = [[Δt³/3 Qc, Δt²/2 Qc], [Δt²/2 Qc, Δt Qc]]`. It is affine, so it is a
//! [`LinearFactor`].

use clamp_api::{Error, Result};
use nalgebra::{DMatrix, DVector};

use super::linear::LinearFactor;

/// Kind name of the joint-space GP prior factors.
pub const GP_PRIOR_KIND: &str = "gp-prior";

/// `Φ(Δt)` for `n` positions (a `2n × 2n` matrix).
pub fn gp_phi(n: usize, dt: f64) -> DMatrix<f64> {
    let mut phi = DMatrix::identity(2 * n, 2 * n);
    for k in 0..n {
        phi[(k, n + k)] = dt;
    }
    phi
}

/// `Q(Qc, Δt)` for a diagonal power spectral density `Qc = diag(qc)` (a `2n × 2n`
/// matrix, `n = qc.len()`).
pub fn gp_q(qc: &[f64], dt: f64) -> DMatrix<f64> {
    let n = qc.len();
    let mut q = DMatrix::zeros(2 * n, 2 * n);
    for (k, &c) in qc.iter().enumerate() {
        q[(k, k)] = dt.powi(3) / 3.0 * c;
        q[(k, n + k)] = dt.powi(2) / 2.0 * c;
        q[(n + k, k)] = dt.powi(2) / 2.0 * c;
        q[(n + k, n + k)] = dt * c;
    }
    q
}

/// The GP prior factor between states `i` and `i + 1`, `dt` apart, with power spectral
/// density `diag(qc)`: `x_{i+1} − Φ x_i` measured as zero with covariance `Q`. `dt` and
/// every `qc` must be positive and finite.
pub fn gp_prior_factor(i: usize, dt: f64, qc: &[f64]) -> Result<LinearFactor> {
    if !(dt > 0.0 && dt.is_finite()) {
        return Err(Error::Numerical(format!(
            "GP prior between states {i} and {}: time step {dt}, expected > 0",
            i + 1
        )));
    }
    if let Some(c) = qc.iter().find(|c| !(**c > 0.0 && c.is_finite())) {
        return Err(Error::Numerical(format!(
            "GP prior: power spectral density {c}, expected > 0"
        )));
    }
    let n = qc.len();
    LinearFactor::whitened(
        GP_PRIOR_KIND,
        vec![i, i + 1],
        vec![-gp_phi(n, dt), DMatrix::identity(2 * n, 2 * n)],
        DVector::zeros(2 * n),
        &gp_q(qc, dt),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use clamp_api::Factor;

    #[test]
    fn q_is_the_integral_of_the_white_noise_acceleration() {
        // Q = ∫_0^Δt Φ(s) [0; I] Qc [0, I] Φ(s)ᵀ ds, by the midpoint rule.
        let (qc, dt) = ([0.7_f64, 2.0], 0.3);
        let steps = 20_000;
        let h = dt / steps as f64;
        let mut num = DMatrix::zeros(4, 4);
        for j in 0..steps {
            let s = (j as f64 + 0.5) * h;
            let mut g = DMatrix::zeros(4, 2);
            for k in 0..2 {
                g[(k, k)] = s * qc[k].sqrt();
                g[(2 + k, k)] = qc[k].sqrt();
            }
            num += &g * g.transpose() * h;
        }
        assert!((num - gp_q(&qc, dt)).amax() < 1e-9);
    }

    #[test]
    fn a_constant_velocity_path_costs_nothing() {
        let f = gp_prior_factor(0, 0.25, &[1.0, 3.0]).unwrap();
        // x0 = (q, v), x1 = (q + Δt v, v).
        let states = DMatrix::from_column_slice(4, 2, &[1.0, -2.0, 0.4, 0.8, 1.1, -1.8, 0.4, 0.8]);
        let mut r = [1.0; 4];
        f.evaluate(&states, &mut r, None);
        // The residual is whitened (the noise is folded in, `R ~ 1/√Q`): rounding of
        // the unwhitened 1e-16 grows with R.
        assert!(r.iter().all(|v| v.abs() < 1e-13), "{r:?}");
        assert!(gp_prior_factor(0, 0.0, &[1.0]).is_err());
        assert!(gp_prior_factor(0, 0.1, &[-1.0]).is_err());
    }
}
