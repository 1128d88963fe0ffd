//! A reproduction as every consumer reads it: the solution, what the no-tunnelling
//! refinement added ([`RefineReport`]), and its [`Assessment`] — the certified clearance
//! of the continuous path, the motion against limits, every event's residual in σ, and
//! the verdict. Every body reproduces through [`Setup`]: a [`Request`] (start, goal,
//! events) set up on a prior in a scene for a [`ReproductionBody`](crate::body::ReproductionBody),
//! solved into a [`Reproduction`] that `clamp reproduce` writes as its report
//! ([`report_json`]) and `clamp run` as a case of `metrics.json`. Underneath, a body in
//! task space is solved coarse to fine ([`solve_task`]), an arm in joint space
//! ([`crate::arm::ArmSetup`]); both end in the same refinement and assessment.

mod end;
mod report;
mod setup;

pub use end::{End, EndValue};
pub use report::{report_json, report_value, ReportInfo, REPORT_FORMAT, REPORT_VERSION};
pub use setup::{end_events, ArmOptions, Reproduction, Request, Setup};

use std::sync::Arc;

use crate::api::certificate::{certify_clearance_per_obstacle, Assessment, Thresholds};
use crate::api::{
    Body, EventContext, FactorGraph, GaussMarkovPrior, Likelihood, MapSolver, Result, Scene,
    Solution,
};
use crate::solvers::assess::{assess, AssessContext};
use crate::solvers::hold::{Held, HoldParams};
use crate::solvers::linearize::cost_by_kind;
use crate::solvers::problem::coarse::{self, CoarseStage, Coarsening, StagedReport};
use crate::solvers::refine::{refine, RefineParams, RefineReport};
use serde::Serialize;

/// What a reproduction must hold and how hard the solve works for it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Checks {
    /// The no-tunnelling refinement.
    pub refine: RefineParams,
    /// The verdict's thresholds.
    pub thresholds: Thresholds,
    /// Holding the start and goal at their targets when the solver lets them slip.
    pub hold: HoldParams,
}

/// A solved, refined and assessed reproduction.
#[derive(Debug, Clone)]
pub struct Reproduced {
    /// The solution (its report covers every solve of the refinement).
    pub solution: Solution,
    /// The coarse stage that started the first solve; `None` when solved directly.
    pub coarse: Option<CoarseStage>,
    /// What the refinement added.
    pub refine: RefineReport,
    /// Certificate and verdict.
    pub assessment: Assessment,
    /// The cost of the solution by factor kind (the refinement's checks included).
    pub cost_by_kind: Vec<(String, f64)>,
}

/// Solve `graph` (assembled from `prior`, `scene`, `body`, `events`) coarse to fine with
/// `solver`, refine it where the continuous path tunnels between checks, and assess it
/// in the exact `scene`.
#[allow(clippy::too_many_arguments)]
pub fn solve_task(
    mut graph: FactorGraph,
    prior: &GaussMarkovPrior,
    scene: Arc<Scene>,
    body: Arc<dyn Body>,
    events: &[Box<dyn Likelihood>],
    solver: &dyn MapSolver,
    coarsening: Coarsening,
    checks: &Checks,
) -> Result<Reproduced> {
    solve_task_in(
        &mut graph, prior, scene, body, events, solver, coarsening, checks,
    )
}

/// [`solve_task`] on a graph kept by the caller (to solve it again): the checks the
/// refinement adds are taken out again before it returns.
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve_task_in(
    graph: &mut FactorGraph,
    prior: &GaussMarkovPrior,
    scene: Arc<Scene>,
    body: Arc<dyn Body>,
    events: &[Box<dyn Likelihood>],
    solver: &dyn MapSolver,
    coarsening: Coarsening,
    checks: &Checks,
) -> Result<Reproduced> {
    let staged = coarse::solve(
        graph,
        prior,
        scene.clone(),
        body.clone(),
        events,
        solver,
        coarsening,
    )?;
    let ctx = EventContext {
        times: prior.times(),
        names: prior.names(),
        state_dim: prior.state_dim(),
        sdf: scene.clone(),
        body: body.clone(),
    };
    let mut done = finish(
        graph,
        staged.solution,
        solver,
        &scene,
        &ctx,
        events,
        None,
        checks,
    )?;
    done.coarse = staged.stage;
    Ok(done)
}

impl Reproduced {
    /// The solve report with its coarse stage, as reports write it (`solve` of
    /// `clamp reproduce`'s report, `report` of a case in `metrics.json`).
    pub fn report(&self) -> StagedReport {
        StagedReport {
            solve: self.solution.report.clone(),
            coarse: self.coarse.clone(),
        }
    }
}

