//! No tunnelling: after a solve, the certified clearance of the continuous path
//! ([`clearance_below`]) finds where the path comes closer to an obstacle than a fraction
//! of a clearance event's margin *between* the points that event checks; each such place
//! gets a check of its own (the event's [`ClearanceChecks::factors_at`]) and the problem
//! is solved again from the last solution, for a bounded number of passes. A step that
//! jumped through an obstacle thinner than the spacing of the checks is caught there: the
//! check inside it pushes the path out (or the verdict reports the penetration the
//! certificate measured).
//!
//! Solver-independent: the checks are factors, so `gauss-newton` costs them as hinges
//! and `clarabel-sqp` holds them as hard clearances.

use std::time::Instant;

use clamp_api::certificate::clearance_below;
use clamp_api::{
    Body, ClearanceChecks, Error, EventContext, FactorGraph, Likelihood, MapSolver, Result, Scene,
    Solution,
};
use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Settings of [`refine`]; defaults in the field docs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RefineParams {
    /// Most re-solves with added checks (≥ 0; 0 turns refinement off). Default 3.
    pub passes: usize,
    /// A place between checked points gets its own check where the continuous path's
    /// clearance is below this fraction of the event's margin (in `[0, 1]`). Default 0.5.
    pub below: f64,
    /// Tolerance of the certified clearance that finds those places (m, > 0). Default
    /// 1e-4.
    pub tolerance: f64,
}

impl Default for RefineParams {
    fn default() -> Self {
        RefineParams {
            passes: 3,
            below: 0.5,
            tolerance: clamp_api::certificate::DEFAULT_TOLERANCE,
        }
    }
}

impl RefineParams {
    /// Refuse a fraction outside `[0, 1]` or a tolerance that is not positive; `origin`
    /// names the input in the error.
    pub fn validate(&self, origin: &str) -> Result<()> {
        let bad = |field: &str, what: String| {
            Err(Error::input(
                origin,
                clamp_api::Location::Field(field.into()),
                clamp_api::InputKind::InvalidValue,
                what,
            ))
        };
        if !(0.0..=1.0).contains(&self.below) {
            return bad(
                "below",
                format!("found {}, expected 0 ≤ below ≤ 1", self.below),
            );
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return bad(
                "tolerance",
                format!("found {}, expected > 0 (m)", self.tolerance),
            );
        }
        Ok(())
    }
}

/// What [`refine`] did.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct RefineReport {
    /// Re-solves made.
    pub passes: usize,
    /// The checks added, `(interval, fraction)`, in the order they were added.
    pub checks: Vec<(usize, f64)>,
    /// Wall-clock time of the certificates and re-solves (s).
    pub seconds: f64,
}

/// Two checks of one interval closer than this (as fractions) are one check.
const SAME_CHECK: f64 = 0.002;

/// Refine `solution` of `graph`: add clearance checks where the continuous path comes
/// closer than `params.below ×` margin to an obstacle of `scene` between checked points,
/// and solve again with `solver`, at most `params.passes` times. `ctx` is the context the
/// graph's events were built in (its body and times are the path's). The returned
/// solution's report covers every solve: iterations and seconds added, costs in order,
/// the last solve's termination.
pub fn refine(
    graph: &mut FactorGraph,
    mut solution: Solution,
    solver: &dyn MapSolver,
    scene: &Scene,
    ctx: &EventContext<'_>,
    events: &[Box<dyn Likelihood>],
    params: &RefineParams,
) -> Result<(Solution, RefineReport)> {
    params.validate("refine")?;
    let start = Instant::now();
    let checks: Vec<&dyn ClearanceChecks> =
        events.iter().filter_map(|e| e.clearance_checks()).collect();
    let mut report = RefineReport::default();
    let Some(margin) = checks.iter().map(|c| c.margin()).reduce(f64::max) else {
        return Ok((solution, report));
    };
    if scene.is_empty() {
        return Ok((solution, report));
    }
    for _ in 0..params.passes {
        let points = new_checks(
            scene,
            ctx.body.as_ref(),
            &solution.states,
            ctx.times,
            params.below * margin,
            params,
            &report.checks,
        )?;
        if points.is_empty() {
            break;
        }
        for c in &checks {
            graph.factors.extend(c.factors_at(ctx, &points)?);
        }
        report.checks.extend(points);
        let next = solver.solve(graph, &solution.states)?;
        solution = merged(solution, next);
        report.passes += 1;
    }
    report.seconds = start.elapsed().as_secs_f64();
    Ok((solution, report))
}

/// The places strictly between states where the path's clearance is below `level`, one
/// per interval and nearby fraction, that `done` does not hold yet.
fn new_checks(
    scene: &Scene,
    body: &dyn Body,
    states: &DMatrix<f64>,
    times: &[f64],
    level: f64,
    params: &RefineParams,
    done: &[(usize, f64)],
) -> Result<Vec<(usize, f64)>> {
    let mut points: Vec<(usize, f64)> = Vec::new();
    for p in clearance_below(scene, body, states, times, level, params.tolerance)? {
        let s = p.fraction;
        if !(s > SAME_CHECK && s < 1.0 - SAME_CHECK) {
            continue;
        }
        let near = |&(i, f): &(usize, f64)| i == p.interval && (f - s).abs() < SAME_CHECK;
        if !points.iter().any(near) && !done.iter().any(near) {
            points.push((p.interval, s));
        }
    }
    Ok(points)
}

/// The later solve's solution with the earlier one's history in front of its report.
fn merged(before: Solution, mut after: Solution) -> Solution {
    let r = &mut after.report;
    r.iterations += before.report.iterations;
    r.seconds += before.report.seconds;
    let mut cost = before.report.cost;
    cost.extend(r.cost.iter().skip(1));
    r.cost = cost;
    let mut violation = before.report.constraint_violation;
    violation.extend(r.constraint_violation.iter().skip(1));
    r.constraint_violation = violation;
    if r.coarse.is_none() {
        r.coarse = before.report.coarse;
    }
    after
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn params_are_checked() {
        assert!(RefineParams::default().validate("x").is_ok());
        let p = RefineParams {
            below: 1.5,
            ..Default::default()
        };
        assert!(p.validate("x").unwrap_err().to_string().contains("below"));
        let p = RefineParams {
            tolerance: 0.0,
            ..Default::default()
        };
        assert!(p.validate("x").is_err());
    }
}
