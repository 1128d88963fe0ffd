//! The `[sweep]` table of an experiment file: parameter paths with lists of values,
//! expanded into the Cartesian product of variants, each named by its values.
//!
//! ```toml
//! [sweep]
//! weight.sigma = [0.005, 0.01, 0.02]            # a parameter of a plugin
//! solver = ["gauss-newton", "clarabel-sqp"]     # a whole choice
//! "learner.structure" = ["full", "per-axis"]    # quoted paths work too
//! ```
//!
//! A path is a key a `[[variant]]` may override (`solver`, `coarse`, `events`, ...),
//! or such a key and one parameter of it (`weight.sigma`, `preprocess.steps`,
//! `verdict.max_event_sigmas`); each value is applied as a variant would write it
//! (`weight.sigma = 0.01` as `weight = { sigma = 0.01 }`). The axes are taken in
//! alphabetical order of their paths, the last varying fastest.

use super::err;
use super::VARIANT_KEYS;
use crate::api::{InputKind, Result};

/// One axis of a sweep: a parameter path and the values it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// The path, e.g. `weight.sigma`.
    pub path: String,
    /// Its values, in the order given.
    pub values: Vec<toml::Value>,
}

/// Keys whose value is a table of parameters, so that a path may name one of them.
const TABLE_KEYS: &[&str] = &[
    "preprocess",
    "learner",
    "weight",
    "solver",
    "verdict",
    "refine",
    "body",
];

/// The axes of the `[sweep]` table `t` of `origin`, checked: known paths, each a
/// non-empty list.
pub(super) fn axes(t: &toml::Table, origin: &str) -> Result<Vec<Axis>> {
    let mut found = Vec::new();
    flatten(t, "", &mut found);
    let mut axes = Vec::new();
    for (path, v) in found {
        let field = format!("sweep.{path}");
        let parts: Vec<&str> = path.split('.').collect();
        let known = match parts.as_slice() {
            [key] => VARIANT_KEYS.contains(key),
            [key, param] => TABLE_KEYS.contains(key) && !param.is_empty() && *param != "name",
            _ => false,
        };
        if !known {
            return Err(err(
                origin,
                &field,
                InputKind::UnknownField,
                format!(
                    "unknown path `{path}`; expected a key a [[variant]] may override ({}) \
                     or one parameter of {} (e.g. weight.sigma)",
                    VARIANT_KEYS.join(", "),
                    TABLE_KEYS.join(", ")
                ),
            ));
        }
        let values = match v {
            toml::Value::Array(a) if !a.is_empty() => a.clone(),
            other => {
                return Err(err(
                    origin,
                    &field,
                    InputKind::WrongType,
                    format!("found `{other}`, expected a non-empty list of values"),
                ))
            }
        };
        axes.push(Axis { path, values });
    }
    axes.sort_by(|a, b| a.path.cmp(&b.path));
    if let Some(w) = axes.windows(2).find(|w| w[0].path == w[1].path) {
        return Err(err(
            origin,
            &format!("sweep.{}", w[0].path),
            InputKind::InvalidValue,
            "the path is given twice (dotted and quoted); expected it once",
        ));
    }
    Ok(axes)
}

/// Every value of `t` that is not a table, with its dotted path (`weight.sigma = [..]`
/// in TOML is a table `weight` holding `sigma`).
fn flatten(t: &toml::Table, prefix: &str, out: &mut Vec<(String, toml::Value)>) {
    for (k, v) in t {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match v {
            toml::Value::Table(inner) if !inner.is_empty() => flatten(inner, &path, out),
            other => out.push((path, other.clone())),
        }
    }
}

/// Every point of the sweep over `axes`: one value index per axis, the last axis
/// varying fastest. No axes: one point without values.
pub(super) fn points(axes: &[Axis]) -> Vec<Vec<usize>> {
    let sizes: Vec<usize> = axes.iter().map(|a| a.values.len()).collect();
    super::index_product(&sizes)
}

