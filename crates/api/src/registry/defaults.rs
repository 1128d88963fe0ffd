//! [`default_mismatches`]: whether a plugin's declared parameter table and its typed
//! parameters struct say the same, for the plugin's tests. The table is what the
//! registry checks words against and `clamp plugins` lists; the struct (serde,
//! `Default`) is what code builds. Written twice, they are tested once.

use serde::Serialize;
use serde_json::Value;

use super::plugin::{ParamDefault, ParamSpec, ParamType};

/// How `specs` and `defaults` (serialised as a map: field names as declared, enums as
/// their choice strings) disagree, one line per problem (empty: they agree). Every
/// field must be declared and every declared name a field, with the declared default;
/// a choice's default must be one of its choices.
pub fn default_mismatches<T: Serialize>(specs: &[ParamSpec], defaults: &T) -> Vec<String> {
    let mut out = Vec::new();
    let Ok(Value::Object(fields)) = serde_json::to_value(defaults) else {
        return vec!["the defaults do not serialise as a map".into()];
    };
    for spec in specs {
        let Some(value) = fields.get(spec.name) else {
            out.push(format!("`{}` is declared but is no field", spec.name));
            continue;
        };
        if let ParamType::Choice(choices) = spec.ty {
            if let ParamDefault::Str(d) = spec.default {
                if !choices.contains(&d) {
                    out.push(format!("`{}`: default `{d}` is not a choice", spec.name));
                }
            }
        }
        let agrees = match (spec.default, value) {
            (ParamDefault::Float(d), Value::Number(n)) => n.as_f64() == Some(d),
            (ParamDefault::Int(d), Value::Number(n)) => {
                n.as_i64() == Some(d) || n.as_u64().is_some_and(|u| i64::try_from(u) == Ok(d))
            }
            (ParamDefault::Bool(d), Value::Bool(b)) => d == *b,
            (ParamDefault::Str(d), Value::String(s)) => d == s,
            (ParamDefault::FloatList(d), Value::Array(a)) => {
                a.len() == d.len() && a.iter().zip(d).all(|(v, x)| v.as_f64() == Some(*x))
            }
            (ParamDefault::Unset, Value::Null) => true,
            (ParamDefault::Required, _) => true,
            _ => false,
        };
        if !agrees {
            out.push(format!(
                "`{}`: declared default {}, the struct's {value}",
                spec.name,
                spec.default.describe()
            ));
        }
    }
    for name in fields.keys() {
        if !specs.iter().any(|s| s.name == name) {
            out.push(format!("field `{name}` is not declared"));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct P {
        a: f64,
        n: usize,
        mode: &'static str,
    }

    const SPECS: &[ParamSpec] = &[
        ParamSpec::new("a", ParamType::Float, ParamDefault::Float(0.5), "a"),
        ParamSpec::new("n", ParamType::Int, ParamDefault::Int(3), "n"),
        ParamSpec::new(
            "mode",
            ParamType::Choice(&["x", "y"]),
            ParamDefault::Str("x"),
            "mode",
        ),
    ];

    #[test]
    fn agreeing_tables_pass_and_each_disagreement_is_named() {
        let ok = P {
            a: 0.5,
            n: 3,
            mode: "x",
        };
        assert!(default_mismatches(SPECS, &ok).is_empty());
        let bad = P {
            a: 0.25,
            n: 3,
            mode: "z",
        };
        let m = default_mismatches(SPECS, &bad);
        assert_eq!(m.len(), 2, "{m:?}");
        assert!(m[0].contains("`a`") && m[1].contains("`mode`"), "{m:?}");
        let m = default_mismatches(&SPECS[..2], &ok);
        assert_eq!(m, vec!["field `mode` is not declared".to_string()]);
    }
}
