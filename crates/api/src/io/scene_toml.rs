//! Scene TOML: a list of `[[obstacle]]` tables with `shape`, its sizes, `position` and
//! optional `rpy` and `name`.
//!
//! ```toml
//! [[obstacle]]
//! name = "drawer"
//! shape = "box"
//! size = [0.09, 0.05, 0.25]        # full edge lengths, m
//! position = [0.28, -0.46, 0.075]
//! rpy = [0.0, 0.0, 0.3]            # roll, pitch, yaw (rad), optional
//!
//! [[obstacle]]
//! shape = "sphere"                 # also: cylinder (radius, length), capsule (radius, length)
//! radius = 0.05
//! position = [0.1, 0.2, 0.3]
//! ```

use std::path::Path;

use nalgebra::Vector3;

use super::atomic::{read_text, write_atomic};
use super::toml_text::{deny_unknown, float, floats, parse_toml};
use crate::error::{Error, InputKind, Location, Result};
use crate::scene::{Obstacle, Scene, Shape, SHAPE_NAMES};

fn size_keys(shape: &str) -> &'static [&'static str] {
    match shape {
        "sphere" => &["radius"],
        "box" => &["size"],
        _ => &["radius", "length"],
    }
}

fn obstacle(t: &toml::Table, origin: &str, field: &str) -> Result<Obstacle> {
    let at = |k: &str| format!("{field}.{k}");
    let shape_name = match t.get("shape") {
        Some(toml::Value::String(s)) => s.as_str(),
        Some(other) => {
            return Err(Error::input(
                origin,
                Location::Field(at("shape")),
                InputKind::WrongType,
                format!(
                    "found `{other}`, expected one of {}",
                    SHAPE_NAMES.join(", ")
                ),
            ))
        }
        None => {
            return Err(Error::input(
                origin,
                Location::Field(at("shape")),
                InputKind::MissingField,
                format!("expected `shape = ` one of {}", SHAPE_NAMES.join(", ")),
            ))
        }
    };
    if !SHAPE_NAMES.contains(&shape_name) {
        return Err(Error::input(
            origin,
            Location::Field(at("shape")),
            InputKind::UnknownShape,
            format!("`{shape_name}`, expected one of {}", SHAPE_NAMES.join(", ")),
        ));
    }
    let sizes = size_keys(shape_name);
    let mut accepted = vec!["shape", "name", "position", "rpy"];
    accepted.extend_from_slice(sizes);
    deny_unknown(t, &accepted, origin, field)?;
    let need = |k: &str| {
        t.get(k).ok_or_else(|| {
            Error::input(
                origin,
                Location::Field(at(k)),
                InputKind::MissingField,
                format!("a {shape_name} needs `{k}`"),
            )
        })
    };
    let num = |k: &str| need(k).and_then(|v| float(v, origin, &at(k)));
    let shape = match shape_name {
        "sphere" => Shape::Sphere {
            radius: num("radius")?,
        },
        "box" => Shape::Box {
            size: floats::<3>(need("size")?, origin, &at("size"))?,
        },
        "cylinder" => Shape::Cylinder {
            radius: num("radius")?,
            length: num("length")?,
        },
        _ => Shape::Capsule {
            radius: num("radius")?,
            length: num("length")?,
        },
    };
    shape.validate(origin, field)?;
    let position = Vector3::from(floats::<3>(need("position")?, origin, &at("position"))?);
    let rpy = match t.get("rpy") {
        Some(v) => Vector3::from(floats::<3>(v, origin, &at("rpy"))?),
        None => Vector3::zeros(),
    };
    let name = match t.get("name") {
        None => None,
        Some(toml::Value::String(s)) => Some(s.clone()),
        Some(other) => {
            return Err(Error::input(
                origin,
                Location::Field(at("name")),
                InputKind::WrongType,
                format!("found `{other}`, expected a string"),
            ))
        }
    };
    Obstacle::new(name, shape, position, rpy).map_err(|e| e.with_origin(origin))
}

/// Parse scene TOML text; `origin` names it in errors.
pub fn parse_scene(text: &str, origin: &str) -> Result<Scene> {
    let table = parse_toml(text, origin)?;
    deny_unknown(&table, &["obstacle"], origin, "")?;
    let mut scene = Scene::empty();
    match table.get("obstacle") {
        None => {}
        Some(toml::Value::Array(items)) => {
            for (k, item) in items.iter().enumerate() {
                let field = format!("obstacle[{}]", k + 1);
                let t = item.as_table().ok_or_else(|| {
                    Error::input(
                        origin,
                        Location::Field(field.clone()),
                        InputKind::WrongType,
                        "expected a table ([[obstacle]])",
                    )
                })?;
                scene.push(obstacle(t, origin, &field)?);
            }
        }
        Some(_) => {
            return Err(Error::input(
                origin,
                Location::Field("obstacle".into()),
                InputKind::WrongType,
                "expected a list of [[obstacle]] tables",
            ))
        }
    }
    Ok(scene)
}

/// Read a scene TOML file.
pub fn read_scene(path: &Path) -> Result<Scene> {
    let origin = path.display().to_string();
    parse_scene(&read_text(path)?, &origin)
}

fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// Format a scene as TOML text.
pub fn format_scene(scene: &Scene) -> String {
    let mut out = String::new();
    for o in scene.obstacles() {
        out.push_str("[[obstacle]]\n");
        if let Some(n) = o.name() {
            out.push_str(&format!("name = {}\n", toml::Value::String(n.to_string())));
        }
        out.push_str(&format!("shape = \"{}\"\n", o.shape().name()));
        match *o.shape() {
            Shape::Sphere { radius } => out.push_str(&format!("radius = {radius:?}\n")),
            Shape::Box { size } => out.push_str(&format!("size = {}\n", list(&size))),
            Shape::Cylinder { radius, length } | Shape::Capsule { radius, length } => {
                out.push_str(&format!("radius = {radius:?}\nlength = {length:?}\n"))
            }
        }
        out.push_str(&format!("position = {}\n", list(o.position().as_slice())));
        if o.rpy().iter().any(|v| *v != 0.0) {
            out.push_str(&format!("rpy = {}\n", list(o.rpy().as_slice())));
        }
        out.push('\n');
    }
    out
}

/// Write a scene TOML file, whole or not at all.
pub fn write_scene(path: &Path, scene: &Scene) -> Result<()> {
    write_atomic(path, format_scene(scene).as_bytes())
}
