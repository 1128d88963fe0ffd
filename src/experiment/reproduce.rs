//! A case reproduced by its variant's body — the point, a body plugin, the JACO2, any
//! URDF arm — through the one reproduction path ([`Setup`]) that `clamp reproduce` takes:
//! the case's start and goal (an arm's: 3 values for the end effector, as many as it has
//! joints for a configuration), its via-points (task space), the variant's and the
//! case's events; solved, refined, assessed and measured on its task-space path.

use super::case::{case_field, PreparedCase};
use super::config::{err, Experiment, Variant};
use super::metrics::path_metrics;
use super::outcome::CaseOutcome;
use crate::api::registry::Registry;
use crate::api::{EventContext, GaussMarkovPrior, InputKind, Likelihood, Result, Trajectory};
use crate::body::ReproductionBody;
use crate::reproduction::{end_events, End, Request, Setup};
use crate::solvers::events::ViaPointEvent;

/// The case's events besides its start and goal: its via-points, the variant's events
/// and the case's own. Errors name the case's fields (`variant[k].case[i].via[0]`, ...).
fn other_events(
    exp: &Experiment,
    variant: &Variant,
    pc: &PreparedCase<'_>,
    registry: &Registry,
) -> Result<Vec<Box<dyn Likelihood>>> {
    let field = case_field(variant, pc.case);
    let mut events: Vec<Box<dyn Likelihood>> = Vec::new();
    for (k, (time, pos)) in pc.case.via.iter().enumerate() {
        let event = ViaPointEvent::at(*time, pos, &exp.origin, &format!("{field}.via[{k}]"))?;
        events.push(Box::new(event));
    }
    for e in variant.choices.events.iter().chain(&pc.case.events) {
        events.push(registry.likelihood(e)?);
    }
    Ok(events)
}

/// The case's start and goal for `body` (each when known), named by their fields.
fn ends(
    exp: &Experiment,
    variant: &Variant,
    pc: &PreparedCase<'_>,
    body: &ReproductionBody,
    start: Option<&[f64]>,
    goal: Option<&[f64]>,
) -> Result<(Option<End>, Option<End>)> {
    let field = case_field(variant, pc.case);
    let end = |v: Option<&[f64]>, key: &str| {
        v.map(|v| End::by_count(v.to_vec(), body, &exp.origin, &format!("{field}.{key}")))
            .transpose()
    };
    Ok((end(start, "start")?, end(goal, "goal")?))
}

/// Check a case before any learning, on `grid` (a preprocessed demo of the variant: the
/// prior's grid): the start and goal it gives (`goal`: the case's or the data's) are of
/// the body's dimension; in task space every event it will have makes its factors on the
/// grid in the case's scene — the calls the reproduction makes, so a start inside an
/// obstacle or a via-point off the grid is refused here. A robot body takes no
/// via-points (they would be joint angles).
pub(super) fn check(
    exp: &Experiment,
    variant: &Variant,
    body: &ReproductionBody,
    grid: &Trajectory,
    pc: &PreparedCase<'_>,
    goal: Option<&[f64]>,
    registry: &Registry,
) -> Result<()> {
    let (start, goal) = ends(exp, variant, pc, body, pc.case.start.as_deref(), goal)?;
    if body.robot().is_some() {
        if !pc.case.via.is_empty() {
            return Err(err(
                &exp.origin,
                &format!("{}.via", case_field(variant, pc.case)),
                InputKind::InvalidValue,
                "via-points are not supported with a robot body (they would be joint angles)",
            ));
        }
        return Ok(());
    }
    let mut events = end_events(start.as_ref(), goal.as_ref())?;
    events.extend(other_events(exp, variant, pc, registry)?);
    let ctx = EventContext {
        times: grid.times(),
        names: grid.names(),
        state_dim: 2 * grid.position_dim(),
        sdf: pc.scene.clone(),
        body: body.body(),
    };
    for e in &events {
        e.factors(&ctx)?;
    }
    Ok(())
}

/// A case set up on its variant's prior, with the start and goal it uses.
pub(super) struct CaseSetup {
    setup: Setup,
    start: Vec<f64>,
    goal: Vec<f64>,
}

/// Set the case up for `body` on `prior` from `start` to `goal` (resolved: the case's or
/// the defaults): every event built and checked, the problem assembled, an arm's initial
/// guess computed.
#[allow(clippy::too_many_arguments)]
pub(super) fn setup(
    exp: &Experiment,
    variant: &Variant,
    body: &ReproductionBody,
    prior: &GaussMarkovPrior,
    pc: &PreparedCase<'_>,
    start: Vec<f64>,
    goal: Vec<f64>,
    registry: &Registry,
) -> Result<CaseSetup> {
    let (s, g) = ends(exp, variant, pc, body, Some(&start), Some(&goal))?;
    let mut request = Request::new(s, g);
    request.events = other_events(exp, variant, pc, registry)?;
    request.coarse = variant.choices.coarse;
    let setup = Setup::new(prior, pc.scene.clone(), body, request)?;
    Ok(CaseSetup { setup, start, goal })
}

/// Solve a set-up case, refine, assess and measure it on its task-space path.
pub(super) fn solve(
    c: CaseSetup,
    variant: &Variant,
    pc: &PreparedCase<'_>,
    registry: &Registry,
) -> Result<CaseOutcome> {
    let CaseSetup {
        mut setup,
        start,
        goal,
    } = c;
    let choices = &variant.choices;
    let solver = registry.solver(&choices.solver)?;
    let r = setup.solve(solver.as_ref(), &choices.checks)?;
    let (a, b) = setup.task_ends(&r);
    let path = r.path();
    let metrics = path_metrics(
        path.states(),
        path.times(),
        &a,
        &b,
        &r.clearances,
        Some(&r.assessment),
    );
    Ok(CaseOutcome {
        case: pc.case.name.clone(),
        start,
        goal,
        report: r.report,
        metrics,
        cost_by_kind: r.cost_by_kind,
        refine: r.refine,
        assessment: r.assessment,
        via: pc.case.via.clone(),
        attempts: r.attempts,
        initial: r.initial,
        endpoints: r.endpoints,
        trajectory: r.trajectory,
        end_effector: r.end_effector,
    })
}