/// The overrides of one point as a variant table (`weight.sigma` → `weight = { sigma }`).
pub(super) fn overrides(axes: &[Axis], point: &[usize]) -> toml::Table {
    let mut t = toml::Table::new();
    for (a, &i) in axes.iter().zip(point) {
        let v = a.values[i].clone();
        match a.path.split_once('.') {
            None => {
                t.insert(a.path.clone(), v);
            }
            Some((key, param)) => {
                let inner = t
                    .entry(key.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                if let toml::Value::Table(inner) = inner {
                    inner.insert(param.to_string(), v);
                }
            }
        }
    }
    t
}

/// A value as it stands in a variant's name: a string as it is, a plugin table as its
/// name with its parameters (`gauss-newton:max_iterations=5`), anything else as TOML.
pub fn value_label(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => s.clone(),
        toml::Value::Array(a) => a.iter().map(value_label).collect::<Vec<_>>().join(";"),
        toml::Value::Table(t) => {
            let params: Vec<String> = t
                .iter()
                .filter(|(k, _)| k.as_str() != "name")
                .map(|(k, v)| format!("{k}={}", value_label(v)))
                .collect();
            match t.get("name").and_then(toml::Value::as_str) {
                Some(n) if params.is_empty() => n.to_string(),
                Some(n) => format!("{n}:{}", params.join(";")),
                None => params.join(";"),
            }
        }
        other => other.to_string(),
    }
}

/// The name of a point: `path=value` per axis, joined by `,`.
pub(super) fn point_name(axes: &[Axis], point: &[usize]) -> String {
    axes.iter()
        .zip(point)
        .map(|(a, &i)| format!("{}={}", a.path, value_label(&a.values[i])))
        .collect::<Vec<_>>()
        .join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parsed(text: &str) -> Result<Vec<Axis>> {
        let t: toml::Table = toml::from_str(text).unwrap();
        axes(&t, "exp.toml")
    }

    #[test]
    fn dotted_and_quoted_paths_make_one_product() {
        let a = parsed(
            "weight.sigma = [0.005, 0.01]\nsolver = [\"gauss-newton\", { name = \"clarabel-sqp\", max_iterations = 5 }]\n\"learner.structure\" = [\"full\", \"per-axis\"]",
        )
        .unwrap();
        let paths: Vec<&str> = a.iter().map(|a| a.path.as_str()).collect();
        assert_eq!(paths, ["learner.structure", "solver", "weight.sigma"]);
        let p = points(&a);
        assert_eq!(p.len(), 8);
        assert_eq!(p[1], [0, 0, 1]);
        assert_eq!(
            point_name(&a, &p[3]),
            "learner.structure=full,solver=clarabel-sqp:max_iterations=5,weight.sigma=0.01"
        );
        let o = overrides(&a, &p[3]);
        assert_eq!(o["weight"]["sigma"].as_float(), Some(0.01));
        assert_eq!(o["learner"]["structure"].as_str(), Some("full"));
        assert_eq!(points(&[]), vec![Vec::<usize>::new()]);
    }

    #[test]
    fn unknown_paths_and_empty_lists_are_refused() {
        let e = parsed("wieght.sigma = [1.0]").unwrap_err().to_string();
        assert!(
            e.contains("sweep.wieght.sigma") && e.contains("unknown path"),
            "{e}"
        );
        let e = parsed("weight.sigma.x = [1.0]").unwrap_err().to_string();
        assert!(e.contains("sweep.weight.sigma.x"), "{e}");
        let e = parsed("solver = []").unwrap_err().to_string();
        assert!(e.contains("non-empty list"), "{e}");
        let e = parsed("weight.sigma = 0.01").unwrap_err().to_string();
        assert!(e.contains("found `0.01`"), "{e}");
        let e = parsed("weight.sigma = [1.0]\n\"weight.sigma\" = [2.0]")
            .unwrap_err()
            .to_string();
        assert!(e.contains("given twice"), "{e}");
    }
}
