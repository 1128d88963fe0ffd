//! JSON values (reports, listings) as Python objects: dicts, lists, floats, strings.

use pyo3::prelude::*;

/// `value` as the Python object `json.loads` makes of its text.
pub fn to_py<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).expect("a JSON value serialises");
    py.import("json")?.call_method1("loads", (text,))
}

/// A serialisable value as a Python object.
pub fn of<'py, T: serde::Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(value)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    to_py(py, &v)
}
