//! Fields of a JSON file read by path, so that a missing or mistyped one is an error that
//! names the file and the field (`variants[0].cases[2].report.iterations`).

use clamp::api::{Error, InputKind, Location, Result};
use serde_json::Value;

/// A JSON value with the file it came from and its field path.
#[derive(Clone)]
pub(super) struct Field<'a> {
    value: &'a Value,
    origin: &'a str,
    path: String,
}

/// A short text of `v` for messages: strings quoted, long values cut.
fn found(v: &Value) -> String {
    let s = v.to_string();
    if s.chars().count() > 40 {
        format!("{}…", s.chars().take(40).collect::<String>())
    } else {
        s
    }
}

impl<'a> Field<'a> {
    /// The whole file.
    pub fn root(value: &'a Value, origin: &'a str) -> Self {
        Field {
            value,
            origin,
            path: String::new(),
        }
    }

    /// The path of `key` below this field.
    fn join(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// A bad-input error at this field.
    pub fn error(&self, kind: InputKind, msg: impl Into<String>) -> Error {
        let location = if self.path.is_empty() {
            Location::Whole
        } else {
            Location::Field(self.path.clone())
        };
        Error::input(self.origin, location, kind, msg)
    }

    /// The wrong-type error at this field.
    fn wrong(&self, expected: &str) -> Error {
        self.error(
            InputKind::WrongType,
            format!("found {}, expected {expected}", found(self.value)),
        )
    }

    /// The field `key` of this object: required.
    pub fn get(&self, key: &str) -> Result<Field<'a>> {
        let object = self
            .value
            .as_object()
            .ok_or_else(|| self.wrong("an object"))?;
        match object.get(key) {
            Some(value) => Ok(Field {
                value,
                origin: self.origin,
                path: self.join(key),
            }),
            None => Err(Error::input(
                self.origin,
                Location::Field(self.join(key)),
                InputKind::MissingField,
                format!("missing, expected a `{key}` field here"),
            )),
        }
    }

    /// The field `key` of this object, or `None` when it is absent or `null`.
    pub fn opt(&self, key: &str) -> Option<Field<'a>> {
        self.value
            .get(key)
            .filter(|v| !v.is_null())
            .map(|value| Field {
                value,
                origin: self.origin,
                path: self.join(key),
            })
    }

    /// The items of this array, each with its path.
    pub fn items(&self) -> Result<Vec<Field<'a>>> {
        let list = self.value.as_array().ok_or_else(|| self.wrong("a list"))?;
        Ok(list
            .iter()
            .enumerate()
            .map(|(i, value)| Field {
                value,
                origin: self.origin,
                path: format!("{}[{i}]", self.path),
            })
            .collect())
    }

    /// Whether this field is `null`.
    pub fn is_null(&self) -> bool {
        self.value.is_null()
    }

    /// A finite number.
    pub fn f64(&self) -> Result<f64> {
        self.value
            .as_f64()
            .filter(|x| x.is_finite())
            .ok_or_else(|| self.wrong("a finite number"))
    }

    /// A finite number, or `None` for `null`.
    pub fn opt_f64(&self) -> Result<Option<f64>> {
        if self.is_null() {
            Ok(None)
        } else {
            self.f64().map(Some)
        }
    }

    /// A non-negative integer.
    pub fn usize(&self) -> Result<usize> {
        self.value
            .as_u64()
            .map(|n| n as usize)
            .ok_or_else(|| self.wrong("a non-negative integer"))
    }

    /// `true` or `false`.
    pub fn bool(&self) -> Result<bool> {
        self.value
            .as_bool()
            .ok_or_else(|| self.wrong("true or false"))
    }

    /// A string.
    pub fn str(&self) -> Result<&'a str> {
        self.value.as_str().ok_or_else(|| self.wrong("a string"))
    }

    /// A string, or `None` for `null`.
    pub fn opt_str(&self) -> Result<Option<&'a str>> {
        if self.is_null() {
            Ok(None)
        } else {
            self.str().map(Some)
        }
    }

    /// A list of strings.
    pub fn strings(&self) -> Result<Vec<&'a str>> {
        self.items()?.iter().map(|s| s.str()).collect()
    }
}
