//! [`Params`]: a plugin's parameters, checked against its declaration, defaults filled in.

use super::plugin::{ParamDefault, ParamSpec, ParamType, Plugin};
use super::spec::PluginSpec;
use crate::error::{Error, InputKind, Location, Result};

/// A parameter value after checking.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// A finite float.
    Float(f64),
    /// An integer.
    Int(i64),
    /// A bool.
    Bool(bool),
    /// A string or a choice.
    Str(String),
    /// A list of finite floats.
    FloatList(Vec<f64>),
}

/// The checked parameters of one plugin instance: every declared parameter with its
/// given or default value. Builders read them with the typed getters and report values
/// out of range with [`Params::invalid`].
#[derive(Debug, Clone)]
pub struct Params {
    plugin: &'static str,
    origin: String,
    prefix: String,
    values: Vec<(&'static str, Option<ParamValue>)>,
}

fn accepted(specs: &[ParamSpec]) -> String {
    if specs.is_empty() {
        "it takes no parameters".into()
    } else {
        let names: Vec<_> = specs
            .iter()
            .map(|s| format!("{} ({})", s.name, s.ty.describe()))
            .collect();
        format!("accepted: {}", names.join(", "))
    }
}

fn finite(v: f64) -> Option<f64> {
    crate::linalg::out_of_range(v).is_none().then_some(v)
}

/// Convert one given value to the declared type; `None` when it does not fit.
fn convert(ty: ParamType, v: &toml::Value, textual: bool) -> Option<ParamValue> {
    use toml::Value as V;
    match (ty, v) {
        (ParamType::Float, V::Float(f)) => finite(*f).map(ParamValue::Float),
        (ParamType::Float, V::Integer(i)) => Some(ParamValue::Float(*i as f64)),
        (ParamType::Int, V::Integer(i)) => Some(ParamValue::Int(*i)),
        (ParamType::Bool, V::Boolean(b)) => Some(ParamValue::Bool(*b)),
        (ParamType::Str, V::String(s)) => Some(ParamValue::Str(s.clone())),
        (ParamType::Choice(c), V::String(s)) => {
            c.contains(&s.as_str()).then(|| ParamValue::Str(s.clone()))
        }
        (ParamType::FloatList, V::Array(a)) => a
            .iter()
            .map(|x| match x {
                V::Float(f) => finite(*f),
                V::Integer(i) => Some(*i as f64),
                _ => None,
            })
            .collect::<Option<Vec<_>>>()
            .map(ParamValue::FloatList),
        (_, V::String(s)) if textual => {
            let s = s.trim();
            match ty {
                ParamType::Float => s
                    .parse::<f64>()
                    .ok()
                    .and_then(finite)
                    .map(ParamValue::Float),
                ParamType::Int => s.parse().ok().map(ParamValue::Int),
                ParamType::Bool => s.parse().ok().map(ParamValue::Bool),
                ParamType::FloatList => s
                    .split(';')
                    .map(|x| x.trim().parse::<f64>().ok().and_then(finite))
                    .collect::<Option<Vec<_>>>()
                    .map(ParamValue::FloatList),
                _ => None,
            }
        }
        _ => None,
    }
}

/// Why `v` did not convert to `ty`, when it is of the right kind but out of range: an
/// integer beyond 64 bits, a number that is not finite, a choice not offered.
fn mismatch(ty: ParamType, v: &toml::Value) -> (InputKind, &'static str) {
    let text = match v {
        toml::Value::String(s) => s.trim().to_string(),
        toml::Value::Float(f) => f.to_string(),
        toml::Value::Array(a) => a
            .iter()
            .map(|x| match x {
                toml::Value::Float(f) => f.to_string(),
                other => other.to_string(),
            })
            .collect::<Vec<_>>()
            .join(";"),
        other => other.to_string(),
    };
    let digits = text.strip_prefix(['-', '+']).unwrap_or(&text);
    match ty {
        ParamType::Int if !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()) => (
            InputKind::InvalidValue,
            ", an integer beyond the 64-bit range (±9.2e18)",
        ),
        ParamType::Float | ParamType::FloatList
            if text
                .split(';')
                .any(|x| x.trim().parse::<f64>().is_ok_and(|f| !f.is_finite())) =>
        {
            (InputKind::NonFinite, ", not a finite number")
        }
        ParamType::Float | ParamType::FloatList
            if text.split(';').any(|x| {
                x.trim()
                    .parse::<f64>()
                    .is_ok_and(|f| f.abs() > crate::linalg::MAX_MAGNITUDE)
            }) =>
        {
            (
                InputKind::InvalidValue,
                ", a number beyond ±1e150 (its square overflows)",
            )
        }
        ParamType::Choice(_) if matches!(v, toml::Value::String(_)) => {
            (InputKind::InvalidValue, ", not one of the choices")
        }
        _ => (InputKind::WrongType, ""),
    }
}

