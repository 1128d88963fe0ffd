//! Reading TOML with errors that name the file and the line or field: shared by the
//! scene reader here and by configuration readers elsewhere (experiments, learn files).

use crate::error::{Error, InputKind, Location, Result};

/// The 1-based line of byte offset `offset` in `text`.
pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// Parse `text` as a TOML table; a syntax error names the line.
pub fn parse_toml(text: &str, origin: &str) -> Result<toml::Table> {
    text.parse::<toml::Table>().map_err(|e| {
        let line = e.span().map_or(0, |s| line_of(text, s.start));
        Error::input(
            origin,
            Location::Line(line),
            InputKind::Syntax,
            e.message().to_string(),
        )
    })
}

/// A TOML value as a finite float, naming `field` otherwise.
pub fn float(v: &toml::Value, origin: &str, field: &str) -> Result<f64> {
    let x = match v {
        toml::Value::Float(f) => *f,
        toml::Value::Integer(i) => *i as f64,
        other => {
            return Err(Error::input(
                origin,
                Location::Field(field.into()),
                InputKind::WrongType,
                format!("found `{other}`, expected a number"),
            ))
        }
    };
    match crate::linalg::out_of_range(x) {
        None => Ok(x),
        Some((kind, expected)) => Err(Error::input(
            origin,
            Location::Field(field.into()),
            kind,
            format!("found {x:e}, {expected}"),
        )),
    }
}

/// A TOML value as exactly `N` finite floats.
pub fn floats<const N: usize>(v: &toml::Value, origin: &str, field: &str) -> Result<[f64; N]> {
    let arr = v.as_array().filter(|a| a.len() == N).ok_or_else(|| {
        Error::input(
            origin,
            Location::Field(field.into()),
            InputKind::WrongShape,
            format!("found `{v}`, expected a list of {N} numbers"),
        )
    })?;
    let mut out = [0.0; N];
    for (k, x) in arr.iter().enumerate() {
        out[k] = float(x, origin, &format!("{field}[{k}]"))?;
    }
    Ok(out)
}

/// Refuse keys of `table` that are not in `accepted`; `prefix` is the table's field path.
pub fn deny_unknown(
    table: &toml::Table,
    accepted: &[&str],
    origin: &str,
    prefix: &str,
) -> Result<()> {
    for key in table.keys() {
        if !accepted.contains(&key.as_str()) {
            let field = if prefix.is_empty() {
                key.clone()
            } else {
                format!("{prefix}.{key}")
            };
            return Err(Error::input(
                origin,
                Location::Field(field),
                InputKind::UnknownField,
                format!("unknown key `{key}`; accepted: {}", accepted.join(", ")),
            ));
        }
    }
    Ok(())
}

/// A TOML value as a list of finite floats of any length.
pub fn float_list(v: &toml::Value, origin: &str, field: &str) -> Result<Vec<f64>> {
    let arr = v.as_array().ok_or_else(|| {
        Error::input(
            origin,
            Location::Field(field.into()),
            InputKind::WrongType,
            format!("found `{v}`, expected a list of numbers"),
        )
    })?;
    arr.iter()
        .enumerate()
        .map(|(k, x)| float(x, origin, &format!("{field}[{k}]")))
        .collect()
}

/// A TOML value as a string.
pub fn string(v: &toml::Value, origin: &str, field: &str) -> Result<String> {
    v.as_str().map(str::to_string).ok_or_else(|| {
        Error::input(
            origin,
            Location::Field(field.into()),
            InputKind::WrongType,
            format!("found `{v}`, expected a string"),
        )
    })
}

/// A TOML value as a table.
pub fn table<'a>(v: &'a toml::Value, origin: &str, field: &str) -> Result<&'a toml::Table> {
    v.as_table().ok_or_else(|| {
        Error::input(
            origin,
            Location::Field(field.into()),
            InputKind::WrongType,
            format!("found `{v}`, expected a table"),
        )
    })
}
