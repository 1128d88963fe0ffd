//! One variant of an experiment, start to end: preprocess, weigh, learn (recording the
//! prior after every update of an incremental learner), and reproduce every case.

use std::sync::Arc;

use serde::Serialize;

use super::body::build_body;
use super::config::{err, Case, Experiment, Variant};
use super::data::Data;
use super::metrics::{path_metrics, PathMetrics};
use crate::api::certificate::Assessment;
use crate::api::nalgebra::{DMatrix, Vector3};
use crate::api::registry::{PluginSpec, Registry};
use crate::api::{
    GaussMarkovPrior, InputKind, LearnReport, Likelihood, PointBody, Result, Scene, SolveReport,
    Trajectory,
};
use crate::prior::{preprocess, rollout, Preprocessing};
use crate::reproduction::{obstacle_clearances, solve_task};
use crate::solvers::problem::assemble;
use crate::solvers::refine::RefineReport;

/// Preprocessing options from a `[preprocess]` table.
pub fn preprocessing(t: &toml::Table, origin: &str) -> Result<Preprocessing> {
    toml::Value::Table(t.clone())
        .try_into()
        .map_err(|e: toml::de::Error| {
            err(
                origin,
                "preprocess",
                InputKind::InvalidValue,
                e.message().to_string(),
            )
        })
}

/// A case ready to run: its index in the experiment, the case and its scene.
pub struct PreparedCase<'a> {
    /// Index in the experiment's case list.
    pub index: usize,
    /// The case.
    pub case: &'a Case,
    /// Its scene.
    pub scene: Arc<Scene>,
}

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
    /// The solve report.
    pub report: SolveReport,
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

fn xyz(v: &[f64]) -> Vector3<f64> {
    PointBody::point(v)
}

