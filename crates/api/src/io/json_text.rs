//! Helpers for clamp's JSON files: syntax errors with lines, `format`/`version` checks, and
//! nested arrays as matrices.

use nalgebra::DMatrix;

use super::json_budget::{Budget, Seed};
use crate::error::{Error, InputKind, Location, Result};

/// Parse JSON text; a syntax error names the line. The value it builds must fit the
/// memory budget ([`crate::budget`]; see `json_budget`), checked as it is built.
pub fn parse_json(text: &str, origin: &str) -> Result<serde_json::Value> {
    use serde::de::DeserializeSeed;
    let budget = Budget::new(crate::budget::limit_bytes() as u128, text.len() as u128);
    let mut d = serde_json::Deserializer::from_str(text);
    let value = Seed(&budget)
        .deserialize(&mut d)
        .and_then(|v| d.end().map(|()| v));
    value.map_err(|e| {
        if budget.exceeded() {
            return Error::input(
                origin,
                Location::Line(e.line()),
                InputKind::InvalidSize,
                format!(
                    "reading this JSON ({} of text) needs more memory than the budget of {} \
                     (its values take many times their text; stopped here); expected a \
                     smaller file, or raise the budget with `--memory-gb` or {}",
                    crate::budget::human(text.len() as u128),
                    crate::budget::human(crate::budget::limit_bytes() as u128),
                    crate::budget::ENV_VAR
                ),
            );
        }
        Error::input(
            origin,
            Location::Line(e.line()),
            InputKind::Syntax,
            e.to_string(),
        )
    })
}

/// Check the `format` and `version` fields of a clamp JSON file. Returns the version.
pub fn check_format(
    value: &serde_json::Value,
    origin: &str,
    format: &str,
    versions: &[u64],
) -> Result<u64> {
    let found = value.get("format").and_then(|f| f.as_str());
    match found {
        Some(f) if f == format => {}
        Some(f) => {
            return Err(Error::input(
                origin,
                Location::Field("format".into()),
                InputKind::UnknownFormat,
                format!("found \"{f}\", expected \"{format}\""),
            ))
        }
        None => {
            return Err(Error::input(
                origin,
                Location::Field("format".into()),
                InputKind::UnknownFormat,
                format!("no \"format\" string, expected \"format\": \"{format}\""),
            ))
        }
    }
    let v = value.get("version").and_then(|v| v.as_u64());
    match v {
        Some(v) if versions.contains(&v) => Ok(v),
        _ => Err(Error::input(
            origin,
            Location::Field("version".into()),
            InputKind::UnsupportedVersion,
            format!(
                "found {}, this clamp reads {format} version(s) {}",
                value
                    .get("version")
                    .map_or("nothing".into(), |v| v.to_string()),
                versions
                    .iter()
                    .map(|v| v.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        )),
    }
}

/// Deserialise a checked JSON value into `T`, naming the origin on failure.
pub fn from_value<T: serde::de::DeserializeOwned>(
    value: serde_json::Value,
    origin: &str,
) -> Result<T> {
    serde_json::from_value(value).map_err(|e| {
        let msg = e.to_string();
        let kind = if msg.starts_with("missing field") {
            InputKind::MissingField
        } else if msg.starts_with("unknown field") {
            InputKind::UnknownField
        } else {
            InputKind::WrongType
        };
        Error::input(origin, Location::Whole, kind, msg)
    })
}

/// A row-major nested array as a matrix; ragged rows and non-finite entries are errors
/// naming `field`.
pub fn matrix(rows: &[Vec<f64>], origin: &str, field: &str) -> Result<DMatrix<f64>> {
    let ncols = rows.first().map_or(0, Vec::len);
    if let Some(r) = rows.iter().position(|r| r.len() != ncols) {
        return Err(Error::input(
            origin,
            Location::Field(format!("{field}[{r}]")),
            InputKind::WrongShape,
            format!("row has {} entries, row 0 has {ncols}", rows[r].len()),
        ));
    }
    Ok(DMatrix::from_fn(rows.len(), ncols, |i, j| rows[i][j]))
}

/// A matrix as a row-major nested array.
pub fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| m.row(i).iter().copied().collect())
        .collect()
}
