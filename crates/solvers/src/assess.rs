//! The assessment of a solved reproduction ([`Assessment`]): the certified clearance of
//! its continuous path in the exact scene, its motion against limits, every event's
//! residual in standard deviations, and the verdict on them with the solver's outcome.

use clamp_api::certificate::{
    certify_clearance, check_motion, Assessment, EventResidual, Limits, Thresholds,
    DEFAULT_TOLERANCE,
};
use clamp_api::{Body, Error, FactorGraph, Result, Scene, Solution};
use nalgebra::DMatrix;

use crate::factors::{GP_PRIOR_KIND, JOINT_LIMIT_KIND, PRIOR_KIND};

/// What a path is assessed against besides the scene.
pub struct AssessContext<'a> {
    /// The body whose spheres are certified clear.
    pub body: &'a dyn Body,
    /// Names of the position coordinates.
    pub names: &'a [String],
    /// Times of the states.
    pub times: &'a [f64],
    /// Position and velocity limits of the coordinates (a robot's joints), if any.
    pub limits: Option<&'a Limits>,
}

/// Assess `solution` of `graph` in `scene` against `thresholds` (validated).
pub fn assess(
    graph: &FactorGraph,
    solution: &Solution,
    scene: &Scene,
    ctx: &AssessContext<'_>,
    thresholds: Thresholds,
) -> Result<Assessment> {
    thresholds.validate("verdict")?;
    let states = &solution.states;
    if states.iter().any(|v| !v.is_finite()) {
        return Err(Error::Numerical(format!(
            "{}: the solution is not finite",
            solution.report.solver
        )));
    }
    let clearance = certify_clearance(scene, ctx.body, states, ctx.times, DEFAULT_TOLERANCE)?;
    let motion = check_motion(
        ctx.names,
        states,
        ctx.times,
        ctx.limits,
        thresholds.velocity_scale,
    );
    Ok(Assessment::new(
        clearance,
        motion,
        event_residuals(graph, states),
        &solution.report.termination,
        thresholds,
    ))
}

/// The residual of every event factor of `graph` at `states`: every factor but the
/// prior's, the clearance hinges and the joint limits.
pub fn event_residuals(graph: &FactorGraph, states: &DMatrix<f64>) -> Vec<EventResidual> {
    let mut out = Vec::new();
    for f in &graph.factors {
        let kind = f.kind();
        let prior = [PRIOR_KIND, GP_PRIOR_KIND, JOINT_LIMIT_KIND].contains(&kind);
        let hinge = f.structure().is_hinge();
        if prior || hinge {
            continue;
        }
        let mut r = vec![0.0; f.dim()];
        f.evaluate(states, &mut r, None);
        let residual = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        f.noise().whiten(&mut r);
        let sigmas = r.iter().map(|v| v * v).sum::<f64>().sqrt();
        out.push(EventResidual {
            kind: kind.to_string(),
            state: f.keys().first().copied().unwrap_or(0),
            sigmas,
            residual,
        });
    }
    out
}
