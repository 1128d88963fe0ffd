//! An experiment's `metrics.json` (`clamp run`, a `--shard` of one, or `clamp merge`):
//! per variant the demos learned from, the prior's mean path, and every case's verdict,
//! convergence, iterations, certified clearance and goal error.

use clamp::api::io::check_format;
use clamp::api::Result;
use serde_json::Value;

use super::fields::Field;
use super::numbers::{count, num};

/// A case in one line.
fn case_line(c: &Field<'_>) -> Result<String> {
    let valid = c.get("assessment")?.get("verdict")?.get("valid")?.bool()?;
    let r = c.get("report")?;
    let m = c.get("metrics")?;
    let clearance = m
        .get("min_clearance")?
        .opt_f64()?
        .map_or("no obstacles".into(), |x| format!("clearance {} m", num(x)));
    Ok(format!(
        "{}: {}, {}, {}, {}{}, goal error {} m, solve {} ms",
        c.get("case")?.str()?,
        if valid { "valid" } else { "INVALID" },
        if r.get("converged")?.bool()? {
            "converged"
        } else {
            "not converged"
        },
        count(r.get("iterations")?.usize()?, "iteration"),
        clearance,
        if m.get("collision")?.bool()? {
            " (collision)"
        } else {
            ""
        },
        num(m.get("goal_error")?.f64()?),
        num(1e3 * r.get("seconds")?.f64()?)
    ))
}

/// Why each invalid case of a variant is not valid.
fn why_lines(cases: &[Field<'_>]) -> Result<Vec<String>> {
    let mut out = Vec::new();
    for c in cases {
        let why = c.get("assessment")?.get("verdict")?.get("why")?.strings()?;
        if !why.is_empty() {
            out.push(format!(
                "    why {} is not valid: {}",
                c.get("case")?.str()?,
                why.join("; ")
            ));
        }
    }
    Ok(out)
}

/// A variant: a line of its learning and the tally of its cases, then one line per case.
fn variant_lines(v: &Field<'_>) -> Result<Vec<String>> {
    let learn = v.get("learn")?;
    let priors = v.get("priors")?.items()?;
    let cases = v.get("cases")?.items()?;
    let mut valid = 0;
    let mut converged = 0;
    for c in &cases {
        valid += usize::from(c.get("assessment")?.get("verdict")?.get("valid")?.bool()?);
        converged += usize::from(c.get("report")?.get("converged")?.bool()?);
    }
    let prior = match priors.last() {
        Some(p) => {
            let m = p.get("mean_path")?;
            format!(
                ", prior's mean path deviates ≤ {} m from straight (length ratio {}){}",
                num(m.get("deviation_max")?.f64()?),
                num(m.get("length_ratio")?.f64()?),
                if priors.len() > 1 {
                    format!(" after {}", count(priors.len(), "update"))
                } else {
                    String::new()
                }
            )
        }
        None => String::new(),
    };
    let mut lines = vec![format!(
        "variant {}: {} ({}){prior}; {}/{} valid, {}/{} converged",
        v.get("name")?.str()?,
        count(learn.get("demos")?.usize()?, "demo"),
        learn.get("learner")?.str()?,
        valid,
        cases.len(),
        converged,
        cases.len()
    )];
    for c in &cases {
        lines.push(format!("    {}", case_line(c)?));
    }
    lines.extend(why_lines(&cases)?);
    Ok(lines)
}

/// The summary of an experiment metrics file's JSON `value`.
pub(super) fn describe(value: &Value, origin: &str) -> Result<String> {
    check_format(value, origin, clamp::experiment::METRICS_FORMAT, &[1])?;
    let m = Field::root(value, origin);
    let variants = m.get("variants")?.items()?;
    let mut cases = 0;
    for v in &variants {
        cases = cases.max(v.get("cases")?.items()?.len());
    }
    let shard = match m.get("shard")?.opt_str()? {
        Some(s) => format!("shard {s} of a run"),
        None => "every case".into(),
    };
    let mut lines = vec![format!(
        "experiment metrics (`clamp run`): `{}`, {} × {} ({shard})",
        m.get("experiment")?.str()?,
        count(variants.len(), "variant"),
        count(cases, "case")
    )];
    for v in &variants {
        lines.extend(variant_lines(v)?.into_iter().map(|l| format!("  {l}")));
    }
    Ok(lines.join("\n"))
}
