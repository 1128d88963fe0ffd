//! The files of a run besides its figures: priors, trajectories, weights, `metrics.json`,
//! `summary.md` and the resolved config, at the paths of its [`Layout`]. Every file is
//! written whole or not at all.

use std::fmt::Write as _;

use serde_json::{json, Value};

use super::finished::FinishedCase;
use super::layout::Layout;
use super::outcome::VariantOutcome;
use crate::api::io::{write_atomic, write_prior, write_trajectory};
use crate::api::{Error, Result};

/// The `format` of `metrics.json`.
pub const METRICS_FORMAT: &str = "clamp-metrics";

/// File-system-safe form of a variant or case name.
pub fn slug(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// `metrics.json` as a value: per variant, the learner's report, the metrics of every
/// prior (after each update), and the entries of its finished cases (`entries`, per
/// variant in case order: [`FinishedCase::entry`]).
pub fn metrics_json(
    experiment: &str,
    shard: Option<(usize, usize)>,
    outcomes: &[VariantOutcome],
    entries: Vec<Vec<Value>>,
) -> Value {
    let variants: Vec<Value> = outcomes
        .iter()
        .zip(entries)
        .map(|(v, cases)| {
            json!({
                "name": v.name,
                "learn": v.report,
                "priors": v.prior_metrics,
                "cases": cases,
            })
        })
        .collect();
    json!({
        "format": METRICS_FORMAT,
        "version": 1,
        "experiment": experiment,
        "shard": shard.map(|(k, n)| format!("{k}/{n}")),
        "variants": variants,
    })
}

fn num(v: &Value, digits: usize) -> String {
    match v.as_f64() {
        Some(x) if x.abs() >= 1e4 || (x != 0.0 && x.abs() < 10f64.powi(-(digits as i32))) => {
            format!("{x:.2e}")
        }
        Some(x) => format!("{x:.digits$}"),
        None => "–".into(),
    }
}

/// `summary.md`: the prior of each variant, then a table of variants × cases.
pub fn summary_md(metrics: &Value) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# {}\n",
        metrics["experiment"].as_str().unwrap_or("experiment")
    );
    let empty = Vec::new();
    let variants = metrics["variants"].as_array().unwrap_or(&empty);
    let _ = writeln!(
        s,
        "## Priors (mean path against the straight line between its ends)\n"
    );
    let _ = writeln!(s, "| variant | demos | deviation mean (m) | deviation max (m) | height max (m) | length ratio |");
    let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|");
    for v in variants {
        for p in v["priors"].as_array().unwrap_or(&empty) {
            let m = &p["mean_path"];
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} |",
                v["name"].as_str().unwrap_or(""),
                p["demos"],
                num(&m["deviation_mean"], 4),
                num(&m["deviation_max"], 4),
                num(&m["height_max"], 4),
                num(&m["length_ratio"], 3)
            );
        }
    }
    let _ = writeln!(s, "\n## Reproductions\n");
    let _ = writeln!(s, "| variant | case | valid | converged | iterations | solve (ms) | deviation max (m) | length ratio | min clearance (m) | collision | goal error (m) | mean sq. jerk |");
    let _ = writeln!(
        s,
        "|---|---|---|---|---:|---:|---:|---:|---:|---|---:|---:|"
    );
    let mut invalid = Vec::new();
    for v in variants {
        for c in v["cases"].as_array().unwrap_or(&empty) {
            let m = &c["metrics"];
            let r = &c["report"];
            let verdict = &c["assessment"]["verdict"];
            let valid = verdict["valid"].as_bool() == Some(true);
            let (vname, cname) = (
                v["name"].as_str().unwrap_or(""),
                c["case"].as_str().unwrap_or(""),
            );
            if !valid {
                let why: Vec<&str> = verdict["why"]
                    .as_array()
                    .unwrap_or(&empty)
                    .iter()
                    .filter_map(|w| w.as_str())
                    .collect();
                invalid.push(format!("- {vname} / {cname}: {}", why.join("; ")));
            }
            let _ = writeln!(
                s,
                "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
                vname,
                cname,
                if valid { "yes" } else { "**no**" },
                if r["converged"].as_bool() == Some(true) {
                    "yes"
                } else {
                    "**no**"
                },
                r["iterations"],
                num(&json!(r["seconds"].as_f64().unwrap_or(0.0) * 1e3), 2),
                num(&m["deviation_max"], 4),
                num(&m["length_ratio"], 3),
                num(&m["min_clearance"], 4),
                if m["collision"].as_bool() == Some(true) {
                    "**yes**"
                } else {
                    "no"
                },
                num(&m["goal_error"], 4),
                num(&m["mean_squared_jerk"], 3)
            );
        }
    }
    let _ = writeln!(
        s,
        "\nClearances are certified along the continuous path (the cubic Hermite curve \
         between states) to 1e-4 m; `valid` is the verdict on it, the motion and the events."
    );
    if !invalid.is_empty() {
        let _ = writeln!(s, "\n### Why not valid\n");
        for line in invalid {
            let _ = writeln!(s, "{line}");
        }
    }
    s
}

