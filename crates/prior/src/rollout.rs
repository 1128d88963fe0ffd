//! Rollouts of a prior: the mean and covariance of every state
//! (`μ_{i+1} = Φ μ_i + u`, `Σ_{i+1} = Φ Σ_i Φᵀ + Q`), and seeded random trajectories.

use clamp_api::linalg::MAX_MAGNITUDE;
use clamp_api::nalgebra::{DMatrix, DVector};
use clamp_api::{Error, GaussMarkovPrior, InputKind, Location, Result, Trajectory};
use rand::rngs::StdRng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

/// Mean and covariance of every state `x_0..x_N`.
#[derive(Debug, Clone, PartialEq)]
pub struct Rollout {
    /// `μ_i`.
    pub means: Vec<DVector<f64>>,
    /// `Σ_i`.
    pub covs: Vec<DMatrix<f64>>,
}

impl Rollout {
    /// Standard deviation of every coordinate of state `i`.
    pub fn std_dev(&self, i: usize) -> DVector<f64> {
        self.covs[i].diagonal().map(|v| v.max(0.0).sqrt())
    }
}

fn check_start(prior: &GaussMarkovPrior, start: &[f64]) -> Result<()> {
    if start.len() != prior.state_dim() || start.iter().any(|v| !v.is_finite()) {
        return Err(Error::input(
            "start state",
            Location::Whole,
            InputKind::DimensionMismatch,
            format!(
                "found {} values, expected {} finite values (positions then velocities)",
                start.len(),
                prior.state_dim()
            ),
        ));
    }
    Ok(())
}

fn propagate(prior: &GaussMarkovPrior, mean: DVector<f64>, cov: DMatrix<f64>) -> Rollout {
    let mut means = vec![mean];
    let mut covs = vec![cov];
    for t in prior.transitions() {
        let m = &t.phi * means.last().expect("non-empty") + &t.u;
        let c = &t.phi * covs.last().expect("non-empty") * t.phi.transpose() + &t.q;
        means.push(m);
        covs.push(0.5 * (&c + c.transpose()));
    }
    Rollout { means, covs }
}

/// `Ok` when the prior's rollout from its initial Gaussian stays within what clamp
/// reads and writes: every mean within ±[`MAX_MAGNITUDE`] and every variance finite and
/// at most its square. Else the prior is unstable (`|Φ|` far above 1, from `α = 1e150`,
/// say) and its samples, plots and metrics would be `inf`: a numerical failure naming
/// the first state that leaves the range. `O(N D²)`: the covariances are bounded by
/// `s_{i+1} = ‖Φ‖² s_i + ‖Q‖` (Frobenius norms) and rolled out only when that bound
/// leaves the range.
pub fn check_rollout(prior: &GaussMarkovPrior) -> Result<()> {
    let limit = MAX_MAGNITUDE;
    let unstable = |i: usize, what: String| {
        Err(Error::Numerical(format!(
            "the prior is unstable: its rollout reaches {what} at state {i} (t = {}); \
             expected transitions Φ that do not blow up (a learner parameter such as α far \
             too large?)",
            prior.times()[i]
        )))
    };
    let mut mean = prior.initial_mean().clone();
    let mut next = mean.clone();
    let mut bound = prior.initial_cov().norm();
    let mut within = bound <= limit * limit;
    for (i, t) in prior.transitions().iter().enumerate() {
        next.copy_from(&t.u);
        next.gemv(1.0, &t.phi, &mean, 1.0);
        std::mem::swap(&mut mean, &mut next);
        if let Some(v) = mean.iter().find(|v| !(-limit..=limit).contains(*v)) {
            return unstable(i + 1, format!("a mean of {v:e}, beyond ±{limit:e}"));
        }
        bound = t.phi.norm_squared() * bound + t.q.norm();
        within &= bound <= limit * limit;
    }
    if within {
        return Ok(());
    }
    let r = rollout(prior);
    for (i, c) in r.covs.iter().enumerate() {
        if let Some(v) = c
            .diagonal()
            .iter()
            .find(|v| !(-limit * limit..=limit * limit).contains(*v))
        {
            return unstable(
                i,
                format!("a variance of {v:e}, beyond {:.0e}", limit * limit),
            );
        }
    }
    Ok(())
}

/// Roll out from the prior's initial Gaussian.
pub fn rollout(prior: &GaussMarkovPrior) -> Rollout {
    propagate(
        prior,
        prior.initial_mean().clone(),
        prior.initial_cov().clone(),
    )
}

/// Roll out from a known start state (zero initial covariance).
pub fn rollout_from(prior: &GaussMarkovPrior, start: &[f64]) -> Result<Rollout> {
    check_start(prior, start)?;
    let d = prior.state_dim();
    Ok(propagate(
        prior,
        DVector::from_column_slice(start),
        DMatrix::zeros(d, d),
    ))
}

fn draw(rng: &mut StdRng, chol: &DMatrix<f64>) -> DVector<f64> {
    let z = DVector::from_fn(chol.nrows(), |_, _| StandardNormal.sample(rng));
    chol * z
}

fn lower(m: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    m.clone().cholesky().map(|c| c.l()).ok_or_else(|| {
        Error::Numerical("a covariance of the prior is not positive definite".into())
    })
}

/// `count` random trajectories of the prior (seeded), from its initial Gaussian, or from
/// `start` when given. A `count` whose trajectories are above the memory budget is bad
/// input, refused before sampling.
pub fn sample(
    prior: &GaussMarkovPrior,
    count: usize,
    seed: u64,
    start: Option<&[f64]>,
) -> Result<Vec<Trajectory>> {
    if let Some(s) = start {
        check_start(prior, s)?;
    }
    let (d, n) = (prior.state_dim(), prior.steps() + 1);
    clamp_api::budget::require(
        crate::memory::trajectories_bytes(count, n, d),
        "samples",
        Location::Whole,
        &format!("{count} samples of {n} states of dimension {d}"),
    )?;
    let mut rng = StdRng::seed_from_u64(seed);
    let l0 = lower(prior.initial_cov())?;
    let lq = prior
        .transitions()
        .iter()
        .map(|t| lower(&t.q))
        .collect::<Result<Vec<_>>>()?;
    let mut out = Vec::with_capacity(count);
    for _ in 0..count {
        let mut states = DMatrix::zeros(d, n);
        let mut x = match start {
            Some(s) => DVector::from_column_slice(s),
            None => prior.initial_mean() + draw(&mut rng, &l0),
        };
        states.column_mut(0).copy_from(&x);
        for (i, (t, l)) in prior.transitions().iter().zip(&lq).enumerate() {
            x = &t.phi * &x + &t.u + draw(&mut rng, l);
            states.column_mut(i + 1).copy_from(&x);
        }
        out.push(Trajectory::new(
            prior.names().to_vec(),
            prior.times().to_vec(),
            states,
        )?);
    }
    Ok(out)
}
