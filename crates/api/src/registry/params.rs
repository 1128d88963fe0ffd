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
    /// A list of strings.
    StrList(Vec<String>),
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
        (ParamType::StrList, V::Array(a)) => a
            .iter()
            .map(|x| x.as_str().map(str::to_string))
            .collect::<Option<Vec<_>>>()
            .map(ParamValue::StrList),
        (ParamType::StrList, V::String(s)) if textual => Some(ParamValue::StrList(
            s.split(';')
                .map(|x| x.trim().to_string())
                .filter(|x| !x.is_empty())
                .collect(),
        )),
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

/// A typed value as the TOML value a file would hold, so that code's values pass the
/// same checks ([`convert`], [`mismatch`]) as a file's.
fn as_toml(v: &ParamValue) -> toml::Value {
    match v {
        ParamValue::Float(f) => toml::Value::Float(*f),
        ParamValue::Int(i) => toml::Value::Integer(*i),
        ParamValue::Bool(b) => toml::Value::Boolean(*b),
        ParamValue::Str(s) => toml::Value::String(s.clone()),
        ParamValue::FloatList(l) => {
            toml::Value::Array(l.iter().map(|f| toml::Value::Float(*f)).collect())
        }
        ParamValue::StrList(l) => {
            toml::Value::Array(l.iter().map(|s| toml::Value::String(s.clone())).collect())
        }
    }
}

impl Params {
    /// Check `spec`'s parameters against `plugin`'s declaration: unknown names, wrong types
    /// and missing required parameters are errors that list what is accepted.
    pub fn resolve(plugin: &'static Plugin, spec: &PluginSpec) -> Result<Params> {
        let keys: Vec<&str> = spec.table.keys().map(String::as_str).collect();
        Params::collect(plugin, &keys, &spec.origin, &spec.prefix, |p| {
            let Some(v) = spec.table.get(p.name) else {
                return Ok(None);
            };
            convert(p.ty, v, spec.textual).map(Some).ok_or_else(|| {
                let (kind, why) = mismatch(p.ty, v);
                Error::input(
                    spec.origin.clone(),
                    Location::Field(spec.field(p.name)),
                    kind,
                    format!("found `{v}`{why}, expected {}", p.ty.describe()),
                )
            })
        })
    }

    /// Parameters of `plugin` given as typed values by code rather than by a file or a
    /// word (an event built from a typed target): checked as [`Params::resolve`] checks a
    /// spec's — an undeclared name, a value of another type or out of range (a number
    /// that is not finite, a choice not offered), a missing required one are errors
    /// naming `origin` and the field under `prefix` — and the defaults filled in.
    pub fn from_values(
        plugin: &'static Plugin,
        values: &[(&str, ParamValue)],
        origin: &str,
        prefix: &str,
    ) -> Result<Params> {
        let keys: Vec<&str> = values.iter().map(|(k, _)| *k).collect();
        Params::collect(plugin, &keys, origin, prefix, |p| {
            let Some((_, v)) = values.iter().find(|(k, _)| *k == p.name) else {
                return Ok(None);
            };
            let v = as_toml(v);
            convert(p.ty, &v, false).map(Some).ok_or_else(|| {
                let (kind, why) = mismatch(p.ty, &v);
                let field = if prefix.is_empty() {
                    p.name.to_string()
                } else {
                    format!("{prefix}.{}", p.name)
                };
                Error::input(
                    origin,
                    Location::Field(field),
                    kind,
                    format!("found `{v}`{why}, expected {}", p.ty.describe()),
                )
            })
        })
    }

