//! The resolved configuration of an experiment, written beside its outputs as
//! `config.toml`: every variant with every choice spelled out, defaults included, so a run
//! can be repeated and compared without knowing the defaults of the day.

use std::path::Path;

use super::config::{preprocessing, Case, DataSource, Experiment};
use crate::api::registry::{ParamValue, PluginKind, PluginSpec, Registry};
use crate::api::{Error, Result};
use crate::solvers::problem::coarse::Coarsening;

fn value(v: &ParamValue) -> toml::Value {
    match v {
        ParamValue::Float(x) => toml::Value::Float(*x),
        ParamValue::Int(i) => toml::Value::Integer(*i),
        ParamValue::Bool(b) => toml::Value::Boolean(*b),
        ParamValue::Str(s) => toml::Value::String(s.clone()),
        ParamValue::FloatList(l) => list(l),
        ParamValue::StrList(l) => {
            toml::Value::Array(l.iter().map(|s| toml::Value::String(s.clone())).collect())
        }
    }
}

fn list(l: &[f64]) -> toml::Value {
    toml::Value::Array(l.iter().map(|x| toml::Value::Float(*x)).collect())
}

/// A plugin as a table: its name and every parameter with its value (defaults included).
fn plugin(kind: PluginKind, spec: &PluginSpec, registry: &Registry) -> Result<toml::Value> {
    let mut t = toml::Table::new();
    t.insert("name".into(), toml::Value::String(spec.name.clone()));
    for (k, v) in registry.check(kind, spec)?.values() {
        if let Some(v) = v {
            t.insert((*k).into(), value(v));
        }
    }
    Ok(toml::Value::Table(t))
}

/// `p` as an absolute path, so that the resolved configuration reruns from any folder.
fn absolute(p: &Path) -> String {
    std::path::absolute(p)
        .unwrap_or_else(|_| p.to_path_buf())
        .display()
        .to_string()
}

fn data(d: &DataSource) -> toml::Table {
    let mut t = toml::Table::new();
    let path = |p: &Path| toml::Value::String(absolute(p));
    match d {
        DataSource::Scenario { name, seed, demos } => {
            t.insert("scenario".into(), toml::Value::String(name.clone()));
            t.insert("seed".into(), toml::Value::Integer(*seed as i64));
            if let Some(k) = demos {
                t.insert("demos".into(), toml::Value::Integer(*k as i64));
            }
        }
        DataSource::Manifest(p) => {
            t.insert("manifest".into(), path(p));
        }
        DataSource::Files { files, scene } => {
            t.insert(
                "files".into(),
                toml::Value::Array(files.iter().map(|f| path(f)).collect()),
            );
            if let Some(s) = scene {
                t.insert("scene".into(), path(s));
            }
        }
    }
    t
}

fn case(c: &Case, base: &Path, registry: &Registry) -> Result<toml::Value> {
    let mut t = toml::Table::new();
    t.insert("name".into(), toml::Value::String(c.name.clone()));
    if let Some(s) = &c.scene {
        // A scene file is written as an absolute path; a scene of the data by its name.
        let file = base.join(s);
        let s = if file.is_file() {
            absolute(&file)
        } else {
            s.clone()
        };
        t.insert("scene".into(), toml::Value::String(s));
    }
    if let Some(s) = &c.start {
        t.insert("start".into(), list(s));
    }
    if let Some(g) = &c.goal {
        t.insert("goal".into(), list(g));
    }
    if !c.via.is_empty() {
        let via = c
            .via
            .iter()
            .map(|(time, p)| {
                let mut v = toml::Table::new();
                v.insert("t".into(), toml::Value::Float(*time));
                v.insert("position".into(), list(p));
                toml::Value::Table(v)
            })
            .collect();
        t.insert("via".into(), toml::Value::Array(via));
    }
    if !c.events.is_empty() {
        let events = c
            .events
            .iter()
            .map(|e| plugin(PluginKind::Likelihood, e, registry))
            .collect::<Result<Vec<_>>>()?;
        t.insert("events".into(), toml::Value::Array(events));
    }
    Ok(toml::Value::Table(t))
}

