//! Prior JSON: `{"format": "clamp-prior", "version": 1, "names", "times", "initial":
//! {"mean", "cov"}, "transitions": [{"phi", "u", "q"}, ...]}`, matrices as row-major nested
//! arrays.

use std::path::Path;

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use super::atomic::{read_text, write_atomic};
use super::json_text::{check_format, from_value, matrix, parse_json, rows};
use crate::error::Result;
use crate::prior::{GaussMarkovPrior, Transition};

/// The `format` of prior files.
pub const PRIOR_FORMAT: &str = "clamp-prior";
/// The `version` of prior files this clamp writes.
pub const PRIOR_VERSION: u64 = 1;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct InitialFile {
    mean: Vec<f64>,
    cov: Vec<Vec<f64>>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TransitionFile {
    phi: Vec<Vec<f64>>,
    u: Vec<f64>,
    q: Vec<Vec<f64>>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PriorFile {
    format: String,
    version: u64,
    names: Vec<String>,
    times: Vec<f64>,
    initial: InitialFile,
    transitions: Vec<TransitionFile>,
}

/// A prior from an already-parsed JSON value (e.g. embedded in another file).
pub fn prior_from_json(value: serde_json::Value, origin: &str) -> Result<GaussMarkovPrior> {
    check_format(&value, origin, PRIOR_FORMAT, &[PRIOR_VERSION])?;
    let file: PriorFile = from_value(value, origin)?;
    let transitions = file
        .transitions
        .iter()
        .enumerate()
        .map(|(i, t)| {
            Ok(Transition {
                phi: matrix(&t.phi, origin, &format!("transitions[{i}].phi"))?,
                u: DVector::from_vec(t.u.clone()),
                q: matrix(&t.q, origin, &format!("transitions[{i}].q"))?,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    GaussMarkovPrior::new(
        origin,
        file.names,
        file.times,
        DVector::from_vec(file.initial.mean),
        matrix(&file.initial.cov, origin, "initial.cov")?,
        transitions,
    )
}

/// Parse prior JSON text.
pub fn parse_prior(text: &str, origin: &str) -> Result<GaussMarkovPrior> {
    prior_from_json(parse_json(text, origin)?, origin)
}

/// Read a prior JSON file.
pub fn read_prior(path: &Path) -> Result<GaussMarkovPrior> {
    let origin = path.display().to_string();
    parse_prior(&read_text(path)?, &origin)
}

/// The prior as a JSON value.
pub fn prior_to_json(prior: &GaussMarkovPrior) -> serde_json::Value {
    let file = PriorFile {
        format: PRIOR_FORMAT.into(),
        version: PRIOR_VERSION,
        names: prior.names().to_vec(),
        times: prior.times().to_vec(),
        initial: InitialFile {
            mean: prior.initial_mean().iter().copied().collect(),
            cov: rows(prior.initial_cov()),
        },
        transitions: prior
            .transitions()
            .iter()
            .map(|t| TransitionFile {
                phi: rows(&t.phi),
                u: t.u.iter().copied().collect(),
                q: rows(&t.q),
            })
            .collect(),
    };
    serde_json::to_value(file).expect("a prior of finite numbers serialises")
}

/// Format a prior as JSON text.
pub fn format_prior(prior: &GaussMarkovPrior) -> String {
    let mut s = serde_json::to_string_pretty(&prior_to_json(prior))
        .expect("a prior of finite numbers serialises");
    s.push('\n');
    s
}

/// Write a prior JSON file, whole or not at all.
pub fn write_prior(path: &Path, prior: &GaussMarkovPrior) -> Result<()> {
    write_atomic(path, format_prior(prior).as_bytes())
}
