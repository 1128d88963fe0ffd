//! What the figures of a merged run show, read back from the shards' files: the priors,
//! the weights and the trajectories they wrote, the start, goal, via-points and
//! certified closest point of every case from their metrics, and the demos preprocessed
//! again with the variant's options (deterministic, as in the run).

use std::path::Path;

use serde_json::Value;

use super::super::config::{Experiment, Variant};
use super::super::data::Data;
use super::super::figures::Drawn;
use super::super::finished::FinishedCase;
use super::super::layout::VariantFiles;
use super::super::learn::preprocessed;
use crate::api::io::{read_prior, read_text, read_trajectory};
use crate::api::{Error, GaussMarkovPrior, InputKind, Location, Result, Trajectory};
use crate::body::ReproductionBody;
use crate::jaco2::Robot;

/// One variant as read back.
pub(super) struct ReadVariant {
    name: String,
    demos: Vec<Trajectory>,
    weights: Vec<Vec<f64>>,
    priors: Vec<GaussMarkovPrior>,
    cases: Vec<FinishedCase>,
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
            cases: self.cases.iter().map(FinishedCase::drawn).collect(),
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
            FinishedCase::read(
                c.clone(),
                read_trajectory(&files.trajectory)?,
                files
                    .end_effector
                    .as_ref()
                    .map(|p| read_trajectory(p))
                    .transpose()?,
                metrics_origin,
                &field,
            )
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
