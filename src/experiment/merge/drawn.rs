//! What the figures of a merged run show, read back from the shards' files: the priors,
//! the weights and the trajectories they wrote, the start, goal, via-points and
//! certified closest point of every case from their metrics, and the demos preprocessed
//! again with the variant's options (deterministic, as in the run).

use std::path::Path;

use serde::Deserialize;
use serde_json::Value;

use super::super::config::{Experiment, Variant};
use super::super::data::Data;
use super::super::figures::{Drawn, DrawnCase};
use super::super::layout::VariantFiles;
use super::super::learn::preprocessed;
use crate::api::certificate::ClosestPoint;
use crate::api::io::{read_prior, read_text, read_trajectory};
use crate::api::{Error, GaussMarkovPrior, InputKind, Location, Result, Trajectory};
use crate::body::ReproductionBody;
use crate::jaco2::Robot;
use crate::plot::Marks;

/// One case of a variant as read back.
pub(super) struct ReadCase {
    start: Vec<f64>,
    goal: Vec<f64>,
    marks: Marks,
    trajectory: Trajectory,
    end_effector: Option<Trajectory>,
}

/// One variant as read back.
pub(super) struct ReadVariant {
    name: String,
    demos: Vec<Trajectory>,
    weights: Vec<Vec<f64>>,
    priors: Vec<GaussMarkovPrior>,
    cases: Vec<ReadCase>,
    robot: Option<Robot>,
}

impl ReadVariant {
    /// The figures' view of it.
    pub(super) fn drawn(&self) -> Drawn<'_> {
        Drawn {
            name: &self.name,
            demos: &self.demos,
            weights: &self.weights,
            priors: &self.priors,
            cases: self
                .cases
                .iter()
                .map(|c| DrawnCase {
                    start: &c.start,
                    goal: &c.goal,
                    marks: c.marks.clone(),
                    trajectory: &c.trajectory,
                    end_effector: c.end_effector.as_ref(),
                })
                .collect(),
            robot: self.robot.as_ref(),
        }
    }
}

/// `weights.csv` (`demo,i,w`) back as one list of weights per demo.
fn read_weights(path: &Path) -> Result<Vec<Vec<f64>>> {
    let origin = path.display().to_string();
    let text = read_text(path)?;
    let mut lines = text.lines().enumerate();
    let bad = |line: usize, msg: String| {
        Error::input(
            origin.clone(),
            Location::Line(line),
            InputKind::InvalidValue,
            msg,
        )
    };
    match lines.next() {
        Some((_, "demo,i,w")) => {}
        _ => return Err(bad(1, "expected the header `demo,i,w`".into())),
    }
    let mut weights: Vec<Vec<f64>> = Vec::new();
    for (n, line) in lines {
        let cells: Vec<&str> = line.split(',').collect();
        let parsed = match cells.as_slice() {
            [k, i, w] => k
                .parse::<usize>()
                .ok()
                .zip(i.parse::<usize>().ok())
                .zip(w.parse::<f64>().ok()),
            _ => None,
        };
        let Some(((k, i), w)) = parsed else {
            return Err(bad(n + 1, format!("found `{line}`, expected demo,i,w")));
        };
        if k == weights.len() + 1 {
            weights.push(Vec::new());
        }
        let demos = weights.len();
        match weights.last_mut() {
            Some(ws) if k == demos && i == ws.len() => ws.push(w),
            _ => {
                return Err(bad(
                    n + 1,
                    format!("found `{line}`, expected the rows in order"),
                ))
            }
        }
    }
    Ok(weights)
}

/// The fields of a certified closest point in `metrics.json` (a clearance written as
/// `null` was not finite: −∞).
#[derive(Deserialize)]
struct Closest {
    clearance: Option<f64>,
    interval: usize,
    fraction: f64,
    time: f64,
    sphere: usize,
    obstacle: usize,
    obstacle_label: String,
    centre: [f64; 3],
}

/// The value at `key` of a case entry as a `T`.
fn parse<T: serde::de::DeserializeOwned>(
    v: Value,
    origin: &str,
    field: &str,
    key: &str,
) -> Result<T> {
    serde_json::from_value(v).map_err(|e| {
        Error::input(
            origin,
            Location::Field(format!("{field}.{key}")),
            InputKind::WrongType,
            e.to_string(),
        )
    })
}

/// What a case's entry of `metrics.json` says of its start, goal and marks.
fn case_marks(c: &Value, origin: &str, field: &str) -> Result<(Vec<f64>, Vec<f64>, Marks)> {
    let get = |key: &str| -> Result<Value> {
        c.get(key).cloned().ok_or_else(|| {
            Error::input(
                origin,
                Location::Field(format!("{field}.{key}")),
                InputKind::MissingField,
                format!("expected `{key}`"),
            )
        })
    };
    let start: Vec<f64> = parse(get("start")?, origin, field, "start")?;
    let goal: Vec<f64> = parse(get("goal")?, origin, field, "goal")?;
    let via: Vec<(f64, Vec<f64>)> = parse(get("via")?, origin, field, "via")?;
    let closest = match c.pointer("/assessment/clearance/closest") {
        None | Some(Value::Null) => None,
        Some(v) => {
            let p: Closest = parse(v.clone(), origin, field, "assessment.clearance.closest")?;
            Some(ClosestPoint {
                clearance: p.clearance.unwrap_or(f64::NEG_INFINITY),
                interval: p.interval,
                fraction: p.fraction,
                time: p.time,
                sphere: p.sphere,
                obstacle: p.obstacle,
                obstacle_label: p.obstacle_label,
                centre: p.centre,
            })
        }
    };
    Ok((start, goal, Marks { closest, via }))
}

/// Read variant `variant` back from the files `sources` (the shards' paths of every
/// file of the merged layout) and the merged metrics of its cases.
pub(super) fn read_variant(
    exp: &Experiment,
    data: &Data,
    variant: &Variant,
    sources: &VariantFiles,
    cases: &[Value],
    metrics_origin: &str,
    registry: &crate::api::registry::Registry,
) -> Result<ReadVariant> {
    let priors = if sources.priors_after.is_empty() {
        vec![read_prior(&sources.prior)?]
    } else {
        sources
            .priors_after
            .iter()
            .map(|p| read_prior(p))
            .collect::<Result<Vec<_>>>()?
    };
    let read_cases = sources
        .cases
        .iter()
        .zip(cases)
        .enumerate()
        .map(|(i, (files, c))| {
            let field = format!("variants[{}].cases[{i}]", variant.name);
            let (start, goal, marks) = case_marks(c, metrics_origin, &field)?;
            Ok(ReadCase {
                start,
                goal,
                marks,
                trajectory: read_trajectory(&files.trajectory)?,
                end_effector: files
                    .end_effector
                    .as_ref()
                    .map(|p| read_trajectory(p))
                    .transpose()?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(ReadVariant {
        name: variant.name.clone(),
        demos: preprocessed(exp, data, variant)?,
        weights: read_weights(&sources.weights)?,
        priors,
        cases: read_cases,
        robot: ReproductionBody::chain(&variant.choices.body, registry)?,
    })
}
