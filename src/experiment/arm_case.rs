//! A case reproduced with the whole JACO2 arm (`body = "jaco2"`): the task-space prior acts
//! through forward kinematics, the collision hinge covers every body sphere, and the
//! metrics are those of the end-effector path, with the clearance of every sphere.

use std::sync::Arc;

use super::case::{case_field, PreparedCase};
use super::config::{err, Experiment, Variant};
use super::metrics::path_metrics;
use super::outcome::CaseOutcome;
use crate::api::nalgebra::Vector3;
use crate::api::registry::Registry;
use crate::api::{GaussMarkovPrior, InputKind, Likelihood, Result};
use crate::arm::{ArmProblem, ArmSetup};
use crate::jaco2::{ArmBody, Endpoint};
use crate::reproduction::obstacle_clearances;
use crate::solvers::problem::coarse::StagedReport;

fn endpoint(v: &[f64], origin: &str, field: &str) -> Result<Endpoint> {
    match v.len() {
        3 => Ok(Endpoint::Position(Vector3::new(v[0], v[1], v[2]))),
        7 => Ok(Endpoint::Configuration(v.to_vec())),
        n => Err(err(
            origin,
            field,
            InputKind::DimensionMismatch,
            format!(
                "{n} values, expected an end-effector position (3) or a JACO2 configuration (7)"
            ),
        )),
    }
}

/// What can be checked of an arm case before learning: the start and goal given (3 or 7
/// values) and no via-points.
pub(super) fn check(exp: &Experiment, variant: &Variant, pc: &PreparedCase<'_>) -> Result<()> {
    let field = case_field(variant, pc.index);
    if !pc.case.via.is_empty() {
        return Err(err(
            &exp.origin,
            &format!("{field}.via"),
            InputKind::InvalidValue,
            "via-points are not supported with body = \"jaco2\" (they would be joint angles)",
        ));
    }
    for (v, key) in [(&pc.case.start, "start"), (&pc.case.goal, "goal")] {
        if let Some(v) = v {
            endpoint(v, &exp.origin, &format!("{field}.{key}"))?;
        }
    }
    Ok(())
}

/// An arm case assembled (its graph and initial guess) and ready to solve.
pub(super) struct ArmCase {
    setup: ArmSetup,
    body: Arc<ArmBody>,
    start: Vec<f64>,
    goal: Vec<f64>,
}

/// Check and assemble the case with the arm; `start` and `goal` are end-effector
/// positions (3 values) or configurations (7 values).
pub(super) fn setup(
    exp: &Experiment,
    variant: &Variant,
    prior: &GaussMarkovPrior,
    pc: &PreparedCase<'_>,
    start: Vec<f64>,
    goal: Vec<f64>,
    registry: &Registry,
) -> Result<ArmCase> {
    check(exp, variant, pc)?;
    let field = case_field(variant, pc.index);
    let mut problem = ArmProblem::new(
        endpoint(&start, &exp.origin, &format!("{field}.start"))?,
        endpoint(&goal, &exp.origin, &format!("{field}.goal"))?,
    );
    problem.start_origin = format!("{}: {field}.start", exp.origin);
    problem.goal_origin = format!("{}: {field}.goal", exp.origin);
    problem.events = variant
        .choices
        .events
        .iter()
        .chain(&pc.case.events)
        .map(|e| registry.likelihood(e))
        .collect::<Result<Vec<Box<dyn Likelihood>>>>()?;
    let body = Arc::new(problem.body.clone());
    let setup = ArmSetup::new(prior, pc.scene.clone(), problem)?;
    Ok(ArmCase {
        setup,
        body,
        start,
        goal,
    })
}

/// Solve an assembled arm case, refine, assess and measure it.
pub(super) fn solve(
    a: ArmCase,
    variant: &Variant,
    pc: &PreparedCase<'_>,
    registry: &Registry,
) -> Result<CaseOutcome> {
    let ArmCase {
        mut setup,
        body,
        start,
        goal,
    } = a;
    let c = &variant.choices;
    let solver = registry.solver(&c.solver)?;
    let r = setup.solve_checked(solver.as_ref(), &c.checks)?;
    let ee = &r.end_effector;
    let last = ee.len() - 1;
    let tip = |i: usize| Vector3::from_column_slice(ee.position(i));
    let a = if start.len() == 3 {
        Vector3::from_column_slice(&start)
    } else {
        tip(0)
    };
    let b = if goal.len() == 3 {
        Vector3::from_column_slice(&goal)
    } else {
        tip(last)
    };
    let joints = &r.joints;
    let spheres = obstacle_clearances(&pc.scene, body.as_ref(), joints.states(), joints.times())?;
    let metrics = path_metrics(
        ee.states(),
        ee.times(),
        &a,
        &b,
        &spheres,
        Some(&r.assessment),
    );
    Ok(CaseOutcome {
        case: pc.case.name.clone(),
        start,
        goal,
        report: StagedReport {
            solve: r.report,
            coarse: None,
        },
        metrics,
        cost_by_kind: r.cost_by_kind,
        refine: r.refine,
        assessment: r.assessment,
        via: Vec::new(),
        trajectory: r.joints,
        end_effector: Some(r.end_effector),
    })
}
