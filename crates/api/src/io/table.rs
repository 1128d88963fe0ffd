//! The numeric CSV table shared by the demonstration and trajectory readers: a header
//! with `t` first, then rows of finite numbers with strictly increasing `t`.

use std::collections::HashSet;

use crate::error::{Error, InputKind, Location, Result};

/// A parsed numeric table.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Table {
    /// Column names after `t`.
    pub names: Vec<String>,
    /// The `t` column.
    pub times: Vec<f64>,
    /// One vector per column after `t`.
    pub columns: Vec<Vec<f64>>,
}

/// Parse CSV `text` from `origin` (named in errors), requiring at least `min_rows` rows.
pub(crate) fn parse_table(text: &str, origin: &str, min_rows: usize) -> Result<Table> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_reader(text.as_bytes());
    let mut records = reader.records();
    let syntax = |e: csv::Error| {
        let line = e.position().map_or(0, |p| p.line() as usize);
        Error::input(
            origin,
            Location::Line(line),
            InputKind::Syntax,
            e.to_string(),
        )
    };
    let header = match records.next() {
        None => {
            return Err(Error::input(
                origin,
                Location::Whole,
                InputKind::MissingHeader,
                "the file is empty; expected a header row `t,<names>`",
            ))
        }
        Some(r) => r.map_err(syntax)?,
    };
    let header_line = header.position().map_or(1, |p| p.line() as usize);
    let cells: Vec<String> = header.iter().map(str::to_string).collect();
    if cells.iter().all(|c| c.parse::<f64>().is_ok()) {
        return Err(Error::input(
            origin,
            Location::Line(header_line),
            InputKind::MissingHeader,
            "the first row holds numbers; expected a header row `t,<names>`",
        ));
    }
    if cells[0] != "t" {
        return Err(Error::input(
            origin,
            Location::Line(header_line),
            InputKind::TimeNotFirst,
            format!("first column is `{}`, expected `t`", cells[0]),
        ));
    }
    let mut seen = HashSet::new();
    for c in &cells {
        if c.is_empty() {
            return Err(Error::input(
                origin,
                Location::Line(header_line),
                InputKind::MissingHeader,
                "a header cell is empty; every column needs a name",
            ));
        }
        if !seen.insert(c.as_str()) {
            return Err(Error::input(
                origin,
                Location::Cell {
                    line: header_line,
                    column: c.clone(),
                },
                InputKind::DuplicateColumn,
                format!("column `{c}` appears twice"),
            ));
        }
    }
    if cells.len() < 2 {
        return Err(Error::input(
            origin,
            Location::Line(header_line),
            InputKind::MissingHeader,
            "only a `t` column; expected at least one coordinate column after it",
        ));
    }
    let mut times = Vec::new();
    let mut columns = vec![Vec::new(); cells.len() - 1];
    for rec in records {
        let rec = rec.map_err(syntax)?;
        let line = rec.position().map_or(0, |p| p.line() as usize);
        if rec.len() != cells.len() {
            return Err(Error::input(
                origin,
                Location::Line(line),
                InputKind::RaggedRow,
                format!(
                    "{} cells, expected {} as in the header",
                    rec.len(),
                    cells.len()
                ),
            ));
        }
        for (k, cell) in rec.iter().enumerate() {
            let at = || Location::Cell {
                line,
                column: cells[k].clone(),
            };
            let v: f64 = cell.parse().map_err(|_| {
                Error::input(
                    origin,
                    at(),
                    InputKind::NotANumber,
                    format!("found `{cell}`, expected a number"),
                )
            })?;
            if let Some((kind, expected)) = crate::linalg::out_of_range(v) {
                return Err(Error::input(
                    origin,
                    at(),
                    kind,
                    format!("found `{cell}`, {expected}"),
                ));
            }
            if k == 0 {
                if let Some(&prev) = times.last() {
                    if v <= prev {
                        return Err(Error::input(
                            origin,
                            at(),
                            InputKind::TimeNotIncreasing,
                            format!("t = {v} follows t = {prev}; times must strictly increase"),
                        ));
                    }
                }
                times.push(v);
            } else {
                columns[k - 1].push(v);
            }
        }
    }
    if times.len() < min_rows {
        return Err(Error::input(
            origin,
            Location::Whole,
            InputKind::TooFewRows,
            format!("{} data rows, expected at least {min_rows}", times.len()),
        ));
    }
    Ok(Table {
        names: cells[1..].to_vec(),
        times,
        columns,
    })
}

/// Format a table as CSV text (shortest round-trip float formatting).
pub(crate) fn format_table(
    header: &[String],
    times: &[f64],
    rows: impl Fn(usize) -> Vec<f64>,
) -> String {
    let mut out = String::with_capacity(32 * times.len() * (header.len() + 1));
    out.push('t');
    for h in header {
        out.push(',');
        out.push_str(h);
    }
    out.push('\n');
    for (i, t) in times.iter().enumerate() {
        out.push_str(&t.to_string());
        for v in rows(i) {
            out.push(',');
            out.push_str(&v.to_string());
        }
        out.push('\n');
    }
    out
}
