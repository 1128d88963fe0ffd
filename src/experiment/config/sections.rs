//! The `[data]` and `[[case]]` sections of an experiment file.

use std::path::{Path, PathBuf};

use super::choices::plugins;
use super::{err, Case, DataSource};
use crate::api::io::{deny_unknown, float_list, string, table};
use crate::api::{InputKind, Location, Result};

pub(super) fn data_source(t: &toml::Table, origin: &str, base: &Path) -> Result<DataSource> {
    deny_unknown(
        t,
        &["scenario", "seed", "demos", "manifest", "files", "scene"],
        origin,
        "data",
    )?;
    let seed = match t.get("seed") {
        None => 1,
        Some(toml::Value::Integer(i)) if *i >= 0 => *i as u64,
        Some(v) => {
            return Err(err(
                origin,
                "data.seed",
                InputKind::WrongType,
                format!("found `{v}`, expected a non-negative integer"),
            ))
        }
    };
    let demos = match t.get("demos") {
        None => None,
        Some(toml::Value::Integer(i)) if *i >= 0 => Some(*i as usize),
        Some(v) => {
            return Err(err(
                origin,
                "data.demos",
                InputKind::WrongType,
                format!("found `{v}`, expected a positive integer"),
            ))
        }
    };
    let path = |v: &toml::Value, field: &str| -> Result<PathBuf> {
        let p = base.join(string(v, origin, field)?);
        if p.exists() {
            Ok(p)
        } else {
            Err(err(
                origin,
                field,
                InputKind::Unreadable,
                format!("no file {}", p.display()),
            ))
        }
    };
    if let Some(s) = t.get("scenario") {
        let name = string(s, origin, "data.scenario")?;
        if !crate::scenario::NAMES.contains(&name.as_str()) {
            return Err(err(
                origin,
                "data.scenario",
                InputKind::InvalidValue,
                format!("`{name}`, expected reaching or placing"),
            ));
        }
        let count = demos.unwrap_or_else(|| crate::scenario::default_demos(&name));
        let at = Location::Field("data.demos".into());
        crate::scenario::check_demos(&name, count, origin, at)?;
        return Ok(DataSource::Scenario { name, seed, demos });
    }
    if let Some(m) = t.get("manifest") {
        return Ok(DataSource::Manifest(path(m, "data.manifest")?));
    }
    if let Some(f) = t.get("files") {
        let arr = f.as_array().ok_or_else(|| {
            err(
                origin,
                "data.files",
                InputKind::WrongType,
                "expected a list of CSV paths",
            )
        })?;
        let files = arr
            .iter()
            .enumerate()
            .map(|(k, v)| path(v, &format!("data.files[{k}]")))
            .collect::<Result<Vec<_>>>()?;
        if files.is_empty() {
            return Err(err(
                origin,
                "data.files",
                InputKind::TooFewRows,
                "expected at least one demonstration",
            ));
        }
        let scene = t.get("scene").map(|v| path(v, "data.scene")).transpose()?;
        return Ok(DataSource::Files { files, scene });
    }
    Err(err(
        origin,
        "data",
        InputKind::MissingField,
        "expected `scenario`, `manifest` or `files`",
    ))
}

/// The tables of the list `key` of `t` (`[[case]]`, `[[case_grid]]`), with their fields.
fn tables<'t>(
    t: &'t toml::Table,
    key: &str,
    origin: &str,
) -> Result<Vec<(&'t toml::Table, String)>> {
    let Some(v) = t.get(key) else {
        return Ok(Vec::new());
    };
    let arr = v.as_array().ok_or_else(|| {
        err(
            origin,
            key,
            InputKind::WrongType,
            format!("expected [[{key}]] tables"),
        )
    })?;
    arr.iter()
        .enumerate()
        .map(|(k, c)| {
            let field = format!("{key}[{}]", k + 1);
            Ok((table(c, origin, &field)?, field))
        })
        .collect()
}

/// The cases of the experiment table `t`: its `[[case]]` tables, then the cases of its
/// `[[case_grid]]` tables, in file order.
pub(super) fn cases(t: &toml::Table, origin: &str) -> Result<Vec<Case>> {
    let mut out = Vec::new();
    for (c, field) in tables(t, "case", origin)? {
        out.push(case(c, origin, &field)?);
    }
    for (g, field) in tables(t, "case_grid", origin)? {
        out.extend(super::grid::grid_cases(g, origin, &field)?);
    }
    Ok(out)
}

pub(super) fn case(t: &toml::Table, origin: &str, field: &str) -> Result<Case> {
    deny_unknown(
        t,
        &["name", "scene", "start", "goal", "via", "events"],
        origin,
        field,
    )?;
    let name = match t.get("name") {
        Some(v) => string(v, origin, &format!("{field}.name"))?,
        None => {
            return Err(err(
                origin,
                field,
                InputKind::MissingField,
                "a case needs a `name`",
            ))
        }
    };
    let mut via = Vec::new();
    if let Some(v) = t.get("via") {
        let arr = v.as_array().ok_or_else(|| {
            err(
                origin,
                &format!("{field}.via"),
                InputKind::WrongType,
                "expected a list of { t, position }",
            )
        })?;
        for (k, item) in arr.iter().enumerate() {
            let f = format!("{field}.via[{k}]");
            let it = table(item, origin, &f)?;
            deny_unknown(it, &["t", "position"], origin, &f)?;
            let t = it
                .get("t")
                .and_then(|x| x.as_float().or(x.as_integer().map(|i| i as f64)))
                .ok_or_else(|| {
                    err(
                        origin,
                        &format!("{f}.t"),
                        InputKind::MissingField,
                        "expected a time `t` (s)",
                    )
                })?;
            let p = it.get("position").ok_or_else(|| {
                err(
                    origin,
                    &format!("{f}.position"),
                    InputKind::MissingField,
                    "expected a `position`",
                )
            })?;
            via.push((t, float_list(p, origin, &format!("{f}.position"))?));
        }
    }
    Ok(Case {
        name,
        field: field.to_string(),
        scene: t
            .get("scene")
            .map(|v| string(v, origin, &format!("{field}.scene")))
            .transpose()?,
        start: t
            .get("start")
            .map(|v| float_list(v, origin, &format!("{field}.start")))
            .transpose()?,
        goal: t
            .get("goal")
            .map(|v| float_list(v, origin, &format!("{field}.goal")))
            .transpose()?,
        via,
        events: t
            .get("events")
            .map(|v| plugins(v, origin, &format!("{field}.events")))
            .transpose()?
            .unwrap_or_default(),
    })
}

pub(super) fn unique<'a>(
    names: impl Iterator<Item = &'a str>,
    origin: &str,
    what: &str,
) -> Result<()> {
    let mut seen = std::collections::HashSet::new();
    for n in names {
        if !seen.insert(n) {
            return Err(err(
                origin,
                what,
                InputKind::InvalidValue,
                format!("name `{n}` is used twice"),
            ));
        }
    }
    Ok(())
}
