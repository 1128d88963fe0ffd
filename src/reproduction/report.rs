//! The report JSON of a reproduction (`clamp reproduce --report`), one shape for every
//! body: the body, the robot and its settings (null in task space), the files written,
//! then the verdict, the solve, the refinement, the timing, the cost, the certificate,
//! the motion, the events and the thresholds.

use std::path::Path;

use serde_json::json;

use super::Reproduction;
use crate::api::{Error, Result};
use crate::body::ReproductionBody;

/// The `format` of the report JSON.
pub const REPORT_FORMAT: &str = "clamp-reproduce-report";

/// The report's version.
pub const REPORT_VERSION: u32 = 1;

/// What a report says besides the reproduction itself.
pub struct ReportInfo<'a> {
    /// The body reproduced.
    pub body: &'a ReproductionBody,
    /// An arm's joint-space GP power spectral density (`None` in task space).
    pub qc: Option<f64>,
    /// The trajectory file written.
    pub trajectory: &'a Path,
    /// An arm's end-effector path file written.
    pub end_effector: Option<&'a Path>,
    /// How many times it was solved, and the seconds of each solve.
    pub seconds: Vec<f64>,
}

/// The median of `v` (0 for none).
pub(crate) fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    match n {
        0 => 0.0,
        _ if n % 2 == 1 => v[n / 2],
        _ => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}

/// The report of `r` as pretty JSON.
pub fn report_json(r: &Reproduction, info: &ReportInfo<'_>) -> Result<String> {
    serde_json::to_string_pretty(&report_value(r, info))
        .map_err(|e| Error::Numerical(format!("report: {e}")))
}

/// The report of `r` as a JSON value (what [`report_json`] writes).
pub fn report_value(r: &Reproduction, info: &ReportInfo<'_>) -> serde_json::Value {
    let a = &r.assessment;
    let robot = info.body.robot().map(|b| b.robot.clone());
    json!({
        "format": REPORT_FORMAT,
        "version": REPORT_VERSION,
        "body": info.body.describe(),
        "robot": robot,
        "initial": r.initial,
        "attempts": r.attempts,
        "endpoints": r.endpoints,
        "qc": info.qc,
        "outputs": {
            "trajectory": info.trajectory.display().to_string(),
            "end_effector": info.end_effector.map(|p| p.display().to_string()),
        },
        "valid": a.verdict.valid,
        "converged": r.report.solve.converged,
        "verdict": a.verdict,
        "solve": r.report,
        "refine": r.refine,
        "repeat": info.seconds.len(),
        "median_seconds": median(info.seconds.clone()),
        "seconds": info.seconds,
        "cost": {
            "total": r.total_cost(),
            "by_kind": r
                .cost_by_kind
                .iter()
                .map(|(k, c)| (k.clone(), json!(c)))
                .collect::<serde_json::Map<_, _>>(),
        },
        "clearance": {
            "min": a.clearance.as_ref().map(|c| c.closest.clearance),
            "lower_bound": a.clearance.as_ref().map(|c| c.lower_bound),
            "certificate": a.clearance,
            "obstacles": r.clearances,
        },
        "motion": a.motion,
        "events": a.events,
        "thresholds": a.thresholds,
    })
}
