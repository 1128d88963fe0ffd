//! Problem assembly: a prior, the scene's signed distance, a body and event plugins
//! become a [`FactorGraph`].

use std::sync::Arc;

use clamp_api::{
    Body, Error, EventContext, Factor, FactorGraph, GaussMarkovPrior, InputKind, Likelihood,
    Location, NoiseModel, Result, SignedDistance,
};

pub mod arm;
pub mod coarse;
pub mod initial;

use crate::factors::prior_factors;
use crate::memory::require_problem;
use crate::sigma::sigma_problem;
pub use arm::{assemble_arm, ArmParams, Joints};

/// The MAP problem of reproducing `prior` under `events` in a scene with signed distance
/// `sdf`, for `body`. Events that do not fit the prior (dimensions, times) are `Err`s;
/// a body that reads another number of coordinates than the prior has is one too.
pub fn assemble(
    prior: &GaussMarkovPrior,
    sdf: Arc<dyn SignedDistance>,
    body: Arc<dyn Body>,
    events: &[Box<dyn Likelihood>],
) -> Result<FactorGraph> {
    if body.position_dim() != prior.position_dim() {
        return Err(Error::input(
            "body",
            Location::Whole,
            InputKind::DimensionMismatch,
            format!(
                "the body reads {} position coordinates, the prior has {}",
                body.position_dim(),
                prior.position_dim()
            ),
        ));
    }
    require_prior_problem(prior, prior.state_dim())?;
    let ctx = EventContext {
        times: prior.times(),
        names: prior.names(),
        state_dim: prior.state_dim(),
        sdf,
        body,
    };
    let mut factors = prior_factors(prior)?;
    for e in events {
        factors.extend(e.factors(&ctx)?);
    }
    finish(factors, prior.steps() + 1, prior.state_dim())
}

/// Refuse the problem of `prior` over states of dimension `dim` (the prior's, or an
/// arm's joint states) before its factors are made, when it is above the memory budget
/// ([`crate::memory`]): bad input naming the prior's steps.
pub(crate) fn require_prior_problem(prior: &GaussMarkovPrior, dim: usize) -> Result<()> {
    let states = prior.steps() + 1;
    require_problem(
        states,
        dim,
        0,
        0,
        "prior",
        Location::Field("transitions".into()),
        &format!(
            "a MAP problem of {states} states (the prior's {} steps) of dimension {dim}",
            prior.steps()
        ),
    )
}

/// The graph of `factors` over `num_states` states of dimension `d`, once every factor
/// is checked to read existing states and to have a noise model of its dimension.
pub(crate) fn finish(
    factors: Vec<Box<dyn Factor>>,
    num_states: usize,
    d: usize,
) -> Result<FactorGraph> {
    for f in &factors {
        if f.keys().iter().any(|&k| k >= num_states) {
            return Err(Error::input(
                "events",
                Location::Field(f.kind().to_string()),
                InputKind::InvalidValue,
                format!(
                    "a `{}` factor reads state {:?}, the prior has {num_states} states",
                    f.kind(),
                    f.keys()
                ),
            ));
        }
        if let Some(msg) = noise_problem(f.noise()) {
            return Err(Error::input(
                "events",
                Location::Field(f.kind().to_string()),
                InputKind::InvalidValue,
                format!("a `{}` factor's noise: {msg}", f.kind()),
            ));
        }
        if !noise_fits(f.noise(), f.dim()) {
            return Err(Error::input(
                "events",
                Location::Field(f.kind().to_string()),
                InputKind::WrongShape,
                format!(
                    "a `{}` factor's noise does not match its dimension {}",
                    f.kind(),
                    f.dim()
                ),
            ));
        }
    }
    Ok(FactorGraph {
        state_dim: d,
        num_states,
        factors,
    })
}

/// A standard deviation of an isotropic or diagonal noise model that the factors cannot
/// whiten with ([`sigma_problem`]): a backstop for events of other crates, which may not
/// check their σ the way this crate's do.
fn noise_problem(noise: &NoiseModel) -> Option<String> {
    match noise {
        NoiseModel::Isotropic { sigma } => sigma_problem(*sigma),
        NoiseModel::Diagonal { sigmas } => sigmas.iter().find_map(|s| sigma_problem(*s)),
        NoiseModel::Gaussian { .. } => None,
    }
}

fn noise_fits(noise: &NoiseModel, dim: usize) -> bool {
    match noise {
        NoiseModel::Isotropic { sigma } => *sigma > 0.0 && sigma.is_finite(),
        NoiseModel::Diagonal { sigmas } => {
            sigmas.len() == dim && sigmas.iter().all(|s| *s > 0.0 && s.is_finite())
        }
        NoiseModel::Gaussian { sqrt_information } => {
            sqrt_information.nrows() == dim && sqrt_information.ncols() == dim
        }
    }
}