fn prior_metrics(prior: &GaussMarkovPrior, demos: usize) -> PriorMetrics {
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

fn event(
    name: &str,
    table: toml::Table,
    origin: &str,
    field: &str,
    registry: &Registry,
) -> Result<Box<dyn Likelihood>> {
    registry.likelihood(&PluginSpec {
        name: name.into(),
        table,
        origin: origin.into(),
        prefix: field.into(),
        textual: false,
    })
}

fn list(v: &[f64]) -> toml::Value {
    toml::Value::Array(v.iter().map(|x| toml::Value::Float(*x)).collect())
}

/// What learning produced: the preprocessed demos, their weights, the prior after each
/// update and the learner's report.
struct Learning {
    trajectories: Vec<Trajectory>,
    weights: Vec<Vec<f64>>,
    priors: Vec<GaussMarkovPrior>,
    report: LearnReport,
}

/// Learn the variant's prior(s) from the data.
fn learn(
    exp: &Experiment,
    data: &Data,
    variant: &Variant,
    registry: &Registry,
) -> Result<Learning> {
    let c = &variant.choices;
    let opts = preprocessing(&c.preprocess, &exp.origin)?;
    let trajectories = preprocess(&data.demos, &opts)?;
    let weight = registry.weight(&c.weight)?;
    let weights = trajectories
        .iter()
        .zip(&data.demos)
        .map(|(t, demo)| {
            let empty = Scene::empty();
            let scene = demo.scene().map_or(&empty, |s| s.as_ref());
            let body = PointBody::new(t.position_dim(), 0.0);
            Ok(
                crate::weights::weigh_trajectory_with(weight.as_ref(), t, scene, &body)?
                    .into_iter()
                    .map(|w| w.weight)
                    .collect(),
            )
        })
        .collect::<Result<Vec<Vec<f64>>>>()?;
    let learner = registry.learner(&c.learner)?;
    let (priors, report) = match learner.incremental() {
        Some(mut inc) => {
            let mut priors = Vec::new();
            let mut report = LearnReport::default();
            for (t, w) in trajectories.iter().zip(&weights) {
                inc.assimilate(t, w)?;
                let l = inc.prior()?;
                priors.push(l.prior);
                report = l.report;
            }
            (priors, report)
        }
        None => {
            let l = learner.learn(&trajectories, &weights)?;
            (vec![l.prior], l.report)
        }
    };
    Ok(Learning {
        trajectories,
        weights,
        priors,
        report,
    })
}

/// Reproduce one case with the variant's final prior.
fn reproduce(
    exp: &Experiment,
    data: &Data,
    variant: &Variant,
    prior: &GaussMarkovPrior,
    pc: &PreparedCase<'_>,
    registry: &Registry,
) -> Result<CaseOutcome> {
    let c = &variant.choices;
    let d = prior.position_dim();
    let field = format!("case[{}]", pc.index + 1);
    let r = rollout(prior);
    let mean_start = r.means[0].as_slice()[..d].to_vec();
    let mean_goal = match data.goal {
        Some(g) if d == 3 => g.to_vec(),
        _ => r.means[r.means.len() - 1].as_slice()[..d].to_vec(),
    };
    let start = pc.case.start.clone().unwrap_or(mean_start);
    let goal = pc.case.goal.clone().unwrap_or(mean_goal);
    if c.body.name == "jaco2" {
        return super::arm_case::reproduce_with_arm(exp, variant, prior, pc, start, goal, registry);
    }
    let mut events: Vec<Box<dyn Likelihood>> = Vec::new();
    let mut t = toml::Table::new();
    t.insert("position".into(), list(&start));
    events.push(event(
        "start",
        t,
        &exp.origin,
        &format!("{field}.start"),
        registry,
    )?);
    let mut t = toml::Table::new();
    t.insert("position".into(), list(&goal));
    events.push(event(
        "goal",
        t,
        &exp.origin,
        &format!("{field}.goal"),
        registry,
    )?);
    for (k, (time, pos)) in pc.case.via.iter().enumerate() {
        let mut t = toml::Table::new();
        t.insert("t".into(), toml::Value::Float(*time));
        t.insert("position".into(), list(pos));
        events.push(event(
            "via-point",
            t,
            &exp.origin,
            &format!("{field}.via[{k}]"),
            registry,
        )?);
    }
    for e in c.events.iter().chain(&pc.case.events) {
        events.push(registry.likelihood(e)?);
    }
    let body = build_body(&c.body, d, registry)?;
    let graph = assemble(prior, pc.scene.clone(), body.clone(), &events)?;
    let solver = registry.solver(&c.solver)?;
    let done = solve_task(
        graph,
        prior,
        pc.scene.clone(),
        body.clone(),
        &events,
        solver.as_ref(),
        c.coarse,
        &c.checks,
    )?;
    let states = &done.solution.states;
    let clearances = obstacle_clearances(&pc.scene, body.as_ref(), states, prior.times())?;
    let metrics = path_metrics(
        states,
        prior.times(),
        &xyz(&start),
        &xyz(&goal),
        &clearances,
        Some(&done.assessment),
    );
    let trajectory = Trajectory::new(
        prior.names().to_vec(),
        prior.times().to_vec(),
        done.solution.states,
    )?;
    Ok(CaseOutcome {
        case: pc.case.name.clone(),
        start,
        goal,
        report: done.solution.report,
        metrics,
        cost_by_kind: done.cost_by_kind,
        refine: done.refine,
        assessment: done.assessment,
        via: pc.case.via.clone(),
        trajectory,
        end_effector: None,
    })
}

/// Run one variant on the data and the prepared cases.
pub fn run_variant(
    exp: &Experiment,
    data: &Data,
    variant: &Variant,
    cases: &[PreparedCase<'_>],
    registry: &Registry,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<VariantOutcome> {
    let Learning {
        trajectories,
        weights,
        priors,
        report,
    } = learn(exp, data, variant, registry)?;
    progress(&format!(
        "{}: learned ({} demos)",
        variant.name,
        trajectories.len()
    ));
    let prior_metrics = priors
        .iter()
        .enumerate()
        .map(|(k, p)| {
            prior_metrics(
                p,
                if priors.len() == 1 {
                    trajectories.len()
                } else {
                    k + 1
                },
            )
        })
        .collect();
    let prior = priors.last().expect("at least one prior");
    let mut outcomes = Vec::new();
    for pc in cases {
        outcomes.push(reproduce(exp, data, variant, prior, pc, registry)?);
        progress(&format!("{}: case {}", variant.name, pc.case.name));
    }
    Ok(VariantOutcome {
        name: variant.name.clone(),
        trajectories,
        weights,
        priors,
        prior_metrics,
        report,
        cases: outcomes,
    })
}
