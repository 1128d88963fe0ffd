//! Plugin choices of an experiment and how a variant overrides them.

use super::err;
use super::Choices;
use crate::api::io::{deny_unknown, table};
use crate::api::registry::{PluginKind, PluginSpec, Registry};
use crate::api::{InputKind, Location, Result};
use crate::reproduction::Checks;
use crate::solvers::problem::coarse::Coarsening;

pub(super) fn plugin(v: &toml::Value, origin: &str, field: &str) -> Result<PluginSpec> {
    PluginSpec::from_toml(v, origin, field)
}

pub(super) fn plugins(v: &toml::Value, origin: &str, field: &str) -> Result<Vec<PluginSpec>> {
    let arr = v.as_array().ok_or_else(|| {
        err(
            origin,
            field,
            InputKind::WrongType,
            "expected a list of plugins",
        )
    })?;
    arr.iter()
        .enumerate()
        .map(|(k, e)| plugin(e, origin, &format!("{field}[{k}]")))
        .collect()
}

/// Override `base` with `over`: a plugin given with a `name` (or as a word) replaces the
/// base one; a table without `name` changes only the parameters it gives.
fn override_plugin(
    base: &PluginSpec,
    over: &toml::Value,
    origin: &str,
    field: &str,
) -> Result<PluginSpec> {
    match over {
        toml::Value::Table(t) if !t.contains_key("name") => {
            let mut s = base.clone();
            for (k, v) in t {
                s.table.insert(k.clone(), v.clone());
            }
            s.textual = base.textual && t.values().all(|v| v.is_str());
            s.origin = origin.to_string();
            s.prefix = field.to_string();
            Ok(s)
        }
        other => plugin(other, origin, field),
    }
}

impl Choices {
    pub(super) fn defaults(origin: &str) -> Choices {
        let named = |n: &str, f: &str| {
            let mut s = PluginSpec::named(n, origin);
            s.prefix = f.to_string();
            s
        };
        Choices {
            preprocess: toml::Table::new(),
            learner: named("batch", "learner"),
            weight: named("obstacle-hinge", "weight"),
            solver: named("gauss-newton", "solver"),
            coarse: Coarsening::Auto,
            checks: Checks::default(),
            events: vec![named("collision-hinge", "events[0]")],
            body: named("point", "body"),
        }
    }

    /// Apply the keys of `t` (the top level or a variant) over these choices.
    pub(super) fn apply(&mut self, t: &toml::Table, origin: &str, prefix: &str) -> Result<()> {
        let f = |k: &str| {
            if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            }
        };
        if let Some(v) = t.get("preprocess") {
            let p = table(v, origin, &f("preprocess"))?;
            deny_unknown(
                p,
                &["align", "velocity", "steps", "band"],
                origin,
                &f("preprocess"),
            )?;
            for (k, v) in p {
                self.preprocess.insert(k.clone(), v.clone());
            }
        }
        if let Some(v) = t.get("learner") {
            self.learner = override_plugin(&self.learner, v, origin, &f("learner"))?;
        }
        if let Some(v) = t.get("weight") {
            self.weight = override_plugin(&self.weight, v, origin, &f("weight"))?;
        }
        if let Some(v) = t.get("solver") {
            self.solver = override_plugin(&self.solver, v, origin, &f("solver"))?;
        }
        if let Some(v) = t.get("coarse") {
            let text = match v {
                toml::Value::String(s) => s.clone(),
                toml::Value::Integer(i) => i.to_string(),
                other => {
                    return Err(err(
                        origin,
                        &f("coarse"),
                        InputKind::WrongType,
                        format!(
                            "found a {}, expected \"auto\", \"off\" or a stride (an integer ≥ 1)",
                            other.type_str()
                        ),
                    ))
                }
            };
            self.coarse = Coarsening::parse(&text, origin, Location::Field(f("coarse")))?;
        }
        if let Some(v) = t.get("verdict") {
            self.checks.thresholds = merged(&self.checks.thresholds, v, origin, &f("verdict"))?;
            self.checks.thresholds.validate(origin)?;
        }
        if let Some(v) = t.get("refine") {
            self.checks.refine = merged(&self.checks.refine, v, origin, &f("refine"))?;
            self.checks.refine.validate(origin)?;
        }
        if let Some(v) = t.get("events") {
            self.events = plugins(v, origin, &f("events"))?;
        }
        if let Some(v) = t.get("body") {
            self.body = override_plugin(&self.body, v, origin, &f("body"))?;
        }
        Ok(())
    }

    /// Check every plugin choice against the registry (names, parameters, types) and build
    /// each once, so range errors also surface before any work starts.
    pub fn check(&self, registry: &Registry) -> Result<()> {
        registry.learner(&self.learner)?;
        registry.weight(&self.weight)?;
        registry.solver(&self.solver)?;
        for e in &self.events {
            registry.likelihood(e)?;
        }
        registry.check(PluginKind::Body, &self.body)?;
        super::preprocessing(&self.preprocess, &self.learner.origin)?;
        Ok(())
    }
}

/// `base` with the keys of the table `v` (at `field` of `origin`) over it.
fn merged<T>(base: &T, v: &toml::Value, origin: &str, field: &str) -> Result<T>
where
    T: serde::Serialize + serde::de::DeserializeOwned,
{
    let over = table(v, origin, field)?;
    let mut t = toml::Table::try_from(base)
        .map_err(|e| err(origin, field, InputKind::InvalidValue, e.to_string()))?;
    for (k, v) in over {
        t.insert(k.clone(), v.clone());
    }
    toml::Value::Table(t)
        .try_into()
        .map_err(|e: toml::de::Error| {
            err(
                origin,
                field,
                InputKind::InvalidValue,
                e.message().trim().to_string(),
            )
        })
}
