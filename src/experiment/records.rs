//! The record of every finished (variant, case) pair, written atomically into
//! `OUT/.clamp-work/` the moment the pair is solved, so that `clamp run --resume`
//! continues a run that was stopped (a preempted Slurm task, say) where it stopped.
//!
//! ```text
//! OUT/.clamp-work/
//!   config.toml               the resolved configuration of the run that writes here
//!   <variant>/<case>.json     {"format": "clamp-pair", "version": 1, "config": HASH,
//!                              "variant", "case", "entry": its metrics.json entry,
//!                              "trajectory": CSV text, "end_effector": CSV text | null}
//! ```
//!
//! A record counts only when its `config` is the hash of the run's resolved
//! configuration ([`config_hash`]); `--resume` refuses a folder whose `config.toml` is
//! that of another configuration, naming the first field that differs.

use std::path::Path;

use serde_json::{json, Value};

use super::difference::first_difference;
use super::finished::FinishedCase;
use crate::api::io::{check_format, format_trajectory, parse_json, parse_toml, parse_trajectory};
use crate::api::io::{read_text, write_atomic};
use crate::api::{Error, InputKind, Location, Result};

/// The folder of the records inside a run's output folder.
pub const WORK_DIR: &str = ".clamp-work";

/// The `format` of a record.
pub const RECORD_FORMAT: &str = "clamp-pair";

/// Keys of a record.
const KEYS: &[&str] = &[
    "format",
    "version",
    "config",
    "variant",
    "case",
    "entry",
    "trajectory",
    "end_effector",
];

/// The hash of a resolved configuration (`config.toml` text): 64-bit FNV-1a of its
/// lines that are not comments, as 16 hex digits. Stable across platforms and builds.
pub fn config_hash(resolved: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for line in resolved.lines().filter(|l| !l.starts_with('#')) {
        for b in line.bytes().chain([b'\n']) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

/// Refuse to resume into a folder whose records come from another configuration than
/// `resolved` (of hash `hash`; its `config.toml` at `path`, when there is one), naming
/// the first field that differs.
pub(super) fn check_resume(path: &Path, resolved: &str, hash: &str) -> Result<()> {
    if !path.is_file() {
        return Ok(());
    }
    let text = read_text(path)?;
    if config_hash(&text) == hash {
        return Ok(());
    }
    let origin = path.display().to_string();
    let theirs = toml::Value::Table(parse_toml(&text, &origin)?);
    let ours = toml::Value::Table(parse_toml(resolved, "the experiment")?);
    let (field, location) = match first_difference(&theirs, &ours, "") {
        Some((field, found, expected)) => (
            format!("found {found}, but the experiment has {expected}: "),
            Location::Field(field),
        ),
        None => (String::new(), Location::Whole),
    };
    Err(Error::input(
        origin,
        location,
        InputKind::InvalidValue,
        format!(
            "{field}the finished pairs in this folder come from another resolved \
             configuration, and --resume continues only a run of the same one; run \
             without --resume to start over, or choose another --out"
        ),
    ))
}

/// Write the record of `done`, the pair (`variant`, `case`) of the configuration
/// `hash`, to `path`, atomically.
pub(super) fn write_record(
    path: &Path,
    hash: &str,
    variant: &str,
    case: &str,
    done: &FinishedCase,
) -> Result<()> {
    let v = json!({
        "format": RECORD_FORMAT,
        "version": 1,
        "config": hash,
        "variant": variant,
        "case": case,
        "entry": done.entry,
        "trajectory": format_trajectory(&done.trajectory),
        "end_effector": done.end_effector.as_ref().map(format_trajectory),
    });
    let text = serde_json::to_string(&v).expect("a record serialises") + "\n";
    write_atomic(path, text.as_bytes())
}

fn bad(origin: &str, field: &str, kind: InputKind, msg: impl Into<String>) -> Error {
    Error::input(origin, Location::Field(field.into()), kind, msg)
}

/// The record at `path` of the pair (`variant`, `case`) of configuration `hash`, or
/// `None` when there is none or it belongs to another configuration or pair (a record
/// a run of another configuration left, which this run solves again). A record that
/// does not parse is bad input naming its file.
pub(super) fn read_record(
    path: &Path,
    hash: &str,
    variant: &str,
    case: &str,
) -> Result<Option<FinishedCase>> {
    if !path.is_file() {
        return Ok(None);
    }
    let origin = path.display().to_string();
    let v = parse_json(&read_text(path)?, &origin)?;
    check_format(&v, &origin, RECORD_FORMAT, &[1])?;
    let obj = v.as_object().expect("checked by check_format");
    if let Some(k) = obj.keys().find(|k| !KEYS.contains(&k.as_str())) {
        return Err(bad(
            &origin,
            k,
            InputKind::UnknownField,
            format!("accepted: {}", KEYS.join(", ")),
        ));
    }
    let mine = v["config"] == hash && v["variant"] == variant && v["case"] == case;
    if !mine {
        return Ok(None);
    }
    let text = |key: &str| -> Result<Option<&str>> {
        match &v[key] {
            Value::Null => Ok(None),
            Value::String(s) => Ok(Some(s.as_str())),
            other => Err(bad(
                &origin,
                key,
                InputKind::WrongType,
                format!("found `{other}`, expected the CSV text of a trajectory"),
            )),
        }
    };
    let trajectory = text("trajectory")?.ok_or_else(|| {
        bad(
            &origin,
            "trajectory",
            InputKind::MissingField,
            "expected the CSV text of the trajectory",
        )
    })?;
    let at = |key: &str| format!("{origin}: {key}");
    let trajectory = parse_trajectory(trajectory, &at("trajectory"))?;
    let end_effector = text("end_effector")?
        .map(|t| parse_trajectory(t, &at("end_effector")))
        .transpose()?;
    FinishedCase::read(
        v["entry"].clone(),
        trajectory,
        end_effector,
        &origin,
        "entry",
    )
    .map(Some)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hash_ignores_comments_only() {
        let a = "# from a.toml\nname = \"x\"\n";
        let b = "# from b.toml\nname = \"x\"\n";
        assert_eq!(config_hash(a), config_hash(b));
        assert_ne!(config_hash(a), config_hash("name = \"y\"\n"));
        assert_eq!(config_hash("").len(), 16);
    }

    #[test]
    fn resuming_another_configuration_names_the_field() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("config.toml");
        assert!(check_resume(&p, "a = 1\n", &config_hash("a = 1\n")).is_ok());
        std::fs::write(&p, "# x\n[solver]\nmax_iterations = 7\n").unwrap();
        assert!(check_resume(
            &p,
            "# y\n[solver]\nmax_iterations = 7\n",
            &config_hash("# y\n[solver]\nmax_iterations = 7\n")
        )
        .is_ok());
        let e = check_resume(
            &p,
            "[solver]\nmax_iterations = 9\n",
            &config_hash("[solver]\nmax_iterations = 9\n"),
        )
        .unwrap_err();
        let m = e.to_string();
        assert!(e.is_bad_input(), "{m}");
        assert!(
            m.contains("solver.max_iterations") && m.contains("found 7"),
            "{m}"
        );
    }
}
