//! `plugins` and `run`: the registry's listing (`clamp plugins --json`) and the
//! experiment runner (`clamp run`).

use std::path::{Path, PathBuf};

use clamp::experiment::{run as run_experiment, slug, Experiment, BUILTIN_NAME, BUILTIN_REACHING};
use pyo3::prelude::*;

use crate::errors::IntoPy;

/// Every registered plugin, as `clamp plugins --json` lists them: dicts with `kind`,
/// `name`, `summary` and `params` (each with `name`, `type`, `default`, `doc`).
#[pyfunction]
pub fn plugins(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    let listing = clamp::registry().py()?.listing();
    crate::json::of(py, &listing)
}

/// Run an experiment (`clamp run`): without a file the built-in reaching experiment;
/// writes its outputs to `out` (default `runs/<name>`) and returns `metrics.json` as a dict.
#[pyfunction]
#[pyo3(signature = (experiment=None, out=None))]
pub fn run(
    py: Python<'_>,
    experiment: Option<PathBuf>,
    out: Option<PathBuf>,
) -> PyResult<Bound<'_, PyAny>> {
    let registry = clamp::registry().py()?;
    let exp = match &experiment {
        Some(p) => Experiment::read(p, registry).py()?,
        None => Experiment::parse(BUILTIN_REACHING, BUILTIN_NAME, Path::new("."), registry).py()?,
    };
    let out = out.unwrap_or_else(|| PathBuf::from("runs").join(slug(&exp.name)));
    let outcome = py
        .detach(|| run_experiment(&exp, &out, None, registry))
        .py()?;
    crate::json::to_py(py, outcome.metrics.as_ref().expect("run keeps the metrics"))
}