/// The resolved configuration of `exp` as TOML text.
pub fn resolved_toml(exp: &Experiment, registry: &Registry) -> Result<String> {
    let mut top = toml::Table::new();
    top.insert("name".into(), toml::Value::String(exp.name.clone()));
    top.insert("data".into(), toml::Value::Table(data(&exp.data)));
    let mut variants = Vec::new();
    for v in &exp.variants {
        let c = &v.choices;
        let mut t = toml::Table::new();
        t.insert("name".into(), toml::Value::String(v.name.clone()));
        let pre = preprocessing(&c.preprocess, &exp.origin)?;
        t.insert(
            "preprocess".into(),
            toml::Value::try_from(pre).expect("preprocessing options serialise"),
        );
        t.insert(
            "learner".into(),
            plugin(PluginKind::Learner, &c.learner, registry)?,
        );
        t.insert(
            "weight".into(),
            plugin(PluginKind::Weight, &c.weight, registry)?,
        );
        t.insert(
            "solver".into(),
            plugin(PluginKind::Solver, &c.solver, registry)?,
        );
        let coarse = match c.coarse {
            Coarsening::Stride(s) => toml::Value::Integer(s as i64),
            other => toml::Value::String(other.to_string()),
        };
        t.insert("coarse".into(), coarse);
        let table = |e: toml::ser::Error| Error::Numerical(format!("resolved config: {e}"));
        t.insert(
            "verdict".into(),
            toml::Value::try_from(c.checks.thresholds).map_err(table)?,
        );
        t.insert(
            "refine".into(),
            toml::Value::try_from(c.checks.refine).map_err(table)?,
        );
        let events = c
            .events
            .iter()
            .map(|e| plugin(PluginKind::Likelihood, e, registry))
            .collect::<Result<Vec<_>>>()?;
        t.insert("events".into(), toml::Value::Array(events));
        t.insert("body".into(), plugin(PluginKind::Body, &c.body, registry)?);
        variants.push(toml::Value::Table(t));
    }
    top.insert("variant".into(), toml::Value::Array(variants));
    let cases = exp
        .cases
        .iter()
        .map(|c| case(c, &exp.base, registry))
        .collect::<Result<Vec<_>>>()?;
    top.insert("case".into(), toml::Value::Array(cases));
    let mut outputs = toml::Table::new();
    outputs.insert("plots".into(), toml::Value::Boolean(exp.outputs.plots));
    top.insert("outputs".into(), toml::Value::Table(outputs));
    let body = toml::to_string(&top).expect("a TOML table serialises");
    Ok(format!(
        "# The resolved configuration of `{}`: every variant with every parameter, defaults\n# included. Read from {}.\n{body}",
        comment_text(&exp.name),
        comment_text(&exp.origin)
    ))
}

/// `text` as it may stand in a TOML comment: control characters (a `\r` or `\n` in an
/// experiment's name or path would end the comment, or break the file) escaped as in
/// Rust (`\r`); everything else as it is. Fuzz finding: a name with `\r` made a
/// `config.toml` that clamp refused to read back.
fn comment_text(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() && c != '\t' {
                c.escape_default().collect()
            } else {
                c.to_string()
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::comment_text;

    #[test]
    fn names_with_control_characters_stay_in_their_comment() {
        let name = "ys7>\r=>>'''>\n[data]\u{7f}\tx";
        let text = comment_text(name);
        assert_eq!(text, "ys7>\\r=>>'''>\\n[data]\\u{7f}\tx");
        let toml = format!("# The resolved configuration of `{text}`\nx = 1\n");
        let table: toml::Table = toml::from_str(&toml).unwrap();
        assert_eq!(table.len(), 1);
    }
}
