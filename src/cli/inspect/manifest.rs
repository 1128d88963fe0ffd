//! A scenario manifest (`scenario.toml` of `clamp synth`: `[[demo]]` tables of `file` and
//! `scene`): read with its demos and scenes as `clamp run` reads it, and summarised.

use std::path::Path;
use std::sync::Arc;

use clamp::api::Result;
use clamp::experiment::{Data, DataSource};

use super::numbers::{count, num};

/// How many of the demos were recorded in `scene`.
fn recorded_in(data: &Data, scene: &Arc<clamp::api::Scene>) -> usize {
    data.demos
        .iter()
        .filter(|d| d.scene().is_some_and(|s| Arc::ptr_eq(s, scene)))
        .count()
}

/// One line on the demos of `data`: how many, their coordinates, rows and durations.
pub(super) fn demos_line(data: &Data) -> String {
    let Some(first) = data.demos.first() else {
        return "no demos".into();
    };
    let rows = data.demos.iter().map(|d| d.len());
    let secs = data.demos.iter().map(|d| d.duration());
    let range = |lo: f64, hi: f64| {
        if lo == hi {
            num(lo)
        } else {
            format!("{} .. {}", num(lo), num(hi))
        }
    };
    format!(
        "{} of {} [{}], {} rows, {} s each",
        count(data.demos.len(), "demo"),
        count(first.position_dim(), "coordinate"),
        first.names().join(", "),
        range(
            rows.clone().min().unwrap_or(0) as f64,
            rows.max().unwrap_or(0) as f64
        ),
        range(
            secs.clone().fold(f64::INFINITY, f64::min),
            secs.fold(0.0, f64::max)
        )
    )
}

/// One line on the scenes of `data`, with how many demos each holds.
pub(super) fn scenes_line(data: &Data) -> String {
    let parts: Vec<String> = data
        .scenes
        .iter()
        .map(|(name, s)| {
            format!(
                "{name} ({}, {})",
                count(s.len(), "obstacle"),
                count(recorded_in(data, s), "demo")
            )
        })
        .collect();
    format!("scenes: {}", parts.join(", "))
}

/// The summary of the manifest at `path` (parsed as `table`).
pub(super) fn describe(table: &toml::Table, path: &Path) -> Result<String> {
    let data = Data::load(&DataSource::Manifest(path.to_path_buf()))?;
    let scenario = table
        .get("scenario")
        .and_then(|s| s.as_str())
        .map_or(String::new(), |s| format!(" `{s}`"));
    Ok(format!(
        "scenario manifest{scenario} (`clamp synth`): {}\n  {}",
        demos_line(&data),
        scenes_line(&data)
    ))
}
