//! Collecting what a learner regularised, and turning block estimates into a validated
//! [`GaussMarkovPrior`].

use clamp_api::nalgebra::{DMatrix, DVector};
use clamp_api::{
    Error, GaussMarkovPrior, InputKind, LearnReport, Learned, Location, Regularisation, Result,
    Trajectory, Transition,
};

use crate::floor::apply_floor;
use crate::magnitude::check_learned_together;
use crate::memory::prior_bytes;
use crate::moments::{Moments, MomentsFallback};
use clamp_api::budget::require;
use clamp_api::trajectory::check_names;

/// Regularisation kinds, as written in reports.
pub mod what {
    /// Q or Σ0 raised to the variance floor.
    pub const FLOOR_Q: &str = "variance floor on Q";
    /// Σ0 raised to the variance floor.
    pub const FLOOR_SIGMA0: &str = "variance floor on Σ0";
    /// All weights zero: uniform weights used at this step (amount: number of demos).
    pub const UNIFORM: &str = "all weights zero: uniform weights used";
    /// Weights summing to less than `min_weight`: uniform weights used at this step
    /// (amount: the sum of the weights).
    pub const WEAK: &str = "weights sum below min_weight: uniform weights used";
    /// z ≤ 0: Q from the unweighted residuals.
    pub const UNWEIGHTED_Q: &str = "z ≤ 0 (one effective demo): Q from unweighted residuals";
    /// z ≤ 0 with a single demo: Q is the floor.
    pub const SINGLE_Q: &str = "single demo: no residual spread, Q is the floor";
    /// The ridge was raised so that the normal equations factor.
    pub const RIDGE: &str = "ridge raised to factor the normal equations";
}

/// A growing report; entries with the same step and kind merge (largest amount kept).
#[derive(Debug, Default)]
pub struct Report {
    regs: Vec<Regularisation>,
    notes: Vec<String>,
}

impl Report {
    /// Record a regularisation.
    pub fn add(&mut self, step: Option<usize>, what: &str, amount: f64) {
        if let Some(r) = self
            .regs
            .iter_mut()
            .rev()
            .take(8)
            .find(|r| r.step == step && r.what == what)
        {
            r.amount = r.amount.max(amount);
            return;
        }
        self.regs.push(Regularisation {
            step,
            what: what.to_string(),
            amount,
        });
    }

    /// Record a remark.
    pub fn note(&mut self, s: impl Into<String>) {
        self.notes.push(s.into());
    }

    /// The finished report.
    pub fn finish(mut self, learner: &str, demos: usize) -> LearnReport {
        self.regs.sort_by_key(|r| r.step.map_or(0, |s| s + 1));
        LearnReport {
            learner: learner.to_string(),
            demos,
            regularisations: self.regs,
            notes: self.notes,
        }
    }
}

/// Report that `step` (`None`: the first state) falls back to uniform weights because its
/// weights sum to `sum_w` over `demos` demos: [`what::UNIFORM`] when all are zero, else
/// [`what::WEAK`].
pub fn report_uniform(report: &mut Report, step: Option<usize>, sum_w: f64, demos: f64) {
    if sum_w <= 0.0 {
        report.add(step, what::UNIFORM, demos);
    } else {
        report.add(step, what::WEAK, sum_w);
    }
}

/// The initial Gaussian from the first-state moments (uniform weights when they sum to
/// less than `min_weight`), floored, fallbacks reported.
pub fn initial_gaussian(
    moments: &Moments,
    floor: &[f64],
    min_weight: f64,
    report: &mut Report,
) -> (DVector<f64>, DMatrix<f64>) {
    let (mean, mut cov, fb) = moments.estimate(min_weight);
    match fb {
        MomentsFallback::None => {}
        MomentsFallback::AllWeightsZero | MomentsFallback::WeakWeights => {
            report_uniform(report, None, moments.sum_w, moments.count)
        }
        MomentsFallback::OneEffective => report.add(
            None,
            "z ≤ 0 (one effective demo): Σ0 from unweighted first states",
            0.0,
        ),
        MomentsFallback::Single => report.add(None, "single demo: Σ0 is the floor", 0.0),
    }
    if let Some(a) = apply_floor(&mut cov, floor) {
        report.add(None, what::FLOOR_SIGMA0, a);
    }
    (mean, cov)
}

