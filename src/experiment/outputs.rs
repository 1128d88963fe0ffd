//! The output folder of `clamp run`: priors, trajectories, weights, `metrics.json`,
//! `summary.md` and the resolved config. Every file is written whole or not at all.

use std::fmt::Write as _;
use std::path::Path;

use serde_json::{json, Value};

use super::pipeline::VariantOutcome;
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
/// prior (after each update), and every case.
pub fn metrics_json(
    experiment: &str,
    shard: Option<(usize, usize)>,
    outcomes: &[VariantOutcome],
    case_index: &[usize],
) -> Value {
    let variants: Vec<Value> = outcomes
        .iter()
        .map(|v| {
            let cases: Vec<Value> = v
                .cases
                .iter()
                .zip(case_index)
                .map(|(c, i)| {
                    let mut o = serde_json::to_value(c).expect("case outcome serialises");
                    o["index"] = json!(i);
                    o
                })
                .collect();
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

/// Write everything of a run into `dir` (created if needed).
pub fn write_outputs(
    dir: &Path,
    resolved: &str,
    metrics: &Value,
    outcomes: &[VariantOutcome],
) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, &e))?;
    for v in outcomes {
        let vd = dir.join(slug(&v.name));
        std::fs::create_dir_all(&vd).map_err(|e| Error::io(&vd, &e))?;
        write_prior(&vd.join("prior.json"), v.priors.last().expect("a prior"))?;
        if v.priors.len() > 1 {
            for (k, p) in v.priors.iter().enumerate() {
                write_prior(&vd.join(format!("prior_after_{:02}.json", k + 1)), p)?;
            }
        }
        let mut w = String::from("demo,i,w\n");
        for (k, ws) in v.weights.iter().enumerate() {
            for (i, x) in ws.iter().enumerate() {
                let _ = writeln!(w, "{},{i},{x}", k + 1);
            }
        }
        write_atomic(&vd.join("weights.csv"), w.as_bytes())?;
        for c in &v.cases {
            write_trajectory(&vd.join(format!("{}.csv", slug(&c.case))), &c.trajectory)?;
            if let Some(ee) = &c.end_effector {
                write_trajectory(&vd.join(format!("{}_ee.csv", slug(&c.case))), ee)?;
            }
        }
    }
    let text = serde_json::to_string_pretty(metrics).expect("metrics serialise") + "\n";
    write_atomic(&dir.join("metrics.json"), text.as_bytes())?;
    write_atomic(&dir.join("summary.md"), summary_md(metrics).as_bytes())?;
    write_atomic(&dir.join("config.toml"), resolved.as_bytes())?;
    Ok(())
}
