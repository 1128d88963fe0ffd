//! The stages a case goes through, each a function both the checks before the work and
//! the work itself call: the case's start and goal, its check against a variant's grid
//! before learning ([`check_case`]), its set-up on the learned prior ([`setup`]: every
//! event built and assembled, the arm's initial guess computed) and its reproduction.

use super::case::{case_field, PreparedCase};
use super::config::{Case, Experiment, Variant};
use super::data::Data;
use super::outcome::CaseOutcome;
use super::{arm_case, task_case};
use crate::api::registry::Registry;
use crate::api::{
    BodyContext, Error, EventContext, GaussMarkovPrior, Location, Result, Trajectory,
};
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

/// Check a case for `variant` before any learning, against `demos`, the variant's
/// preprocessed demonstrations (their grid is the prior's): every event the case will
/// have that is known now (the start and goal it gives, its via-points, the variant's and
/// its own events) makes its factors on that grid, in the case's scene, with the
/// variant's body — the same calls the reproduction makes, so a start of the wrong
/// dimension or inside an obstacle, or a via-point off the grid, is refused here.
pub(super) fn check_case(
    exp: &Experiment,
    data: &Data,
    variant: &Variant,
    demos: &[Trajectory],
    pc: &PreparedCase<'_>,
    registry: &Registry,
) -> Result<()> {
    if variant.whole_arm() {
        return arm_case::check(exp, variant, pc);
    }
    let grid = &demos[0];
    let d = grid.position_dim();
    let goal = pc.case.goal.clone().or_else(|| data_goal(data, d));
    let events = task_case::case_events(
        exp,
        variant,
        pc,
        pc.case.start.as_deref(),
        goal.as_deref(),
        registry,
    )?;
    let ctx = EventContext {
        times: grid.times(),
        names: grid.names(),
        state_dim: 2 * d,
        sdf: pc.scene.clone(),
        body: registry
            .body(&variant.choices.body, &BodyContext { position_dim: d })?
            .into(),
    };
    for e in &events {
        e.factors(&ctx)?;
    }
    Ok(())
}

/// A case set up on a variant's prior, ready to solve.
pub(super) enum Setup {
    /// Task space.
    Task(task_case::TaskSetup),
    /// The whole arm.
    Arm(Box<arm_case::ArmCase>),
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

/// Set a case up on the variant's learned `prior`: its start and goal resolved, every
/// event built and checked, the graph assembled (and the arm's initial guess computed).
pub(super) fn setup(
    exp: &Experiment,
    data: &Data,
    variant: &Variant,
    prior: &GaussMarkovPrior,
    pc: &PreparedCase<'_>,
    registry: &Registry,
) -> Result<Setup> {
    let (start, goal) = endpoints(data, prior, pc.case);
    let done = if variant.whole_arm() {
        arm_case::setup(exp, variant, prior, pc, start, goal, registry)
            .map(|a| Setup::Arm(Box::new(a)))
    } else {
        task_case::setup(exp, variant, prior, pc, start, goal, registry).map(Setup::Task)
    };
    done.map_err(|e| in_case(e, exp, &case_field(variant, pc.index)))
}

/// Reproduce a case with the variant's learned `prior`: set it up and solve it.
pub(super) fn reproduce(
    exp: &Experiment,
    data: &Data,
    variant: &Variant,
    prior: &GaussMarkovPrior,
    pc: &PreparedCase<'_>,
    registry: &Registry,
) -> Result<CaseOutcome> {
    match setup(exp, data, variant, prior, pc, registry)? {
        Setup::Task(s) => task_case::solve(s, variant, prior, pc, registry),
        Setup::Arm(a) => arm_case::solve(*a, variant, pc, registry),
    }
}
