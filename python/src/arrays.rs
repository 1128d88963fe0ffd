//! numpy arrays in and out: any array-like of real numbers is read as a C-contiguous
//! `float64` array (a copy where it is not one already: lists, integer arrays, strided
//! views), and results are new, writable `float64` arrays. A wrong number of
//! dimensions, or values that are not real numbers, is an [`InputError`](crate::errors::InputError)
//! naming the argument. NaN and infinities pass through here: clamp's own checks refuse
//! them with the command line's messages.

use clamp::api::nalgebra::DMatrix;
use clamp::api::{Error, InputKind, Location};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyBytes, PyDict};

use crate::errors::{input, to_py};

/// A row-major array read from Python: its shape and its values.
pub struct Array {
    /// The shape.
    pub shape: Vec<usize>,
    /// The values, row-major (C order).
    pub data: Vec<f64>,
}

/// Read `obj` as a `float64` array of `ndim` dimensions; `arg` names it in errors.
pub fn array(obj: &Bound<'_, PyAny>, arg: &str, ndim: usize) -> PyResult<Array> {
    let py = obj.py();
    let np = py.import("numpy")?;
    let want = match ndim {
        1 => "a 1-D array (a vector) of real numbers",
        2 => "a 2-D array (rows × columns) of real numbers",
        _ => "an array of real numbers",
    };
    let wrong = |found: String| {
        input(
            arg,
            InputKind::WrongType,
            format!("found {found}, expected {want}"),
        )
    };
    let raw = np
        .call_method1("asarray", (obj,))
        .map_err(|_| wrong(format!("`{}`", type_name(obj))))?;
    let kind: String = raw.getattr("dtype")?.getattr("kind")?.extract()?;
    if !matches!(kind.as_str(), "f" | "i" | "u") {
        let dtype = raw.getattr("dtype")?.str()?.to_string();
        return Err(wrong(format!("an array of dtype {dtype}")));
    }
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", "float64")?;
    let a = np.call_method("ascontiguousarray", (raw,), Some(&kwargs))?;
    let shape: Vec<usize> = a.getattr("shape")?.extract()?;
    if shape.len() != ndim {
        return Err(to_py(Error::input(
            arg,
            Location::Whole,
            InputKind::WrongShape,
            format!("found an array of shape {shape:?}, expected {want}"),
        )));
    }
    let bytes = a.call_method0("tobytes")?;
    let bytes = bytes.cast::<PyBytes>()?.as_bytes();
    let data = bytes
        .chunks_exact(8)
        .map(|c| f64::from_ne_bytes(c.try_into().expect("8 bytes")))
        .collect();
    Ok(Array { shape, data })
}

fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "an object".into())
}

/// The number of dimensions numpy sees in `obj` (2 where it sees none: the reader then
/// says what is wrong).
pub fn ndim(obj: &Bound<'_, PyAny>) -> usize {
    let py = obj.py();
    py.import("numpy")
        .and_then(|np| np.call_method1("ndim", (obj,)))
        .and_then(|n| n.extract())
        .unwrap_or(2)
}

/// Read `obj` as a vector of real numbers.
pub fn vector(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<Vec<f64>> {
    Ok(array(obj, arg, 1)?.data)
}

/// Read a `(T, d)` array as the `d × T` matrix whose column `i` is row `i`.
pub fn columns(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<DMatrix<f64>> {
    let a = array(obj, arg, 2)?;
    Ok(DMatrix::from_column_slice(a.shape[1], a.shape[0], &a.data))
}

/// A new writable `float64` array of `shape` holding `data` (row-major).
pub fn to_numpy<'py>(
    py: Python<'py>,
    shape: &[usize],
    data: &[f64],
) -> PyResult<Bound<'py, PyAny>> {
    let mut bytes = Vec::with_capacity(8 * data.len());
    for v in data {
        bytes.extend_from_slice(&v.to_ne_bytes());
    }
    let buffer = PyByteArray::new(py, &bytes);
    let np = py.import("numpy")?;
    let flat = np.call_method1("frombuffer", (buffer, "float64"))?;
    flat.call_method1("reshape", (shape.to_vec(),))
}

/// A `d × n` matrix (column `i` a state or sample) as an `(n, d)` array.
pub fn rows_of<'py>(py: Python<'py>, m: &DMatrix<f64>) -> PyResult<Bound<'py, PyAny>> {
    to_numpy(py, &[m.ncols(), m.nrows()], m.as_slice())
}

/// A matrix as an array of the same shape.
pub fn matrix<'py>(py: Python<'py>, m: &DMatrix<f64>) -> PyResult<Bound<'py, PyAny>> {
    let t = m.transpose();
    to_numpy(py, &[m.nrows(), m.ncols()], t.as_slice())
}

/// Matrices of one shape stacked into a 3-D array `(k, rows, cols)`.
pub fn stack<'py>(
    py: Python<'py>,
    ms: &[&DMatrix<f64>],
    rows: usize,
    cols: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let mut data = Vec::with_capacity(ms.len() * rows * cols);
    for m in ms {
        data.extend_from_slice(m.transpose().as_slice());
    }
    to_numpy(py, &[ms.len(), rows, cols], &data)
}

/// Every value finite, else the command line's message for a flag's values:
/// `arg: field `[k]`: not a finite number: found `v`, expected a finite number`.
pub fn finite(values: &[f64], arg: &str) -> PyResult<()> {
    match values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        None => Ok(()),
        Some((k, v)) => Err(to_py(Error::input(
            arg,
            Location::Field(format!("[{k}]")),
            InputKind::NonFinite,
            format!("found `{v}`, expected a finite number"),
        ))),
    }
}
