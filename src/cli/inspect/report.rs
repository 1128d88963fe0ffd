//! A reproduction report (`clamp reproduce --report`, task space or whole arm): the verdict
//! and why, the solve, the certified clearance, the events' residuals, the motion and
//! the refinement. Every field read is checked, and a missing or mistyped one named.

use clamp::api::io::check_format;
use clamp::api::Result;
use serde_json::Value;

use super::fields::Field;
use super::numbers::{count, num};

/// The `format` of a report (`clamp reproduce` writes it; version 1).
pub(super) use super::super::reproduce::REPORT_FORMAT as FORMAT;

/// The verdict line: valid or not, converged or not, and the solve.
fn verdict(r: &Field<'_>) -> Result<String> {
    let valid = r.get("valid")?.bool()?;
    let converged = r.get("converged")?.bool()?;
    let solve = r.get("solve")?;
    let mut s = format!(
        "{}, {} ({}, {}, {}), median solve {} ms of {}",
        if valid { "valid" } else { "invalid" },
        if converged {
            "converged"
        } else {
            "not converged"
        },
        solve.get("solver")?.str()?,
        count(solve.get("iterations")?.usize()?, "iteration"),
        solve.get("termination")?.str()?,
        num(1e3 * r.get("median_seconds")?.f64()?),
        count(r.get("repeat")?.usize()?, "run")
    );
    if let Some(c) = solve.opt("coarse") {
        s.push_str(&format!(
            "; coarse stage on {} states (stride {}), {}",
            c.get("states")?.usize()?,
            c.get("stride")?.usize()?,
            count(c.get("report")?.get("iterations")?.usize()?, "iteration")
        ));
    }
    Ok(s)
}

/// The certified clearance line.
fn clearance(r: &Field<'_>) -> Result<String> {
    let c = r.get("clearance")?;
    let Some(min) = c.get("min")?.opt_f64()? else {
        return Ok("clearance: no obstacles".into());
    };
    let lower = c.get("lower_bound")?.f64()?;
    let closest = c.get("certificate")?.get("closest")?;
    Ok(format!(
        "clearance: certified min {} m (≥ {} m) at t = {} s near {}",
        num(min),
        num(lower),
        num(closest.get("time")?.f64()?),
        closest.get("obstacle_label")?.str()?
    ))
}

/// The events line: each event's residual in units of its σ.
fn events(r: &Field<'_>) -> Result<String> {
    let parts = r
        .get("events")?
        .items()?
        .iter()
        .map(|e| {
            Ok(format!(
                "{} at state {}: {}σ",
                e.get("kind")?.str()?,
                e.get("state")?.usize()?,
                num(e.get("sigmas")?.f64()?)
            ))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(format!("events: {}", parts.join(", ")))
}

/// The motion line: peak speed and acceleration, every coordinate's range, and how far
/// an arm's joints leave their limits.
fn motion(r: &Field<'_>) -> Result<String> {
    let m = r.get("motion")?;
    let mut ranges = Vec::new();
    let mut excess = Vec::new();
    for c in m.get("coordinates")?.items()? {
        let name = c.get("name")?.str()?;
        ranges.push(format!(
            "{name} {} .. {}",
            num(c.get("min")?.f64()?),
            num(c.get("max")?.f64()?)
        ));
        for (key, what) in [
            ("position_excess", "position"),
            ("velocity_excess", "velocity"),
        ] {
            if let Some(x) = c.opt(key).map(|x| x.f64()).transpose()? {
                if x > 0.0 {
                    excess.push(format!("{name} {what} by {}", num(x)));
                }
            }
        }
    }
    let mut s = format!(
        "motion: max speed {}, max acceleration {}; ranges {}",
        num(m.get("max_speed")?.f64()?),
        num(m.get("max_acceleration")?.f64()?),
        ranges.join(", ")
    );
    if !excess.is_empty() {
        s.push_str(&format!("; beyond limits: {}", excess.join(", ")));
    }
    Ok(s)
}

/// The refinement line: passes and checks added.
fn refine(r: &Field<'_>) -> Result<String> {
    let f = r.get("refine")?;
    Ok(format!(
        "refinement: {}, {} added; cost {}",
        count(f.get("passes")?.usize()?, "pass"),
        count(f.get("checks")?.items()?.len(), "check"),
        num(r.get("cost")?.get("total")?.f64()?)
    ))
}

/// The arm's lines: the robot and the files written, when it is a whole-arm report.
fn arm(r: &Field<'_>) -> Result<Option<String>> {
    let Some(robot) = r.opt("robot") else {
        return Ok(None);
    };
    let mut s = format!("robot {} (whole arm)", robot.str()?);
    if let Some(o) = r.opt("outputs") {
        s.push_str(&format!(
            ", wrote {} (joints) and {} (end effector)",
            o.get("trajectory")?.str()?,
            o.get("end_effector")?.str()?
        ));
    }
    Ok(Some(s))
}

/// The summary of a reproduction report's JSON `value`.
pub(super) fn describe(value: &Value, origin: &str) -> Result<String> {
    check_format(value, origin, FORMAT, &[1])?;
    let r = Field::root(value, origin);
    let mut lines = vec![format!("reproduction report: {}", verdict(&r)?)];
    lines.extend(arm(&r)?);
    lines.push(clearance(&r)?);
    lines.push(events(&r)?);
    lines.push(motion(&r)?);
    lines.push(refine(&r)?);
    let why = r.get("verdict")?.get("why")?.strings()?;
    if !why.is_empty() {
        lines.push(format!("why not valid: {}", why.join("; ")));
    }
    Ok(lines.join("\n  "))
}
