//! Plugins chosen from Python as on the command line: a word `"NAME:key=value,..."`, or
//! a dict `{"name": NAME, key: value, ...}` whose values keep their Python types (as a
//! TOML table of an experiment file does).

use clamp::api::registry::PluginSpec;
use clamp::api::InputKind;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use crate::errors::{input, IntoPy};

/// The plugin `obj` names (a word or a dict); `arg` (the keyword) names it in errors.
pub fn spec(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<PluginSpec> {
    if let Ok(word) = obj.cast::<PyString>() {
        return PluginSpec::parse_word(&word.extract::<String>()?, arg).py();
    }
    if obj.cast::<PyDict>().is_ok() {
        let value = toml_value(obj, arg)?;
        return PluginSpec::from_toml(&value, arg, "").py();
    }
    Err(input(
        arg,
        InputKind::WrongType,
        "expected a plugin as a word `NAME:key=value,...` or a dict {\"name\": NAME, ...}",
    ))
}

/// The plugin `obj` names, or the word `default` when `obj` is `None`.
pub fn spec_or(obj: Option<&Bound<'_, PyAny>>, arg: &str, default: &str) -> PyResult<PluginSpec> {
    match obj {
        Some(o) if !o.is_none() => spec(o, arg),
        _ => PluginSpec::parse_word(default, arg).py(),
    }
}

/// A Python value as TOML: bool, int, float, str, lists and tuples, dicts with string keys.
pub fn toml_value(obj: &Bound<'_, PyAny>, arg: &str) -> PyResult<toml::Value> {
    if obj.cast::<PyBool>().is_ok() {
        return Ok(toml::Value::Boolean(obj.extract()?));
    }
    if obj.cast::<PyInt>().is_ok() {
        return match obj.extract::<i64>() {
            Ok(i) => Ok(toml::Value::Integer(i)),
            Err(_) => Err(input(
                arg,
                InputKind::InvalidValue,
                "an integer out of range",
            )),
        };
    }
    if obj.cast::<PyFloat>().is_ok() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(toml::Value::String(s.extract::<String>()?));
    }
    if obj.cast::<PyList>().is_ok() || obj.cast::<PyTuple>().is_ok() {
        let items = obj
            .try_iter()?
            .map(|item| toml_value(&item?, arg))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(toml::Value::Array(items));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            let Ok(key) = k.extract::<String>() else {
                return Err(input(arg, InputKind::WrongType, "expected string keys"));
            };
            table.insert(key, toml_value(&v, arg)?);
        }
        return Ok(toml::Value::Table(table));
    }
    // numpy scalars and anything else that is a real number.
    if let Ok(v) = obj.extract::<f64>() {
        return Ok(toml::Value::Float(v));
    }
    Err(input(
        arg,
        InputKind::WrongType,
        format!(
            "found a value of type `{}`, expected a bool, number, string, list or dict",
            obj.get_type().name()?
        ),
    ))
}
