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

use clamp_api::certificate::{certify_clearance, clearance_below};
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
    /// Re-solves whose solutions were kept.
    pub passes: usize,
    /// The checks of the kept passes, `(interval, fraction)`, in the order they were
    /// added.
    pub checks: Vec<(usize, f64)>,
    /// Why the last re-solve was not kept, if it was not: it failed, did not converge
    /// where the solution before it had, or came closer to an obstacle. The solution
    /// before it is returned, and refinement stops.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rejected: Option<String>,
    /// Where the cost history of the returned report starts each kept pass (indices
    /// into its `cost`).
    pub pass_starts: Vec<usize>,
    /// Wall-clock time of the certificates and re-solves (s; the re-solves' own time is
    /// in the solve report's `seconds` too).
    pub seconds: f64,
}

/// Two checks of one interval closer than this (as fractions) are one check.
const SAME_CHECK: f64 = 0.002;

/// Refine `solution` of `graph`: add clearance checks where the continuous path comes
/// closer than `params.below ×` margin to an obstacle of `scene` between checked points,
/// and solve again with `solver`, at most `params.passes` times. `ctx` is the context the
/// graph's events were built in (its body and times are the path's). A re-solve is kept
/// only when it converged (or the solution before it had not) and its certified
/// clearance did not fall; otherwise the solution before it is returned and the report
/// says why. The returned solution's report covers every kept solve: iterations and
/// seconds added, costs in order, the last kept solve's termination.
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
    let checked: Vec<f64> = checks.iter().flat_map(|c| c.checked_fractions()).collect();
    let body = ctx.body.as_ref();
    let mut clearance = least_clearance(scene, body, &solution.states, ctx.times, params)?;
    for _ in 0..params.passes {
        let level = params.below * margin;
        let already = |i: usize, s: f64| {
            checked.iter().any(|f| (f - s).abs() < SAME_CHECK)
                || report
                    .checks
                    .iter()
                    .any(|&(j, f)| j == i && (f - s).abs() < SAME_CHECK)
        };
        let points = new_checks(
            scene,
            body,
            &solution.states,
            ctx.times,
            level,
            params,
            &already,
        )?;
        if points.is_empty() {
            break;
        }
        let before = graph.factors.len();
        for c in &checks {
            graph.factors.extend(c.factors_at(ctx, &points)?);
        }
        let verdict = match solver.solve(graph, &solution.states) {
            Err(e) => Err(format!("the re-solve failed: {e}")),
            Ok(next) => {
                let after = least_clearance(scene, body, &next.states, ctx.times, params)?;
                if solution.report.converged && !next.report.converged {
                    Err(format!(
                        "the re-solve did not converge ({:?})",
                        next.report.termination
                    ))
                } else if after < clearance - params.tolerance {
                    Err(format!(
                        "the re-solve came closer to an obstacle ({after:.4} m against {clearance:.4} m)"
                    ))
                } else {
                    Ok((next, after))
                }
            }
        };
        let (next, after) = match verdict {
            Ok(kept) => kept,
            Err(why) => {
                // The checks of a pass that is not kept leave the graph again.
                graph.factors.truncate(before);
                report.rejected = Some(why);
                break;
            }
        };
        report.checks.extend(points);
        report.pass_starts.push(solution.report.cost.len());
        solution = merged(solution, next);
        clearance = after;
        report.passes += 1;
    }
    report.seconds = start.elapsed().as_secs_f64();
    Ok((solution, report))
}

/// The places strictly between states where the path's clearance is below `level`, one
/// per interval and nearby fraction, that are not `already` checked.
fn new_checks(
    scene: &Scene,
    body: &dyn Body,
    states: &DMatrix<f64>,
    times: &[f64],
    level: f64,
    params: &RefineParams,
    already: &dyn Fn(usize, f64) -> bool,
) -> Result<Vec<(usize, f64)>> {
    let mut points: Vec<(usize, f64)> = Vec::new();
    for p in clearance_below(scene, body, states, times, level, params.tolerance)? {
        let s = p.fraction;
        if !(s > SAME_CHECK && s < 1.0 - SAME_CHECK) || already(p.interval, s) {
            continue;
        }
        let near = |&(i, f): &(usize, f64)| i == p.interval && (f - s).abs() < SAME_CHECK;
        if !points.iter().any(near) {
            points.push((p.interval, s));
        }
    }
    Ok(points)
}

/// The certified smallest clearance of a path (`+∞` without obstacles or spheres).
fn least_clearance(
    scene: &Scene,
    body: &dyn Body,
    states: &DMatrix<f64>,
    times: &[f64],
    params: &RefineParams,
) -> Result<f64> {
    Ok(
        certify_clearance(scene, body, states, times, params.tolerance)?
            .map_or(f64::INFINITY, |c| c.closest.clearance),
    )
}

/// The later solve's solution with the earlier one's history in front of its report
/// (each pass's history whole: its first cost is that of the enlarged problem at the
/// solution before it, [`RefineReport::pass_starts`] says where).
pub(crate) fn merged(before: Solution, mut after: Solution) -> Solution {
    let r = &mut after.report;
    r.iterations += before.report.iterations;
    r.seconds += before.report.seconds;
    let mut cost = before.report.cost;
    cost.extend(r.cost.iter().copied());
    r.cost = cost;
    let mut violation = before.report.constraint_violation;
    violation.extend(r.constraint_violation.iter().copied());
    r.constraint_violation = violation;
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