/// `weights.csv`: `demo,i,w`, the weight of every state of every demo (1-based demo).
pub fn weights_csv(weights: &[Vec<f64>]) -> String {
    let mut w = String::from("demo,i,w\n");
    for (k, ws) in weights.iter().enumerate() {
        for (i, x) in ws.iter().enumerate() {
            let _ = writeln!(w, "{},{i},{x}", k + 1);
        }
    }
    w
}

/// `metrics.json` as text.
pub fn metrics_text(metrics: &Value) -> String {
    serde_json::to_string_pretty(metrics).expect("metrics serialise") + "\n"
}

/// An internal inconsistency between the layout and what a run produced.
fn mismatch(what: &str, layout: usize, produced: usize) -> Error {
    Error::Numerical(format!(
        "internal: the run's layout has {layout} {what}, the run produced {produced}"
    ))
}

/// Write the priors and weights of `outcomes`, the trajectories of `finished` (per
/// variant, in case order) and the run's `metrics.json`, `summary.md` and `config.toml`
/// (`resolved`) to the paths of `layout` (its folders exist). Every file is written
/// whole or not at all.
pub fn write_outputs(
    layout: &Layout,
    resolved: &str,
    metrics: &Value,
    outcomes: &[VariantOutcome],
    finished: &[Vec<FinishedCase>],
) -> Result<()> {
    if layout.variants.len() != outcomes.len() || finished.len() != outcomes.len() {
        return Err(mismatch("variants", layout.variants.len(), outcomes.len()));
    }
    for ((files, v), done) in layout.variants.iter().zip(outcomes).zip(finished) {
        write_prior(&files.prior, v.priors.last().expect("a prior"))?;
        let after = if v.priors.len() > 1 {
            v.priors.len()
        } else {
            0
        };
        if files.priors_after.len() != after {
            return Err(mismatch("updates", files.priors_after.len(), after));
        }
        for (path, p) in files.priors_after.iter().zip(&v.priors) {
            write_prior(path, p)?;
        }
        write_atomic(&files.weights, weights_csv(&v.weights).as_bytes())?;
        if files.cases.len() != done.len() {
            return Err(mismatch("cases", files.cases.len(), done.len()));
        }
        for (cf, c) in files.cases.iter().zip(done) {
            write_trajectory(&cf.trajectory, &c.trajectory)?;
            match (&cf.end_effector, &c.end_effector) {
                (Some(path), Some(ee)) => write_trajectory(path, ee)?,
                (None, None) => {}
                _ => return Err(mismatch("end-effector paths", 1, 0)),
            }
        }
    }
    write_atomic(&layout.metrics, metrics_text(metrics).as_bytes())?;
    write_atomic(&layout.summary, summary_md(metrics).as_bytes())?;
    write_atomic(&layout.config, resolved.as_bytes())?;
    Ok(())
}