/// Write a block estimate (`Φ̃_b = [u_b Φ_b]`, `p × (p+1)`, and `Q_b`) into the full
/// transition at the block's state indices.
pub fn scatter_block(
    tr: &mut Transition,
    idx: &[usize],
    phi_tilde: &DMatrix<f64>,
    q: &DMatrix<f64>,
) {
    for (r, &gr) in idx.iter().enumerate() {
        tr.u[gr] = phi_tilde[(r, 0)];
        for (c, &gc) in idx.iter().enumerate() {
            tr.phi[(gr, gc)] = phi_tilde[(r, c + 1)];
            tr.q[(gr, gc)] = q[(r, c)];
        }
    }
}

/// A zero transition of dimension `dim`.
pub fn zero_transition(dim: usize) -> Transition {
    Transition {
        phi: DMatrix::zeros(dim, dim),
        u: DVector::zeros(dim),
        q: DMatrix::zeros(dim, dim),
    }
}

/// Validate the assembled prior; a failure here is a bug of the learner (numerical).
pub fn finish(
    template: &Trajectory,
    mean: DVector<f64>,
    cov: DMatrix<f64>,
    transitions: Vec<Transition>,
    report: LearnReport,
) -> Result<Learned> {
    // Σ0 and every Q left the floor, which factors them: no second Cholesky here.
    let prior = GaussMarkovPrior::new_factored(
        "learned prior",
        template.names().to_vec(),
        template.times().to_vec(),
        mean,
        cov,
        transitions,
    )
    .map_err(|e| Error::Numerical(format!("the learner produced an invalid prior: {e}")))?;
    crate::rollout::check_rollout(&prior)?;
    Ok(Learned { prior, report })
}

/// Check demos and weights: at least one demo, names as tables write them, the same
/// names and grid for all, one weight in `[0, 1]` per state (the learners' fallbacks and
/// a saved state's consistency rest on it), and states whose squares sum to what the
/// learners can hold ([`crate::magnitude`]); the prior they will make must fit the
/// memory budget ([`crate::memory`]).
pub fn check_inputs(demos: &[Trajectory], weights: &[Vec<f64>]) -> Result<()> {
    let bad =
        |loc: Location, kind, msg: String| Err(Error::input("demonstrations", loc, kind, msg));
    let Some(first) = demos.first() else {
        return bad(
            Location::Whole,
            InputKind::TooFewRows,
            "at least one demonstration is needed".into(),
        );
    };
    if first.len() < 2 {
        return bad(
            Location::Whole,
            InputKind::TooFewRows,
            "a demonstration needs at least 2 states to learn a transition".into(),
        );
    }
    let (steps, dim) = (first.len() - 1, first.state_dim());
    require(
        prior_bytes(steps, dim),
        "demonstrations",
        Location::Whole,
        &format!("a prior of {steps} steps of state dimension {dim} ({dim}×{dim} blocks Φ and Q per step)"),
    )?;
    if weights.len() != demos.len() {
        return bad(
            Location::Field("weights".into()),
            InputKind::DimensionMismatch,
            format!("{} weight rows for {} demos", weights.len(), demos.len()),
        );
    }
    for (k, (d, w)) in demos.iter().zip(weights).enumerate() {
        check_names(d.names(), &format!("demonstrations[{k}]"))?;
        if d.names() != first.names() || d.len() != first.len() {
            return bad(
                Location::Field(format!("demos[{k}]")),
                InputKind::DimensionMismatch,
                format!(
                "{} states of [{}], demo 0 has {} states of [{}] (preprocess them onto one grid)",
                d.len(), d.names().join(", "), first.len(), first.names().join(", ")),
            );
        }
        if w.len() != d.len() {
            return bad(
                Location::Field(format!("weights[{k}]")),
                InputKind::DimensionMismatch,
                format!("{} weights for {} states", w.len(), d.len()),
            );
        }
        if let Some(i) = w.iter().position(|v| !(0.0..=1.0).contains(v)) {
            return bad(
                Location::Field(format!("weights[{k}][{i}]")),
                InputKind::InvalidValue,
                format!("found {}, expected a weight in [0, 1]", w[i]),
            );
        }
    }
    check_learned_together(
        demos,
        &|k| format!("demonstrations[{k}]"),
        "state",
        &mut vec![0.0; first.state_dim()],
    )
}
