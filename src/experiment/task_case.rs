//! A case reproduced in task space (a point body): the case's events — start, goal,
//! via-points, the variant's and the case's own — on the prior's grid, solved coarse to
//! fine, refined against tunnelling and assessed.

use std::sync::Arc;

use super::case::{case_field, PreparedCase};
use super::config::{Experiment, Variant};
use super::metrics::path_metrics;
use super::outcome::{xyz, CaseOutcome};
use crate::api::registry::Registry;
use crate::api::{
    Body, BodyContext, FactorGraph, GaussMarkovPrior, Likelihood, Result, Trajectory,
};
use crate::reproduction::{obstacle_clearances, solve_task};
use crate::solvers::events::{GoalEvent, StartEvent, Target, ViaPointEvent};
use crate::solvers::problem::assemble;

/// The events of a task-space case: its start and goal (each when known), its
/// via-points, the variant's events and the case's own. Their errors name the case's
/// fields (`variant[k].case[i].start`, ...).
pub(super) fn case_events(
    exp: &Experiment,
    variant: &Variant,
    pc: &PreparedCase<'_>,
    start: Option<&[f64]>,
    goal: Option<&[f64]>,
    registry: &Registry,
) -> Result<Vec<Box<dyn Likelihood>>> {
    let field = case_field(variant, pc.index);
    let mut events: Vec<Box<dyn Likelihood>> = Vec::new();
    let origin = exp.origin.as_str();
    if let Some(s) = start {
        let target = Target::State(s.to_vec());
        let event = StartEvent::at(&target, origin, &format!("{field}.start"))?;
        events.push(Box::new(event));
    }
    if let Some(g) = goal {
        let target = Target::State(g.to_vec());
        let event = GoalEvent::at(&target, origin, &format!("{field}.goal"))?;
        events.push(Box::new(event));
    }
    for (k, (time, pos)) in pc.case.via.iter().enumerate() {
        let event = ViaPointEvent::at(*time, pos, origin, &format!("{field}.via[{k}]"))?;
        events.push(Box::new(event));
    }
    for e in variant.choices.events.iter().chain(&pc.case.events) {
        events.push(registry.likelihood(e)?);
    }
    Ok(events)
}

/// A task-space case assembled and ready to solve.
pub(super) struct TaskSetup {
    graph: FactorGraph,
    events: Vec<Box<dyn Likelihood>>,
    body: Arc<dyn Body>,
    start: Vec<f64>,
    goal: Vec<f64>,
}

/// Build the case's events and assemble its graph on `prior` (every check of the events
/// against the prior, the scene and the body happens here).
pub(super) fn setup(
    exp: &Experiment,
    variant: &Variant,
    prior: &GaussMarkovPrior,
    pc: &PreparedCase<'_>,
    start: Vec<f64>,
    goal: Vec<f64>,
    registry: &Registry,
) -> Result<TaskSetup> {
    let events = case_events(exp, variant, pc, Some(&start), Some(&goal), registry)?;
    let ctx = BodyContext {
        position_dim: prior.position_dim(),
    };
    let body: Arc<dyn Body> = registry.body(&variant.choices.body, &ctx)?.into();
    let graph = assemble(prior, pc.scene.clone(), body.clone(), &events)?;
    Ok(TaskSetup {
        graph,
        events,
        body,
        start,
        goal,
    })
}

/// Solve an assembled case, refine, assess and measure it.
pub(super) fn solve(
    s: TaskSetup,
    variant: &Variant,
    prior: &GaussMarkovPrior,
    pc: &PreparedCase<'_>,
    registry: &Registry,
) -> Result<CaseOutcome> {
    let c = &variant.choices;
    let solver = registry.solver(&c.solver)?;
    let done = solve_task(
        s.graph,
        prior,
        pc.scene.clone(),
        s.body.clone(),
        &s.events,
        solver.as_ref(),
        c.coarse,
        &c.checks,
    )?;
    let states = &done.solution.states;
    let clearances = obstacle_clearances(&pc.scene, s.body.as_ref(), states, prior.times())?;
    let metrics = path_metrics(
        states,
        prior.times(),
        &xyz(&s.start),
        &xyz(&s.goal),
        &clearances,
        Some(&done.assessment),
    );
    let report = done.report();
    let trajectory = Trajectory::new(
        prior.names().to_vec(),
        prior.times().to_vec(),
        done.solution.states,
    )?;
    Ok(CaseOutcome {
        case: pc.case.name.clone(),
        start: s.start,
        goal: s.goal,
        report,
        metrics,
        cost_by_kind: done.cost_by_kind,
        refine: done.refine,
        assessment: done.assessment,
        via: pc.case.via.clone(),
        trajectory,
        end_effector: None,
    })
}
