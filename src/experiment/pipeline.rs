//! The stages a case goes through, each a function both the checks before the work and
//! the work itself call: the case's start and goal, its check against a variant's grid
//! before learning ([`check_case`]), its set-up on the learned prior ([`setup`]: every
//! event built and assembled, an arm's initial guess computed) and its reproduction, the
//! same for every body.

use super::case::{case_field, PreparedCase};
use super::config::{Case, Experiment, Variant};
use super::data::Data;
use super::outcome::CaseOutcome;
use super::reproduce;
use crate::api::registry::Registry;
use crate::api::{Error, GaussMarkovPrior, Location, Result, Trajectory};
use crate::body::ReproductionBody;
use crate::prior::rollout;

/// The goal of a case without one, when the data says it before learning: the goal all
/// demos share (3-D data of the reaching scenario).
fn data_goal(data: &Data, dim: usize) -> Option<Vec<f64>> {
    data.goal.filter(|_| dim == 3).map(|g| g.to_vec())
}

/// The start and goal of a case on `prior`: the case's, else the prior's mean start and
/// the data's common goal (or the prior's mean end).
fn endpoints(data: &Data, prior: &GaussMarkovPrior, case: &Case) -> (Vec<f64>, Vec<f64>) {
    let d = prior.position_dim();
    let r = rollout(prior);
    let start = case
        .start
        .clone()
        .unwrap_or_else(|| r.means[0].as_slice()[..d].to_vec());
    let goal = case.goal.clone().unwrap_or_else(|| {
        data_goal(data, d).unwrap_or_else(|| r.means[r.means.len() - 1].as_slice()[..d].to_vec())
    });
    (start, goal)
}

/// Check a case for `variant` (reproduced by `body`) before any learning, against
/// `demos`, the variant's preprocessed demonstrations (their grid is the prior's), with
/// the goal the data gives when the case gives none ([`reproduce::check`]).
pub(super) fn check_case(
    exp: &Experiment,
    data: &Data,
    variant: &Variant,
    body: &ReproductionBody,
    demos: &[Trajectory],
    pc: &PreparedCase<'_>,
    registry: &Registry,
) -> Result<()> {
    let grid = &demos[0];
    let goal = pc
        .case
        .goal
        .clone()
        .or_else(|| data_goal(data, grid.position_dim()));
    reproduce::check(exp, variant, body, grid, pc, goal.as_deref(), registry)
}

/// A bad-input error of a case's set-up that names another origin than the experiment
/// (`body`, `initial guess`, ...), put under the case's field of the experiment file.
fn in_case(e: Error, exp: &Experiment, field: &str) -> Error {
    match e {
        Error::Input(ie) if !ie.origin.starts_with(&exp.origin) => Error::input(
            exp.origin.clone(),
            Location::Field(field.to_string()),
            ie.kind,
            format!("{}{}: {}", ie.origin, ie.location, ie.message),
        ),
        other => other,
    }
}

/// Set a case up on the variant's learned `prior` for `body`: its start and goal
/// resolved, every event built and checked, the problem assembled (and an arm's initial
/// guess computed).
pub(super) fn setup(
    exp: &Experiment,
    data: &Data,
    variant: &Variant,
    body: &ReproductionBody,
    prior: &GaussMarkovPrior,
    pc: &PreparedCase<'_>,
    registry: &Registry,
) -> Result<reproduce::CaseSetup> {
    let (start, goal) = endpoints(data, prior, pc.case);
    reproduce::setup(exp, variant, body, prior, pc, start, goal, registry)
        .map_err(|e| in_case(e, exp, &case_field(variant, pc.case)))
}

/// Reproduce a case with the variant's learned `prior` and `body`: set it up and solve.
pub(super) fn reproduce(
    exp: &Experiment,
    data: &Data,
    variant: &Variant,
    body: &ReproductionBody,
    prior: &GaussMarkovPrior,
    pc: &PreparedCase<'_>,
    registry: &Registry,
) -> Result<CaseOutcome> {
    let s = setup(exp, data, variant, body, prior, pc, registry)?;
    reproduce::solve(s, variant, pc, registry)
}
