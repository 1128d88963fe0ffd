//! The record of one finished (variant, case) pair that a run writes into
//! `.clamp-work/` (format `clamp-pair`): which pair, of which configuration, its verdict
//! and solve, and its trajectory.

use clamp::api::io::{check_format, parse_trajectory};
use clamp::api::Result;
use serde_json::Value;

use super::fields::Field;

/// The `format` of a record.
pub(super) use clamp::experiment::RECORD_FORMAT as FORMAT;

/// The summary of the record whose JSON is `value`.
pub(super) fn describe(value: &Value, origin: &str) -> Result<String> {
    check_format(value, origin, FORMAT, &[1])?;
    let r = Field::root(value, origin);
    let entry = r.get("entry")?;
    let report = entry.get("report")?;
    let valid = entry
        .get("assessment")?
        .get("verdict")?
        .get("valid")?
        .bool()?;
    let trajectory = parse_trajectory(r.get("trajectory")?.str()?, origin)?;
    Ok(format!(
        "finished pair record (`clamp run`, read by --resume): variant `{}`, case `{}` \
         (case index {}), configuration {}\n  {}, {} iterations, {}; trajectory of {} \
         states{}",
        r.get("variant")?.str()?,
        r.get("case")?.str()?,
        entry.get("index")?.usize()?,
        r.get("config")?.str()?,
        if valid { "valid" } else { "NOT valid" },
        report.get("iterations")?.usize()?,
        if report.get("converged")?.bool()? {
            "converged"
        } else {
            "not converged"
        },
        trajectory.len(),
        if r.get("end_effector")?.is_null() {
            ""
        } else {
            " (and its end-effector path)"
        }
    ))
}
