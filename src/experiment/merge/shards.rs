//! The shards `clamp merge` joins, read and checked: each folder's `metrics.json` (its
//! format and keys) and `config.toml`, one resolved configuration for all, each shard
//! number once, and none missing.

use std::path::{Path, PathBuf};

use serde_json::Value;

use super::super::difference::first_difference;
use super::super::outputs::METRICS_FORMAT;
use super::super::run::Shard;
use crate::api::io::{check_format, parse_json, parse_toml, read_text};
use crate::api::{Error, InputKind, Location, Result};

/// Keys of `metrics.json`.
const METRICS_KEYS: &[&str] = &["format", "version", "experiment", "shard", "variants"];

/// Keys of each variant of `metrics.json`.
const VARIANT_KEYS: &[&str] = &["name", "learn", "priors", "cases"];

/// One shard folder as read.
pub(super) struct ShardDir {
    /// The folder.
    pub dir: PathBuf,
    /// Its `metrics.json`.
    pub metrics: Value,
    /// Its `config.toml` as text.
    pub config: String,
    /// Which shard it is (`1/1` for an unsharded run).
    pub shard: Shard,
}

fn bad(origin: &Path, field: &str, kind: InputKind, msg: impl Into<String>) -> Error {
    let location = if field.is_empty() {
        Location::Whole
    } else {
        Location::Field(field.into())
    };
    Error::input(origin.display().to_string(), location, kind, msg)
}

fn deny(obj: &Value, keys: &[&str], origin: &Path, prefix: &str) -> Result<()> {
    let Some(map) = obj.as_object() else {
        return Err(bad(
            origin,
            prefix,
            InputKind::WrongType,
            "expected an object",
        ));
    };
    match map.keys().find(|k| !keys.contains(&k.as_str())) {
        Some(k) => Err(bad(
            origin,
            &if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            },
            InputKind::UnknownField,
            format!("accepted: {}", keys.join(", ")),
        )),
        None => Ok(()),
    }
}

/// Read the shard folder `dir`.
pub(super) fn read(dir: &Path) -> Result<ShardDir> {
    let path = dir.join("metrics.json");
    let origin = path.display().to_string();
    let metrics = parse_json(&read_text(&path)?, &origin)?;
    check_format(&metrics, &origin, METRICS_FORMAT, &[1])?;
    deny(&metrics, METRICS_KEYS, &path, "")?;
    let variants = metrics["variants"].as_array().ok_or_else(|| {
        bad(
            &path,
            "variants",
            InputKind::MissingField,
            "expected a list of variants",
        )
    })?;
    for (k, v) in variants.iter().enumerate() {
        deny(v, VARIANT_KEYS, &path, &format!("variants[{k}]"))?;
    }
    let shard = match &metrics["shard"] {
        Value::Null => Shard { index: 1, count: 1 },
        Value::String(s) => Shard::parse(s).map_err(|e| e.with_origin(&origin))?,
        other => {
            return Err(bad(
                &path,
                "shard",
                InputKind::WrongType,
                format!("found `{other}`, expected \"K/N\" or null"),
            ))
        }
    };
    let config = read_text(&dir.join("config.toml"))?;
    Ok(ShardDir {
        dir: dir.to_path_buf(),
        metrics,
        config,
        shard,
    })
}

/// Refuse shards of different resolved configurations, the same shard twice, shards of
/// different counts, and missing shards. The shards come back in shard order.
pub(super) fn check(mut shards: Vec<ShardDir>) -> Result<Vec<ShardDir>> {
    let first = &shards[0];
    let first_config = first.dir.join("config.toml");
    let reference = toml::Value::Table(parse_toml(
        &first.config,
        &first_config.display().to_string(),
    )?);
    for s in &shards[1..] {
        let path = s.dir.join("config.toml");
        let mine = toml::Value::Table(parse_toml(&s.config, &path.display().to_string())?);
        if let Some((field, found, expected)) = first_difference(&mine, &reference, "") {
            return Err(bad(
                &path,
                &field,
                InputKind::InvalidValue,
                format!(
                    "found {found}, but {} has {expected}: the shards of one merge must come \
                     from one resolved configuration",
                    first_config.display()
                ),
            ));
        }
    }
    let count = first.shard.count;
    for s in &shards {
        if s.shard.count != count {
            return Err(bad(
                &s.dir.join("metrics.json"),
                "shard",
                InputKind::InvalidValue,
                format!(
                    "found shard {}/{}, but {} is shard {}/{count}: expected shards of one split",
                    s.shard.index,
                    s.shard.count,
                    first.dir.display(),
                    first.shard.index
                ),
            ));
        }
    }
    shards.sort_by_key(|s| s.shard.index);
    for w in shards.windows(2) {
        if w[0].shard.index == w[1].shard.index {
            return Err(bad(
                &w[1].dir.join("metrics.json"),
                "shard",
                InputKind::InvalidValue,
                format!(
                    "shard {}/{count} is given twice (also {}); expected each shard once",
                    w[1].shard.index,
                    w[0].dir.display()
                ),
            ));
        }
    }
    let missing: Vec<String> = (1..=count)
        .filter(|k| !shards.iter().any(|s| s.shard.index == *k))
        .map(|k| k.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(Error::input(
            "clamp merge",
            Location::Whole,
            InputKind::MissingField,
            format!(
                "shard{} {} of {count} missing (given: {}); expected every shard of the split",
                if missing.len() == 1 { "" } else { "s" },
                missing.join(", "),
                shards
                    .iter()
                    .map(|s| format!("{} ({})", s.shard.index, s.dir.display()))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        ));
    }
    Ok(shards)
}
