//! Demonstrations from Python: each a path to a demonstration CSV, or a tuple
//! `(times, positions)` / `(times, positions, velocities)` of a `(T,)` array and `(T, d)`
//! arrays, its coordinates named by `names` (default `x, y, z` for up to three, else
//! `x1..xd`). An array demo is named `demos[k]` in errors.

use std::path::PathBuf;

use clamp::api::{io, Demonstration, InputKind};
use pyo3::prelude::*;
use pyo3::types::{PyList, PyString, PyTuple};

use crate::arrays::{columns, vector};
use crate::errors::{input, IntoPy};

/// The default coordinate names of `d` coordinates.
pub fn default_names(d: usize) -> Vec<String> {
    match d {
        1..=3 => ["x", "y", "z"][..d].iter().map(|s| s.to_string()).collect(),
        _ => (1..=d).map(|k| format!("x{k}")).collect(),
    }
}

/// One demonstration of the list `arg`, item `k`.
fn demo(
    obj: &Bound<'_, PyAny>,
    k: usize,
    arg: &str,
    names: Option<&[String]>,
) -> PyResult<Demonstration> {
    let label = format!("{arg}[{k}]");
    if obj.cast::<PyTuple>().is_ok() || obj.cast::<PyList>().is_ok() {
        let items: Vec<Bound<'_, PyAny>> = obj.try_iter()?.collect::<PyResult<_>>()?;
        if !(2..=3).contains(&items.len()) {
            return Err(input(&label, InputKind::WrongShape, format!(
                "a sequence of {} items, expected (times, positions) or (times, positions, velocities)",
                items.len()
            )));
        }
        let times = vector(&items[0], &format!("{label}: times"))?;
        let positions = columns(&items[1], &format!("{label}: positions"))?;
        let velocities = match items.get(2) {
            Some(v) if !v.is_none() => Some(columns(v, &format!("{label}: velocities"))?),
            _ => None,
        };
        let names = match names {
            Some(n) => n.to_vec(),
            None => default_names(positions.nrows()),
        };
        return Demonstration::new(label, names, times, positions, velocities).py();
    }
    if obj.cast::<PyString>().is_ok() || obj.hasattr("__fspath__")? {
        let path: PathBuf = obj.extract()?;
        return io::read_demonstration(&path).py();
    }
    Err(input(
        &label,
        InputKind::WrongType,
        format!(
        "found `{}`, expected a path to a demonstration CSV or (times, positions[, velocities])",
        obj.get_type().name()?
    ),
    ))
}

/// Every demonstration of the list `obj` (at least one).
pub fn demos(
    obj: &Bound<'_, PyAny>,
    arg: &str,
    names: Option<Vec<String>>,
) -> PyResult<Vec<Demonstration>> {
    if obj.cast::<PyString>().is_ok()
        || obj.cast::<PyTuple>().is_ok()
        || obj.hasattr("__fspath__")?
    {
        return Err(input(
            arg,
            InputKind::WrongType,
            "expected a list of demonstrations",
        ));
    }
    let items: Vec<Bound<'_, PyAny>> = obj
        .try_iter()
        .map_err(|_| {
            input(
                arg,
                InputKind::WrongType,
                "expected a list of demonstrations",
            )
        })?
        .collect::<PyResult<_>>()?;
    if items.is_empty() {
        return Err(input(arg, InputKind::TooFewRows, "no demonstrations given"));
    }
    items
        .iter()
        .enumerate()
        .map(|(k, o)| demo(o, k, arg, names.as_deref()))
        .collect()
}
