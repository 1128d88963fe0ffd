//! The files of a run besides its figures: priors, trajectories, weights, `metrics.json`,
//! `summary.md` and the resolved config, at the paths of its [`Layout`]. Every file is
//! written whole or not at all; the finished pairs are read one at a time, so that a
//! run's memory does not grow with the number of its pairs.

use std::cell::RefCell;

use serde::ser::{Error as _, SerializeSeq};
use serde::{Serialize, Serializer};
use serde_json::Value;

use super::finished::FinishedCase;
use super::layout::Layout;
use super::outcome::VariantOutcome;
use super::summary::Summary;
use crate::api::io::{write_atomic, write_atomic_with, write_prior, write_trajectory};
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

/// `weights.csv`: `demo,i,w`, the weight of every state of every demo (1-based demo).
pub fn weights_csv(weights: &[Vec<f64>]) -> String {
    use std::fmt::Write as _;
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

/// `metrics.json` as it is written: the fields in the order of their names, as
/// [`metrics_text`] writes a [`Value`] (hence `learn` and `priors` as values), so that a
/// run's file and a merge's are the same text.
#[derive(Serialize)]
struct MetricsFile<'a, 'f> {
    experiment: &'a str,
    format: &'static str,
    shard: Option<String>,
    variants: Vec<VariantEntry<'a, 'f>>,
    version: u32,
}

/// One variant of `metrics.json`: the learner's report, the metrics of every prior
/// (after each update), and the entries of its finished cases.
#[derive(Serialize)]
struct VariantEntry<'a, 'f> {
    cases: Entries<'a, 'f>,
    learn: Value,
    name: &'a str,
    priors: &'a Value,
}

/// Where the cases' entries come from: `next(k, i)` the entry of the `i`-th case of the
/// run of variant `k`, asked for once each, in order; the first error is kept in `failed`.
struct Source<'f> {
    next: RefCell<&'f mut dyn FnMut(usize, usize) -> Result<Value>>,
    failed: RefCell<Option<Error>>,
}

/// The `cases` of variant `k`: `count` entries, serialised as they come from `source`.
struct Entries<'a, 'f> {
    k: usize,
    count: usize,
    source: &'a Source<'f>,
}

impl Serialize for Entries<'_, '_> {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.count))?;
        for i in 0..self.count {
            let entry = (self.source.next.borrow_mut())(self.k, i);
            match entry {
                Ok(e) => seq.serialize_element(&e)?,
                Err(e) => {
                    let msg = e.to_string();
                    *self.source.failed.borrow_mut() = Some(e);
                    return Err(S::Error::custom(msg));
                }
            }
        }
        seq.end()
    }
}

/// An internal inconsistency between the layout and what a run produced.
fn mismatch(what: &str, layout: usize, produced: usize) -> Error {
    Error::Numerical(format!(
        "internal: the run's layout has {layout} {what}, the run produced {produced}"
    ))
}

/// Write the priors and weights of `outcomes`, the run's `metrics.json` (of experiment
/// `experiment`, shard `shard`), `summary.md` and `config.toml` (`resolved`), and the
/// trajectories of every finished pair, to the paths of `layout` (its folders exist).
/// `pair(k, i)` gives the `i`-th case of the run of variant `k`, asked for once each and
/// dropped once written, so that no more than one pair is held at a time. Every file is
/// written whole or not at all. Returns the summary.
pub fn write_outputs(
    layout: &Layout,
    resolved: &str,
    (experiment, shard): (&str, Option<(usize, usize)>),
    outcomes: &[VariantOutcome],
    pair: &mut dyn FnMut(usize, usize) -> Result<FinishedCase>,
) -> Result<Summary> {
    if layout.variants.len() != outcomes.len() {
        return Err(mismatch("variants", layout.variants.len(), outcomes.len()));
    }
    let priors: Vec<Value> = outcomes
        .iter()
        .map(|v| serde_json::to_value(&v.prior_metrics).expect("prior metrics serialise"))
        .collect();
    let mut summary = Summary::new(
        experiment,
        outcomes.iter().map(|v| v.name.as_str()).zip(&priors),
    );
    for (files, v) in layout.variants.iter().zip(outcomes) {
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
        if files.cases.len() != layout.cases.len() {
            return Err(mismatch("cases", files.cases.len(), layout.cases.len()));
        }
    }
    let mut next = |k: usize, i: usize| -> Result<Value> {
        let c = pair(k, i)?;
        let cf = &layout.variants[k].cases[i];
        write_trajectory(&cf.trajectory, &c.trajectory)?;
        match (&cf.end_effector, &c.end_effector) {
            (Some(path), Some(ee)) => write_trajectory(path, ee)?,
            (None, None) => {}
            _ => return Err(mismatch("end-effector paths", 1, 0)),
        }
        summary.case(&outcomes[k].name, &c.entry);
        Ok(c.entry)
    };
    let source = Source {
        next: RefCell::new(&mut next),
        failed: RefCell::new(None),
    };
    let file = MetricsFile {
        experiment,
        format: METRICS_FORMAT,
        shard: shard.map(|(k, n)| format!("{k}/{n}")),
        variants: outcomes
            .iter()
            .zip(&priors)
            .enumerate()
            .map(|(k, (v, priors))| VariantEntry {
                cases: Entries {
                    k,
                    count: layout.cases.len(),
                    source: &source,
                },
                learn: serde_json::to_value(&v.report).expect("a learn report serialises"),
                name: &v.name,
                priors,
            })
            .collect(),
        version: 1,
    };
    write_atomic_with(&layout.metrics, |w| {
        serde_json::to_writer_pretty(&mut *w, &file).map_err(|e| {
            source
                .failed
                .borrow_mut()
                .take()
                .unwrap_or_else(|| Error::io(&layout.metrics, &std::io::Error::other(e)))
        })?;
        w.write_all(b"\n")
            .map_err(|e| Error::io(&layout.metrics, &e))
    })?;
    write_atomic(&layout.summary, summary.text().as_bytes())?;
    write_atomic(&layout.config, resolved.as_bytes())?;
    Ok(summary)
}
