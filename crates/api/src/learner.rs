//! [`PriorLearner`] and [`IncrementalLearner`]: demonstrations and weights in, a
//! [`GaussMarkovPrior`] out (paper §IV).

use serde::Serialize;

use crate::error::Result;
use crate::prior::GaussMarkovPrior;
use crate::trajectory::Trajectory;

/// One regularisation a learner applied to keep the prior finite and positive definite.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Regularisation {
    /// The step whose transition was regularised (`Some(i)`: transition `i → i+1`), or
    /// `None` for the initial Gaussian.
    pub step: Option<usize>,
    /// What was done, e.g. `"variance floor on Q"`.
    pub what: String,
    /// How much: the largest value added to a diagonal, or the factor applied.
    pub amount: f64,
}

/// What a learner did besides the plain estimate.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct LearnReport {
    /// The learner's name.
    pub learner: String,
    /// Number of demonstrations learned from.
    pub demos: usize,
    /// Every regularisation applied, in step order.
    pub regularisations: Vec<Regularisation>,
    /// Free-form remarks (e.g. steps where all weights were zero).
    pub notes: Vec<String>,
}

/// A learned prior with the report of how it was learned.
#[derive(Debug, Clone)]
pub struct Learned {
    /// The prior: finite, with symmetric positive definite covariances.
    pub prior: GaussMarkovPrior,
    /// How it was learned.
    pub report: LearnReport,
}

/// Learns a prior from time-aligned demonstrations.
///
/// `demos` all have the same coordinates and the same number `N+1` of states (step `i` of
/// every demo is the same phase of the motion); `weights[k][i]` is the importance weight of
/// state `i` of demo `k`, in `[0, 1]`.
pub trait PriorLearner: Send + Sync {
    /// Learn a prior from all demos at once.
    fn learn(&self, demos: &[Trajectory], weights: &[Vec<f64>]) -> Result<Learned>;

    /// A fresh incremental learner with the same parameters, if this learner can learn
    /// one demonstration at a time.
    fn incremental(&self) -> Option<Box<dyn IncrementalLearner>> {
        None
    }

    /// An incremental learner resumed from a saved [`IncrementalLearner::state`], if this
    /// learner is incremental. `origin` names the state's source in errors.
    fn resume(
        &self,
        _state: &serde_json::Value,
        _origin: &str,
    ) -> Option<Result<Box<dyn IncrementalLearner>>> {
        None
    }
}

/// Learns a prior one weighted demonstration at a time; its memory does not grow with the
/// number of demonstrations.
pub trait IncrementalLearner: Send {
    /// Assimilate one demo with its per-state weights.
    fn assimilate(&mut self, demo: &Trajectory, weights: &[f64]) -> Result<()>;

    /// Number of demos assimilated so far.
    fn count(&self) -> usize;

    /// The prior given everything assimilated so far.
    fn prior(&self) -> Result<Learned>;

    /// The learner's state as JSON (with its own `format` and `version`), so learning can
    /// stop and resume.
    fn state(&self) -> serde_json::Value;
}
