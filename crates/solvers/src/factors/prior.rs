//! The factors of a [`GaussMarkovPrior`] (paper eqs. 4–5): one unary factor
//! `‖x_0 − μ0‖²_{Σ0⁻¹}` and one binary factor `‖x_{i+1} − Φ x_i − u‖²_{Q⁻¹}` per step, so
//! the prior's precision is exactly block tridiagonal. Their noise is folded into the
//! matrices ([`LinearFactor::whitened`]): the solvers whiten nothing per iteration.

use clamp_api::{Factor, GaussMarkovPrior, Result};
use nalgebra::DMatrix;

use super::linear::LinearFactor;

/// Kind name of the prior's factors (initial and transition).
pub const PRIOR_KIND: &str = "prior";

/// The initial factor `‖x_0 − μ0‖²_{Σ0⁻¹}`.
pub fn initial_factor(prior: &GaussMarkovPrior) -> Result<LinearFactor> {
    let d = prior.state_dim();
    LinearFactor::whitened(
        PRIOR_KIND,
        vec![0],
        vec![DMatrix::identity(d, d)],
        prior.initial_mean().clone(),
        prior.initial_cov(),
    )
}

/// The transition factor of step `i`: `‖x_{i+1} − Φ x_i − u‖²_{Q⁻¹}`.
pub fn transition_factor(prior: &GaussMarkovPrior, i: usize) -> Result<LinearFactor> {
    let d = prior.state_dim();
    let tr = &prior.transitions()[i];
    LinearFactor::whitened(
        PRIOR_KIND,
        vec![i, i + 1],
        vec![-tr.phi.clone(), DMatrix::identity(d, d)],
        tr.u.clone(),
        &tr.q,
    )
}

/// All factors of the prior: the initial factor, then one transition factor per step.
pub fn prior_factors(prior: &GaussMarkovPrior) -> Result<Vec<Box<dyn Factor>>> {
    let mut out: Vec<Box<dyn Factor>> = Vec::with_capacity(prior.steps() + 1);
    out.push(Box::new(initial_factor(prior)?));
    for i in 0..prior.steps() {
        out.push(Box::new(transition_factor(prior, i)?));
    }
    Ok(out)
}