/// Refine `solution` of `graph` and assess it: the shared end of every reproduction.
/// The checks the refinement adds to `graph` are taken out again before it returns.
#[allow(clippy::too_many_arguments)]
pub(crate) fn finish(
    graph: &mut FactorGraph,
    solution: Solution,
    solver: &dyn MapSolver,
    scene: &Scene,
    ctx: &EventContext<'_>,
    events: &[Box<dyn Likelihood>],
    limits: Option<&crate::api::certificate::Limits>,
    checks: &Checks,
) -> Result<Reproduced> {
    let base = graph.factors.len();
    let mut held = Held::new(graph);
    let refined = held
        .enforce(graph, solution, solver, &checks.hold)
        .and_then(|solution| refine(graph, solution, solver, scene, ctx, events, &checks.refine))
        .and_then(|(solution, refined)| {
            // The refinement's re-solves may let the events slip again.
            let solution = held.enforce(graph, solution, solver, &checks.hold)?;
            Ok((solution, refined))
        });
    held.release(graph);
    let done = refined.and_then(|(solution, refined)| {
        let assessment = assess(
            graph,
            &solution,
            scene,
            &AssessContext {
                body: ctx.body.as_ref(),
                names: ctx.names,
                times: ctx.times,
                limits,
            },
            checks.thresholds,
        )?;
        Ok(Reproduced {
            cost_by_kind: cost_by_kind(graph, &solution.states),
            solution,
            coarse: None,
            refine: refined,
            assessment,
        })
    });
    graph.factors.truncate(base);
    done
}

/// The certified clearance to one obstacle, for reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObstacleClearance {
    /// The obstacle's label.
    pub obstacle: String,
    /// Its shape name.
    pub shape: String,
    /// The smallest clearance of the continuous path to it (m; attained).
    pub clearance: f64,
    /// The path's clearance to it is certainly at least this (m).
    pub lower_bound: f64,
    /// Where: the interval and fraction of the Hermite curve, and the time (s).
    pub interval: usize,
    /// See `interval`.
    pub fraction: f64,
    /// See `interval`.
    pub time: f64,
}

/// The certified clearance of `states` to each obstacle of `scene`, in scene order.
pub fn obstacle_clearances(
    scene: &Scene,
    body: &dyn Body,
    states: &crate::api::nalgebra::DMatrix<f64>,
    times: &[f64],
) -> Result<Vec<ObstacleClearance>> {
    let per = certify_clearance_per_obstacle(
        scene,
        body,
        states,
        times,
        crate::api::certificate::DEFAULT_TOLERANCE,
    )?;
    Ok(per
        .into_iter()
        .zip(scene.obstacles())
        .map(|(c, o)| ObstacleClearance {
            obstacle: o.label().to_string(),
            shape: o.shape().name().to_string(),
            clearance: c.closest.clearance,
            lower_bound: c.lower_bound,
            interval: c.closest.interval,
            fraction: c.closest.fraction,
            time: c.closest.time,
        })
        .collect())
}

/// Thresholds from a word `key=value,...` (the keys of [`Thresholds`]), as given to
/// `origin` (a flag).
pub fn parse_thresholds(word: &str, origin: &str) -> Result<Thresholds> {
    let mut table = toml::Table::new();
    for (k, item) in word.split(',').filter(|w| !w.trim().is_empty()).enumerate() {
        let Some((key, value)) = item.split_once('=') else {
            return Err(crate::api::Error::input(
                origin,
                crate::api::Location::Field(format!("[{k}]")),
                crate::api::InputKind::InvalidValue,
                format!("found `{item}`, expected key=value"),
            ));
        };
        let v: f64 = value.trim().parse().map_err(|_| {
            crate::api::Error::input(
                origin,
                crate::api::Location::Field(key.trim().into()),
                crate::api::InputKind::NotANumber,
                format!("found `{}`, expected a number", value.trim()),
            )
        })?;
        table.insert(key.trim().to_string(), toml::Value::Float(v));
    }
    thresholds_from_table(&table, origin, "verdict")
}

/// Thresholds from a TOML table (an experiment's `verdict`), checked; `field` names it.
pub fn thresholds_from_table(table: &toml::Table, origin: &str, field: &str) -> Result<Thresholds> {
    let t: Thresholds =
        toml::Value::Table(table.clone())
            .try_into()
            .map_err(|e: toml::de::Error| {
                crate::api::Error::input(
                    origin,
                    crate::api::Location::Field(field.into()),
                    crate::api::InputKind::InvalidValue,
                    e.message().trim().to_string(),
                )
            })?;
    t.validate(origin)?;
    Ok(t)
}
