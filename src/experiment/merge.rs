//! `clamp merge`: join the `metrics.json` of shards into one summary.

use std::path::{Path, PathBuf};

use serde_json::Value;

use super::outputs::{summary_md, METRICS_FORMAT};
use crate::api::io::{check_format, parse_json, read_text, write_atomic};
use crate::api::{Error, InputKind, Location, Result};

/// Join the shard folders `dirs` into `out`: `metrics.json` with every variant's cases from
/// all shards (in case order) and its `summary.md`.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Value> {
    let mut merged: Option<Value> = None;
    for d in dirs {
        let path = d.join("metrics.json");
        let origin = path.display().to_string();
        let v = parse_json(&read_text(&path)?, &origin)?;
        check_format(&v, &origin, METRICS_FORMAT, &[1])?;
        match &mut merged {
            None => merged = Some(v),
            Some(m) => {
                if m["experiment"] != v["experiment"] {
                    return Err(Error::input(
                        origin,
                        Location::Field("experiment".into()),
                        InputKind::InvalidValue,
                        format!(
                            "experiment {} differs from {}",
                            v["experiment"], m["experiment"]
                        ),
                    ));
                }
                let empty = Vec::new();
                for nv in v["variants"].as_array().unwrap_or(&empty) {
                    let list = m["variants"].as_array_mut().expect("variants");
                    match list.iter_mut().find(|x| x["name"] == nv["name"]) {
                        Some(x) => {
                            let cases = x["cases"].as_array_mut().expect("cases");
                            cases.extend(nv["cases"].as_array().cloned().unwrap_or_default());
                        }
                        None => list.push(nv.clone()),
                    }
                }
            }
        }
    }
    let mut m = merged.ok_or_else(|| {
        Error::input(
            "clamp merge",
            Location::Whole,
            InputKind::TooFewRows,
            "no shard folders given",
        )
    })?;
    if let Some(list) = m["variants"].as_array_mut() {
        for v in list {
            if let Some(cases) = v["cases"].as_array_mut() {
                cases.sort_by_key(|c| c["index"].as_u64().unwrap_or(0));
                cases.dedup_by_key(|c| c["index"].as_u64());
            }
        }
    }
    m["shard"] = Value::Null;
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, &e))?;
    write_atomic(
        &out.join("metrics.json"),
        (serde_json::to_string_pretty(&m).expect("json") + "\n").as_bytes(),
    )?;
    write_atomic(&out.join("summary.md"), summary_md(&m).as_bytes())?;
    Ok(m)
}
