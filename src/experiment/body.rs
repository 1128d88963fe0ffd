//! The body of an experiment: `point` (task space: the end effector as one sphere of
//! `radius`) or a registered body plugin.

use std::sync::Arc;

use crate::api::registry::{PluginSpec, Registry};
use crate::api::{Body, Error, InputKind, Location, PointBody, Result};

/// The radius of a `point` body (`point:radius=R`, default 0 m).
pub fn point_radius(spec: &PluginSpec) -> Result<f64> {
    let bad = |msg: String| {
        Error::input(
            spec.origin.clone(),
            Location::Field(spec.field("radius")),
            InputKind::InvalidValue,
            msg,
        )
    };
    for k in spec.table.keys() {
        if k != "radius" {
            return Err(Error::input(
                spec.origin.clone(),
                Location::Field(spec.field(k)),
                InputKind::UnknownParameter,
                format!("body `point` has no parameter `{k}`; accepted: radius (float)"),
            ));
        }
    }
    let r = match spec.table.get("radius") {
        None => 0.0,
        Some(toml::Value::Float(f)) => *f,
        Some(toml::Value::Integer(i)) => *i as f64,
        Some(toml::Value::String(s)) if spec.textual => s
            .parse()
            .map_err(|_| bad(format!("found `{s}`, expected a number of metres")))?,
        Some(v) => return Err(bad(format!("found `{v}`, expected a number of metres"))),
    };
    if r.is_finite() && r >= 0.0 {
        Ok(r)
    } else {
        Err(bad(format!("found {r}, expected ≥ 0")))
    }
}

/// Build the body for a prior over `dim` position coordinates.
pub fn build_body(spec: &PluginSpec, dim: usize, registry: &Registry) -> Result<Arc<dyn Body>> {
    if spec.name == "point" {
        Ok(Arc::new(PointBody::new(dim, point_radius(spec)?)))
    } else {
        Ok(Arc::from(registry.body(spec)?))
    }
}