fn default_value(d: &ParamDefault) -> Option<ParamValue> {
    match *d {
        ParamDefault::Required | ParamDefault::Unset => None,
        ParamDefault::Float(v) => Some(ParamValue::Float(v)),
        ParamDefault::Int(v) => Some(ParamValue::Int(v)),
        ParamDefault::Bool(v) => Some(ParamValue::Bool(v)),
        ParamDefault::Str(v) => Some(ParamValue::Str(v.to_string())),
        ParamDefault::FloatList(v) => Some(ParamValue::FloatList(v.to_vec())),
    }
}

impl Params {
    /// Check `spec`'s parameters against `plugin`'s declaration: unknown names, wrong types
    /// and missing required parameters are errors that list what is accepted.
    pub fn resolve(plugin: &'static Plugin, spec: &PluginSpec) -> Result<Params> {
        let field = |k: &str| Location::Field(spec.field(k));
        for (key, _) in spec.table.iter() {
            if !plugin.params.iter().any(|p| p.name == key) {
                return Err(Error::input(
                    spec.origin.clone(),
                    field(key),
                    InputKind::UnknownParameter,
                    format!(
                        "{} `{}` has no parameter `{key}`; {}",
                        plugin.kind(),
                        plugin.name,
                        accepted(plugin.params)
                    ),
                ));
            }
        }
        let mut values = Vec::with_capacity(plugin.params.len());
        for p in plugin.params {
            let value = match spec.table.get(p.name) {
                Some(v) => Some(convert(p.ty, v, spec.textual).ok_or_else(|| {
                    let (kind, why) = mismatch(p.ty, v);
                    Error::input(
                        spec.origin.clone(),
                        field(p.name),
                        kind,
                        format!("found `{v}`{why}, expected {}", p.ty.describe()),
                    )
                })?),
                None => {
                    if p.default == ParamDefault::Required {
                        return Err(Error::input(
                            spec.origin.clone(),
                            field(p.name),
                            InputKind::MissingField,
                            format!(
                                "{} `{}` needs `{}` ({}): {}",
                                plugin.kind(),
                                plugin.name,
                                p.name,
                                p.ty.describe(),
                                p.doc
                            ),
                        ));
                    }
                    default_value(&p.default)
                }
            };
            values.push((p.name, value));
        }
        Ok(Params {
            plugin: plugin.name,
            origin: spec.origin.clone(),
            prefix: spec.prefix.clone(),
            values,
        })
    }

