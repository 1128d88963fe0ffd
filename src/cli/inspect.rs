//! `clamp inspect FILE...`: what a clamp file is and what it holds, or its first error.
//!
//! The kind of a file is told from its content, not its name: JSON by its `format` field
//! (prior, learner state, reproduction report, experiment metrics, a run's outputs
//! marker), CSV by its header (weights `demo,...`, else a demonstration, trajectory or
//! joint-space recording), TOML by its keys (`[[obstacle]]` scene, `[[demo]]` manifest,
//! `[data]` experiment, or the resolved `config.toml` of a run by its header). Each kind
//! has its module, which reads the file with clamp's own reader where there is one, so
//! that inspecting a file checks it as the command that takes it would.

mod csv_line;
mod demo;
mod experiment;
mod fields;
mod manifest;
mod marker;
mod metrics;
mod numbers;
mod prior;
mod record;
mod report;
mod scene;
mod sniff;
mod spheres;
mod state;
mod weights;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clamp::api::io;
use clamp::api::{Error, InputKind, Location, Result};
use clamp::jaco2::collision::SPHERES_FORMAT;

use sniff::Syntax;

/// Arguments of `clamp inspect`.
#[derive(clap::Args)]
pub struct Args {
    /// Files to inspect: demonstration, trajectory, joint-space and weights CSVs; scene,
    /// manifest, experiment and resolved-config TOMLs; prior, learner-state, reproduction
    /// report, metrics and run-marker JSONs. Each is summarised, or the first error in it
    /// reported (exit 2, naming the file and the line or field).
    ///
    /// The kind is told from the content, not the file name: JSON by its `format` field
    /// (`clamp-prior`, `clamp-learner-state`, `clamp-reproduce-report`, `clamp-metrics`,
    /// `clamp-run-outputs`, `clamp-pair`); CSV by its header (`demo,i,t,d,w` or `demo,i,w`: the weights of
    /// `clamp weights` or `clamp run`; `t,...`: a demonstration, a trajectory, or a
    /// joint-space or link recording of `clamp fk` / `clamp ik`); TOML by its keys
    /// (`[[obstacle]]`: a scene; `[[demo]]`: a scenario manifest; `[data]`: an
    /// experiment, or the resolved `config.toml` of a run, told by its first line).
    #[arg(required = true)]
    files: Vec<PathBuf>,
}

/// The summary of one file: its kind, then what it holds.
fn describe(path: &Path) -> Result<String> {
    let text = io::read_text(path)?;
    let origin = path.display().to_string();
    match sniff::syntax(&text, path) {
        Some(Syntax::Json) => describe_json(&text, &origin, path),
        Some(Syntax::Toml) => describe_toml(&text, &origin, path),
        Some(Syntax::Csv) => describe_csv(&text, &origin),
        None => Err(Error::input(
            origin,
            Location::Whole,
            InputKind::UnknownFormat,
            "the file holds no data; expected a clamp CSV (header `t,...` or `demo,...`), \
             TOML or JSON file",
        )),
    }
}

/// A JSON file by its `format`.
fn describe_json(text: &str, origin: &str, path: &Path) -> Result<String> {
    let value = io::parse_json(text, origin)?;
    match value.get("format").and_then(|f| f.as_str()) {
        Some(io::PRIOR_FORMAT) => prior::describe(value, origin),
        Some(clamp::prior::STATE_FORMAT) => state::describe(value, origin),
        Some(report::FORMAT) => report::describe(&value, origin),
        Some(clamp::experiment::METRICS_FORMAT) => metrics::describe(&value, origin),
        Some(marker::FORMAT) => marker::describe(&value, origin, path),
        Some(record::FORMAT) => record::describe(&value, origin),
        other => Err(Error::input(
            origin,
            Location::Field("format".into()),
            InputKind::UnknownFormat,
            format!(
                "found {}, expected one of \"{}\", \"{}\", \"{}\", \"{}\", \"{}\", \"{}\"",
                other.map_or("no format".into(), |f| format!("\"{f}\"")),
                io::PRIOR_FORMAT,
                clamp::prior::STATE_FORMAT,
                report::FORMAT,
                clamp::experiment::METRICS_FORMAT,
                marker::FORMAT,
                record::FORMAT
            ),
        )),
    }
}

/// A TOML file by its keys.
fn describe_toml(text: &str, origin: &str, path: &Path) -> Result<String> {
    let table = io::parse_toml(text, origin)?;
    if table.get("format").and_then(|f| f.as_str()) == Some(SPHERES_FORMAT) {
        spheres::describe(path)
    } else if table.contains_key("data") || experiment::is_resolved(text) {
        experiment::describe(text, origin, path)
    } else if table.contains_key("demo") {
        manifest::describe(&table, path)
    } else if table.is_empty() || table.contains_key("obstacle") {
        scene::describe(text, origin)
    } else {
        let first = table.keys().next().cloned().unwrap_or_default();
        Err(Error::input(
            origin,
            Location::Field(first.clone()),
            InputKind::UnknownFormat,
            format!(
                "found key `{first}`; expected a scene (`[[obstacle]]` tables), a manifest \
                 (`[[demo]]` tables), an experiment (a `[data]` table) or a spheres file \
                 (`format = \"{SPHERES_FORMAT}\"`)"
            ),
        ))
    }
}

/// A CSV file by its header.
fn describe_csv(text: &str, origin: &str) -> Result<String> {
    if weights::is_weights(text) {
        weights::describe(text, origin)
    } else {
        demo::describe(text, origin)
    }
}

/// Inspect every file; the first bad one ends the command with its error.
pub fn run(args: Args) -> Result<ExitCode> {
    for f in &args.files {
        let summary = describe(f)?;
        println!("{}: {summary}", f.display());
    }
    Ok(ExitCode::SUCCESS)
}
