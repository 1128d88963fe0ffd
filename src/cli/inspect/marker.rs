//! The marker a run leaves in its output folder (`.clamp-run.json`, format
//! `clamp-run-outputs`): the files and folders that run wrote, which a rerun replaces.
//! Summarised by kind, with the listed files that are no longer there.

use std::collections::BTreeMap;
use std::path::Path;

use clamp::api::io::check_format;
use clamp::api::Result;
use serde_json::Value;

use super::fields::Field;
use super::numbers::count;

/// The `format` of the marker.
pub(super) use clamp::experiment::MARKER_FORMAT as FORMAT;

/// How many of `files` there are of each extension: `4 .csv, 2 .json`.
fn by_extension(files: &[&str]) -> String {
    let mut tally: BTreeMap<String, usize> = BTreeMap::new();
    for f in files {
        let ext = Path::new(f)
            .extension()
            .map_or("(none)".into(), |e| format!(".{}", e.to_string_lossy()));
        *tally.entry(ext).or_default() += 1;
    }
    let parts: Vec<String> = tally.iter().map(|(e, n)| format!("{n} {e}")).collect();
    parts.join(", ")
}

/// The summary of the marker at `path`, whose JSON is `value`.
pub(super) fn describe(value: &Value, origin: &str, path: &Path) -> Result<String> {
    check_format(value, origin, FORMAT, &[1])?;
    let m = Field::root(value, origin);
    let files = m.get("files")?.strings()?;
    let folders = m.get("folders")?.strings()?;
    let base = path.parent().unwrap_or(Path::new("."));
    let missing: Vec<&str> = files
        .iter()
        .copied()
        .filter(|f| !base.join(f).exists())
        .collect();
    let mut s = format!(
        "run outputs marker (`clamp run`, `clamp merge`): {} and {} written by the run\n  \
         files: {}",
        count(files.len(), "file"),
        count(folders.len(), "folder"),
        by_extension(&files)
    );
    if !missing.is_empty() {
        s.push_str(&format!(
            "\n  {} no longer there: {}",
            count(missing.len(), "listed file"),
            missing.join(", ")
        ));
    }
    Ok(s)
}