    /// The plugin these parameters are for.
    pub fn plugin(&self) -> &'static str {
        self.plugin
    }

    /// Where the parameters came from.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// Every declared parameter with its value (`None`: unset).
    pub fn values(&self) -> &[(&'static str, Option<ParamValue>)] {
        &self.values
    }

    /// The value of `name`, `None` when unset.
    pub fn get(&self, name: &str) -> Option<&ParamValue> {
        self.values
            .iter()
            .find(|(n, _)| *n == name)
            .and_then(|(_, v)| v.as_ref())
    }

    fn undeclared(&self, name: &str, ty: &str) -> Error {
        Error::Registry(format!(
            "plugin `{}` reads parameter `{name}` as {ty}, but declares no such parameter",
            self.plugin
        ))
    }

    /// An optional float.
    pub fn opt_f64(&self, name: &str) -> Result<Option<f64>> {
        match self.get(name) {
            Some(ParamValue::Float(v)) => Ok(Some(*v)),
            None if self.declares(name) => Ok(None),
            _ => Err(self.undeclared(name, "float")),
        }
    }

    /// A float (declared with a default or required).
    pub fn f64(&self, name: &str) -> Result<f64> {
        self.opt_f64(name)?
            .ok_or_else(|| self.undeclared(name, "float"))
    }

    /// An integer.
    pub fn i64(&self, name: &str) -> Result<i64> {
        match self.get(name) {
            Some(ParamValue::Int(v)) => Ok(*v),
            _ => Err(self.undeclared(name, "integer")),
        }
    }

    /// A non-negative integer as `usize`; negative values are reported as invalid.
    pub fn usize(&self, name: &str) -> Result<usize> {
        let v = self.i64(name)?;
        usize::try_from(v).map_err(|_| self.invalid(name, format!("found {v}, expected ≥ 0")))
    }

    /// A bool.
    pub fn bool(&self, name: &str) -> Result<bool> {
        match self.get(name) {
            Some(ParamValue::Bool(v)) => Ok(*v),
            _ => Err(self.undeclared(name, "bool")),
        }
    }

    /// A string or choice.
    pub fn str(&self, name: &str) -> Result<&str> {
        match self.get(name) {
            Some(ParamValue::Str(v)) => Ok(v),
            _ => Err(self.undeclared(name, "string")),
        }
    }

    /// A choice as the typed enum `T` of a parameters struct (serde, its variants named
    /// as the choices). A choice the table declares but `T` does not know is a registry
    /// error (the table and the struct disagree), never a silent default.
    pub fn choice<T: serde::de::DeserializeOwned>(&self, name: &str) -> Result<T> {
        let s = self.str(name)?;
        serde_json::from_value(serde_json::Value::String(s.to_string())).map_err(|e| {
            Error::Registry(format!(
                "plugin `{}` declares `{s}` for `{name}`, which its parameters do not know: {e}",
                self.plugin
            ))
        })
    }

    /// An optional list of floats.
    pub fn opt_list(&self, name: &str) -> Result<Option<&[f64]>> {
        match self.get(name) {
            Some(ParamValue::FloatList(v)) => Ok(Some(v)),
            None if self.declares(name) => Ok(None),
            _ => Err(self.undeclared(name, "list")),
        }
    }

    /// A list of floats.
    pub fn list(&self, name: &str) -> Result<&[f64]> {
        self.opt_list(name)?
            .ok_or_else(|| self.undeclared(name, "list"))
    }

    fn declares(&self, name: &str) -> bool {
        self.values.iter().any(|(n, _)| *n == name)
    }

    /// A bad-input error for a parameter whose value is out of range, naming the origin
    /// and the field.
    pub fn invalid(&self, name: &str, message: impl Into<String>) -> Error {
        let field = if self.prefix.is_empty() {
            name.to_string()
        } else {
            format!("{}.{name}", self.prefix)
        };
        Error::input(
            self.origin.clone(),
            Location::Field(field),
            InputKind::InvalidValue,
            format!("{}: {}", self.plugin, message.into()),
        )
    }

    /// A float that must be `> 0`.
    pub fn positive(&self, name: &str) -> Result<f64> {
        let v = self.f64(name)?;
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(name, format!("found {v}, expected > 0")))
        }
    }

    /// A float that must be `≥ 0`.
    pub fn non_negative(&self, name: &str) -> Result<f64> {
        let v = self.f64(name)?;
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(self.invalid(name, format!("found {v}, expected ≥ 0")))
        }
    }
}
