//! A learner state JSON (`clamp learn --state`, `clamp update`): how many demos it holds,
//! their coordinates and grid, and the prior it gives now.

use clamp::api::{IncrementalLearner, Result};
use clamp::prior::incremental::Incremental;
use serde_json::Value;

use super::numbers::{count, num, sampling};
use super::prior::{headline, mean_ends};

/// What the command line kept of its preprocessing and weight (`pipeline`, opaque to the
/// learner; absent in states written by other programs).
fn pipeline(value: &Value) -> Option<String> {
    let p = value.get("pipeline")?;
    let mut parts = Vec::new();
    if let Some(w) = p.get("weight").and_then(Value::as_str) {
        parts.push(format!("weight {w}"));
    }
    if let Some(pre) = p.get("preprocessing").and_then(Value::as_object) {
        let words: Vec<String> = pre
            .iter()
            .filter(|(_, v)| !v.is_null())
            .map(|(k, v)| format!("{k} {}", v.as_str().map_or(v.to_string(), str::to_string)))
            .collect();
        parts.push(format!("preprocessing {}", words.join(", ")));
    }
    (!parts.is_empty()).then(|| parts.join("; "))
}

/// The learner's parameters in one line.
fn params(l: &Incremental) -> String {
    let p = &l.params;
    format!(
        "structure {}, alpha {}, beta {}, variance floor {} (+ {}), min weight {}",
        p.structure.name(),
        num(p.alpha),
        num(p.beta),
        num(p.floor.relative),
        num(p.floor.absolute),
        num(p.min_weight)
    )
}

/// What a state holding demos says: its coordinates and grid, and the mean start and end
/// of the prior it gives now (as `clamp update` would write it).
fn holdings(l: &Incremental) -> Result<String> {
    if l.posterior.is_none() {
        return Ok("no demos yet".into());
    }
    let prior = l.prior()?.prior;
    let [start, end] = mean_ends(&prior);
    Ok(format!(
        "{}\n  {}\n  its prior now: {start}\n  its prior now: {end}",
        headline(&prior),
        sampling(prior.times())
    ))
}

/// The summary of a learner state file's JSON `value`.
pub(super) fn describe(value: Value, origin: &str) -> Result<String> {
    let l = clamp::prior::state::from_json(&value, origin)?;
    let mut s = format!(
        "learner state: incremental ({}), {} assimilated, {}\n  {}",
        l.params.structure.name(),
        count(l.count, "demo"),
        holdings(&l)?,
        params(&l)
    );
    if let Some(p) = pipeline(&value) {
        s.push_str(&format!("\n  {p}"));
    }
    Ok(s)
}
