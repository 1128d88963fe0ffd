//! Demonstration CSV: header `t,<names>[,d<names>]`, one row per sample.

use std::path::Path;

use nalgebra::DMatrix;

use super::atomic::{read_text, write_atomic};
use super::table::{format_table, parse_table, Table};
use crate::demonstration::{Demonstration, MIN_SAMPLES};
use crate::error::{Error, InputKind, Location, Result};

/// Coordinate names, `d × n` positions and, when given, `d × n` velocities.
pub(crate) type Columns = (Vec<String>, DMatrix<f64>, Option<DMatrix<f64>>);

/// Split a table's columns into positions and, when every position has its `d<name>`
/// column, velocities. A column `d<name>` counts as a velocity only if `<name>` is a
/// column too; velocities for some positions but not all are an error.
pub(crate) fn split_columns(table: &Table, origin: &str) -> Result<Columns> {
    let is_velocity = |n: &str| {
        n.strip_prefix('d')
            .is_some_and(|base| table.names.iter().any(|m| m == base))
    };
    if let Some(k) = (0..table.names.len())
        .find(|&k| is_velocity(&table.names[k]) && is_velocity(&table.names[k][1..]))
    {
        let n = &table.names[k];
        return Err(Error::input(
            origin,
            Location::Cell {
                line: 1,
                column: n.clone(),
            },
            InputKind::InvalidValue,
            format!(
                "found `{n}`, the velocity of the velocity column `{}`; expected positions \
                 and their `d<name>` velocities only (accelerations are not read: drop the \
                 column or rename it)",
                &n[1..]
            ),
        ));
    }
    let pos: Vec<usize> = (0..table.names.len())
        .filter(|&k| !is_velocity(&table.names[k]))
        .collect();
    let vel: Vec<Option<usize>> = pos
        .iter()
        .map(|&k| {
            let want = format!("d{}", table.names[k]);
            table.names.iter().position(|m| *m == want)
        })
        .collect();
    let names: Vec<String> = pos.iter().map(|&k| table.names[k].clone()).collect();
    let n = table.times.len();
    let positions = DMatrix::from_fn(names.len(), n, |r, c| table.columns[pos[r]][c]);
    let given = vel.iter().filter(|v| v.is_some()).count();
    let velocities = if given == 0 {
        None
    } else if given == vel.len() {
        Some(DMatrix::from_fn(names.len(), n, |r, c| {
            table.columns[vel[r].expect("all given")][c]
        }))
    } else {
        let missing: Vec<String> = names
            .iter()
            .zip(&vel)
            .filter(|(_, v)| v.is_none())
            .map(|(n, _)| format!("d{n}"))
            .collect();
        return Err(Error::input(
            origin,
            Location::Line(1),
            InputKind::MissingField,
            format!(
                "velocity columns are given for some coordinates but not all; missing: {}",
                missing.join(", ")
            ),
        ));
    };
    Ok((names, positions, velocities))
}

/// Parse demonstration CSV text; `origin` names it in errors and becomes its source.
pub fn parse_demonstration(text: &str, origin: &str) -> Result<Demonstration> {
    let table = parse_table(text, origin, MIN_SAMPLES)?;
    let (names, positions, velocities) = split_columns(&table, origin)?;
    Demonstration::new(origin, names, table.times, positions, velocities)
}

/// Read a demonstration CSV file.
pub fn read_demonstration(path: &Path) -> Result<Demonstration> {
    let origin = path.display().to_string();
    parse_demonstration(&read_text(path)?, &origin)
}

/// Format a demonstration as CSV text (velocity columns only when it has velocities).
pub fn format_demonstration(demo: &Demonstration) -> String {
    let mut header = demo.names().to_vec();
    if demo.velocities().is_some() {
        header.extend(demo.names().iter().map(|n| format!("d{n}")));
    }
    format_table(&header, demo.times(), |i| {
        let mut row: Vec<f64> = demo.positions().column(i).iter().copied().collect();
        if let Some(v) = demo.velocities() {
            row.extend(v.column(i).iter());
        }
        row
    })
}

/// Write a demonstration CSV file, whole or not at all.
pub fn write_demonstration(path: &Path, demo: &Demonstration) -> Result<()> {
    write_atomic(path, format_demonstration(demo).as_bytes())
}