    /// The parameters of `plugin` from `given` (the value of a declared parameter, `None`
    /// when not given), after refusing `keys` the plugin does not declare; defaults fill
    /// what is not given, a missing required one is an error.
    fn collect(
        plugin: &'static Plugin,
        keys: &[&str],
        origin: &str,
        prefix: &str,
        mut given: impl FnMut(&ParamSpec) -> Result<Option<ParamValue>>,
    ) -> Result<Params> {
        let field = |k: &str| {
            Location::Field(if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            })
        };
        if let Some(key) = keys
            .iter()
            .find(|k| !plugin.params.iter().any(|p| p.name == **k))
        {
            return Err(Error::input(
                origin,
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
        let mut values = Vec::with_capacity(plugin.params.len());
        for p in plugin.params {
            let value = match given(p)? {
                Some(v) => Some(v),
                None if p.default == ParamDefault::Required => {
                    return Err(Error::input(
                        origin,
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
                None => default_value(&p.default),
            };
            values.push((p.name, value));
        }
        Ok(Params {
            plugin: plugin.name,
            origin: origin.to_string(),
            prefix: prefix.to_string(),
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

    /// A list of strings; empty when unset.
    pub fn str_list(&self, name: &str) -> Result<&[String]> {
        match self.get(name) {
            Some(ParamValue::StrList(v)) => Ok(v),
            None if self.declares(name) => Ok(&[]),
            _ => Err(self.undeclared(name, "list of strings")),
        }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::registry::plugin::Builder;
    use crate::Likelihood;

    fn never(_: &Params) -> Result<Box<dyn Likelihood>> {
        Err(Error::Registry("not built in this test".into()))
    }

    const SPECS: &[ParamSpec] = &[
        ParamSpec::new("x", ParamType::FloatList, ParamDefault::Required, "a list"),
        ParamSpec::new(
            "mode",
            ParamType::Choice(&["a", "b"]),
            ParamDefault::Str("a"),
            "m",
        ),
        ParamSpec::new("s", ParamType::Float, ParamDefault::Float(0.5), "a float"),
    ];
    const PLUGIN: Plugin = Plugin::new("test", "a test plugin", SPECS, Builder::Likelihood(never));

    fn kind(values: &[(&str, ParamValue)]) -> Option<InputKind> {
        let e = Params::from_values(&PLUGIN, values, "code", "case").unwrap_err();
        assert!(e.to_string().contains("case."), "{e}");
        e.input_kind()
    }

    #[test]
    fn typed_values_are_checked_as_a_file_s_are() {
        let list = ParamValue::FloatList(vec![1.0, 2.0]);
        let p = Params::from_values(&PLUGIN, &[("x", list.clone())], "code", "").unwrap();
        assert_eq!(p.list("x").unwrap(), &[1.0, 2.0]);
        assert_eq!(p.str("mode").unwrap(), "a");
        assert_eq!(p.f64("s").unwrap(), 0.5);
        // The same values through a spec resolve to the same parameters.
        let spec = PluginSpec::parse_word("test:x=1;2", "code").unwrap();
        assert_eq!(
            Params::resolve(&PLUGIN, &spec).unwrap().values(),
            p.values()
        );
        assert_eq!(kind(&[]), Some(InputKind::MissingField));
        let nan = ParamValue::FloatList(vec![f64::NAN]);
        assert_eq!(kind(&[("x", nan)]), Some(InputKind::NonFinite));
        let inf = ParamValue::Float(f64::INFINITY);
        assert_eq!(
            kind(&[("x", list.clone()), ("s", inf)]),
            Some(InputKind::NonFinite)
        );
        let c = ParamValue::Str("c".into());
        assert_eq!(
            kind(&[("x", list.clone()), ("mode", c)]),
            Some(InputKind::InvalidValue)
        );
        let big = ParamValue::FloatList(vec![1e300]);
        assert_eq!(kind(&[("x", big)]), Some(InputKind::InvalidValue));
        let text = ParamValue::Str("1".into());
        assert_eq!(
            kind(&[("x", list.clone()), ("s", text)]),
            Some(InputKind::WrongType)
        );
        let y = ParamValue::Bool(true);
        assert_eq!(
            kind(&[("x", list), ("y", y)]),
            Some(InputKind::UnknownParameter)
        );
    }

    #[test]
    fn a_list_of_strings_comes_from_an_array_or_a_word() {
        const DIRS: &[ParamSpec] = &[ParamSpec::new(
            "dirs",
            ParamType::StrList,
            ParamDefault::Unset,
            "folders",
        )];
        const P: Plugin = Plugin::new("dirs", "a test plugin", DIRS, Builder::Likelihood(never));
        let word = PluginSpec::parse_word("dirs:dirs=a; b/c", "--x").unwrap();
        let p = Params::resolve(&P, &word).unwrap();
        assert_eq!(p.str_list("dirs").unwrap(), ["a", "b/c"]);
        let table: toml::Table = toml::from_str("dirs = ['x', 'y']").unwrap();
        let spec = PluginSpec::from_toml(
            &toml::Value::Table({
                let mut t = table.clone();
                t.insert("name".into(), "dirs".into());
                t
            }),
            "f.toml",
            "body",
        )
        .unwrap();
        assert_eq!(
            Params::resolve(&P, &spec)
                .unwrap()
                .str_list("dirs")
                .unwrap(),
            ["x", "y"]
        );
        let unset = PluginSpec::parse_word("dirs", "--x").unwrap();
        assert!(Params::resolve(&P, &unset)
            .unwrap()
            .str_list("dirs")
            .unwrap()
            .is_empty());
        let bad: toml::Table = toml::from_str("name = 'dirs'\ndirs = [1]").unwrap();
        let spec = PluginSpec::from_toml(&toml::Value::Table(bad), "f.toml", "body").unwrap();
        let e = Params::resolve(&P, &spec).unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::WrongType), "{e}");
        assert!(e.to_string().contains("body.dirs"), "{e}");
    }
}
