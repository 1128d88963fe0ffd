//! What a run produces per variant and per case: the learned priors with their metrics,
//! and every case's solution, certificate, verdict and path metrics.

use serde::Serialize;

use super::metrics::{path_metrics, PathMetrics};
use crate::api::certificate::Assessment;
use crate::api::nalgebra::{DMatrix, Vector3};
use crate::api::{GaussMarkovPrior, LearnReport, PointBody, Trajectory};
use crate::arm::InitialGuess;
use crate::prior::rollout;
use crate::solvers::problem::coarse::StagedReport;
use crate::solvers::refine::RefineReport;

/// The prior's mean path and how it compares with the straight path between its ends.
#[derive(Debug, Clone, Serialize)]
pub struct PriorMetrics {
    /// Number of demos the prior was learned from.
    pub demos: usize,
    /// Metrics of the mean rollout against the straight line from its start to its end,
    /// in a room without obstacles.
    pub mean_path: PathMetrics,
}

/// The outcome of one case of one variant.
#[derive(Debug, Clone, Serialize)]
pub struct CaseOutcome {
    /// Case name.
    pub case: String,
    /// Start used (m).
    pub start: Vec<f64>,
    /// Goal used (m).
    pub goal: Vec<f64>,
    /// The solve report, with the coarse stage that started the solve.
    pub report: StagedReport,
    /// Path metrics in the case's room.
    pub metrics: PathMetrics,
    /// Final cost by factor kind.
    pub cost_by_kind: Vec<(String, f64)>,
    /// The checks the no-tunnelling refinement added.
    pub refine: RefineReport,
    /// Certificate and verdict.
    pub assessment: Assessment,
    /// The via-points of the case, `(t, position)`.
    pub via: Vec<(f64, Vec<f64>)>,
    /// How many solves it took (more than 1 when an arm retried).
    pub attempts: usize,
    /// An arm's initial guess the kept solution was solved from (absent in task space).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub initial: Option<InitialGuess>,
    /// An arm's start and goal configurations, 0 the quickest pair (absent in task
    /// space; [`crate::arm::ArmReproduction::endpoints`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub endpoints: Option<usize>,
    /// The reproduced trajectory (joint space for a robot body).
    #[serde(skip)]
    pub trajectory: Trajectory,
    /// The end-effector path, for a robot body (whole-arm reproduction).
    #[serde(skip)]
    pub end_effector: Option<Trajectory>,
}

/// The outcome of one variant.
pub struct VariantOutcome {
    /// Variant name.
    pub name: String,
    /// The chain of a robot body (for its figures); `None` in task space.
    pub robot: Option<crate::jaco2::Robot>,
    /// The preprocessed demos.
    pub trajectories: Vec<Trajectory>,
    /// Weight of every state of every demo.
    pub weights: Vec<Vec<f64>>,
    /// The prior after each update (incremental learners) or the one prior (batch); the
    /// last is the final prior.
    pub priors: Vec<GaussMarkovPrior>,
    /// Metrics of each prior in `priors`.
    pub prior_metrics: Vec<PriorMetrics>,
    /// The learner's report.
    pub report: LearnReport,
    /// Case outcomes in case order.
    pub cases: Vec<CaseOutcome>,
}

/// A position as a point in 3-D (2-D positions lie in `z = 0`).
pub(super) fn xyz(v: &[f64]) -> Vector3<f64> {
    PointBody::point(v)
}

/// The metrics of `prior`'s mean path, learned from `demos` demos.
pub(super) fn prior_metrics(prior: &GaussMarkovPrior, demos: usize) -> PriorMetrics {
    let r = rollout(prior);
    let d = prior.position_dim();
    let states = DMatrix::from_fn(2 * d, r.means.len(), |k, i| r.means[i][k]);
    let n = r.means.len() - 1;
    let (a, b) = (
        xyz(&r.means[0].as_slice()[..d]),
        xyz(&r.means[n].as_slice()[..d]),
    );
    PriorMetrics {
        demos,
        mean_path: path_metrics(&states, prior.times(), &a, &b, &[], None),
    }
}

/// The metrics of every prior of a variant: after each update of an incremental learner
/// (`k + 1` demos), or the one prior of all `demos`.
pub(super) fn all_prior_metrics(priors: &[GaussMarkovPrior], demos: usize) -> Vec<PriorMetrics> {
    priors
        .iter()
        .enumerate()
        .map(|(k, p)| prior_metrics(p, if priors.len() == 1 { demos } else { k + 1 }))
        .collect()
}
