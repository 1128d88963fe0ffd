//! The body a reproduction moves, chosen once: a registered body plugin over the prior's
//! task-space coordinates (the `point` with its radius, or one of your own), or a robot
//! arm — the `jaco2` or any `urdf` chain — that reproduces the task-space prior with
//! every joint. [`ReproductionBody::resolve`] builds it from a [`PluginSpec`], whether the
//! spec came from `clamp reproduce`'s flags (`--robot`, `--body`, `--radius`) or from an
//! experiment's `body` table, so both reproduce the same body the same way.
//!
//! ```
//! use clamp::api::registry::PluginSpec;
//! use clamp::body::ReproductionBody;
//!
//! let registry = clamp::registry()?;
//! let spec = PluginSpec::parse_word("point:radius=0.02", "--body")?;
//! let body = ReproductionBody::resolve(&spec, 3, registry)?;
//! assert!(body.robot().is_none());
//! let spec = PluginSpec::parse_word("jaco2", "--body")?;
//! let arm = ReproductionBody::resolve(&spec, 3, registry)?;
//! assert_eq!(arm.robot().map(|r| r.dof()), Some(7));
//! # Ok::<(), clamp::api::Error>(())
//! ```

use std::path::Path;
use std::sync::Arc;

use serde_json::json;

use crate::api::registry::{PluginKind, PluginSpec, Registry};
use crate::api::{Body, BodyContext, Error, InputKind, Location, Result};
use crate::jaco2::{load_arm, load_robot, ArmBody, ArmSpec, Robot};

/// The body plugins that are robot arms (whole-arm reproduction in joint space).
pub const ROBOT_BODIES: &[&str] = &["jaco2", "urdf"];

/// Whether the body plugin `name` is a robot arm.
pub fn is_robot(name: &str) -> bool {
    ROBOT_BODIES.contains(&name)
}

/// A robot arm as a reproduction uses it.
#[derive(Debug, Clone)]
pub struct RobotBody {
    /// The chain and its collision spheres.
    pub arm: ArmBody,
    /// `jaco2`, or the URDF path it was read from.
    pub robot: String,
    /// Factor on the URDF's joint velocity limits (> 0), for solve and verdict.
    pub velocity_scale: f64,
}

impl RobotBody {
    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.arm.robot().dof()
    }
}

/// A body, resolved: task space or a whole arm.
#[derive(Clone)]
pub enum ReproductionBody {
    /// A body over the prior's own position coordinates (the point).
    Task(Arc<dyn Body>),
    /// A robot arm: the prior acts on its end effector through forward kinematics.
    Robot(Box<RobotBody>),
}

impl std::fmt::Debug for ReproductionBody {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReproductionBody::Task(b) => write!(f, "Task({} spheres)", b.sphere_count()),
            ReproductionBody::Robot(r) => write!(f, "Robot({})", r.robot),
        }
    }
}

/// A bad-input error of loading a body that names another file (the URDF, a mesh, a
/// spheres file), put under the body's field of the file `spec` came from; a spec of
/// the command line (no field) keeps the error as it is.
fn under_field(e: Error, spec: &PluginSpec, spheres: Option<&Path>) -> Error {
    match e {
        Error::Input(ie) if !spec.prefix.is_empty() && ie.origin != spec.origin => {
            let key = match spheres {
                Some(s) if Path::new(&ie.origin) == s => "spheres",
                _ if spec.name == "urdf" => "path",
                _ => "",
            };
            let field = if key.is_empty() {
                spec.prefix.clone()
            } else {
                format!("{}.{key}", spec.prefix)
            };
            Error::input(
                spec.origin.clone(),
                Location::Field(field),
                ie.kind,
                format!("{}{}: {}", ie.origin, ie.location, ie.message),
            )
        }
        other => other,
    }
}

/// A `urdf` body of a file (an experiment's) whose URDF does not exist is bad input
/// naming the field `path` (the command line's `--robot` says what it accepts instead).
fn check_path(spec: &PluginSpec, arm: &ArmSpec) -> Result<()> {
    if spec.name != "urdf" || spec.prefix.is_empty() || Path::new(&arm.robot).is_file() {
        return Ok(());
    }
    Err(Error::input(
        spec.origin.clone(),
        Location::Field(spec.field("path")),
        InputKind::Unreadable,
        format!("no URDF file at `{}`", arm.robot),
    ))
}

impl ReproductionBody {
    /// The body `spec` chooses, for a prior over `position_dim` coordinates: a robot
    /// body plugin ([`ROBOT_BODIES`]) loads its arm (the URDF, its chain, its spheres:
    /// a spheres file, the JACO2's hand-made set, or fitted to the collision geometry);
    /// any other is built by the registry. Errors of the files it reads name them, and,
    /// for a spec of a file, that file and the body's field (`body.path`, ...).
    pub fn resolve(
        spec: &PluginSpec,
        position_dim: usize,
        registry: &Registry,
    ) -> Result<ReproductionBody> {
        if !is_robot(&spec.name) {
            let body = registry.body(spec, &BodyContext { position_dim })?;
            return Ok(ReproductionBody::Task(Arc::from(body)));
        }
        let params = registry.check(PluginKind::Body, spec)?;
        let arm_spec = ArmSpec::from_params(&params)?;
        check_path(spec, &arm_spec)?;
        let arm = load_arm(&arm_spec, &spec.origin)
            .map_err(|e| under_field(e, spec, arm_spec.spheres.as_deref()))?;
        Ok(ReproductionBody::Robot(Box::new(RobotBody {
            arm,
            robot: arm_spec.robot,
            velocity_scale: params.f64("velocity_scale")?,
        })))
    }

    /// Only the kinematic chain of a robot body `spec` (for figures: no spheres fitted),
    /// `None` for any other body.
    pub fn chain(spec: &PluginSpec, registry: &Registry) -> Result<Option<Robot>> {
        if !is_robot(&spec.name) {
            return Ok(None);
        }
        let params = registry.check(PluginKind::Body, spec)?;
        let s = ArmSpec::from_params(&params)?;
        check_path(spec, &s)?;
        let robot = load_robot(&s.robot, s.base.as_deref(), s.tip.as_deref(), &spec.origin)
            .map_err(|e| under_field(e, spec, None))?;
        Ok(Some(robot))
    }

    /// The body as the solvers and the certificate see it.
    pub fn body(&self) -> Arc<dyn Body> {
        match self {
            ReproductionBody::Task(b) => b.clone(),
            ReproductionBody::Robot(r) => Arc::new(r.arm.clone()),
        }
    }

    /// The robot arm, when it is one.
    pub fn robot(&self) -> Option<&RobotBody> {
        match self {
            ReproductionBody::Task(_) => None,
            ReproductionBody::Robot(r) => Some(r),
        }
    }

    /// What reports say of the body: `{"kind": "task" | "robot", "robot", "joints",
    /// "spheres"}` (`robot` and `joints` null in task space).
    pub fn describe(&self) -> serde_json::Value {
        match self {
            ReproductionBody::Task(b) => json!({
                "kind": "task",
                "robot": null,
                "joints": null,
                "spheres": b.sphere_count(),
            }),
            ReproductionBody::Robot(r) => json!({
                "kind": "robot",
                "robot": r.robot,
                "joints": r.dof(),
                "spheres": r.arm.sphere_count(),
            }),
        }
    }
}

/// The parameters of a robot body that name files.
const PATH_KEYS: &[&str] = &["path", "spheres"];

/// `spec` with the files it names (a robot body's `path`, `spheres` and `package_path`)
/// joined to `base`, the folder of the file that gave them, and made absolute, so the
/// body loads from any working folder (and the resolved configuration reruns from
/// anywhere). Other specs, and values that are not strings, are left as they are.
pub fn with_paths_from(spec: &PluginSpec, base: &Path) -> PluginSpec {
    let mut out = spec.clone();
    if !is_robot(&spec.name) {
        return out;
    }
    let join = |s: &str| {
        let p = base.join(s);
        std::path::absolute(&p).unwrap_or(p).display().to_string()
    };
    for key in PATH_KEYS {
        if let Some(toml::Value::String(s)) = out.table.get_mut(*key) {
            *s = join(s);
        }
    }
    match out.table.get_mut("package_path") {
        Some(toml::Value::Array(list)) => {
            for v in list {
                if let toml::Value::String(s) = v {
                    *s = join(s);
                }
            }
        }
        // A word's list: folders separated by `;`.
        Some(toml::Value::String(s)) => {
            let joined: Vec<String> = s
                .split(';')
                .map(str::trim)
                .filter(|d| !d.is_empty())
                .map(join)
                .collect();
            *s = joined.join(";");
        }
        _ => {}
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_joined_to_the_file_s_folder() {
        let t: toml::Table =
            toml::from_str("name = 'urdf'\npath = 'r.urdf'\npackage_path = ['m', '/abs']").unwrap();
        let spec = PluginSpec::from_toml(&toml::Value::Table(t), "e.toml", "body").unwrap();
        let out = with_paths_from(&spec, Path::new("/data/exp"));
        assert_eq!(out.table["path"].as_str(), Some("/data/exp/r.urdf"));
        let dirs = out.table["package_path"].as_array().unwrap();
        assert_eq!(dirs[0].as_str(), Some("/data/exp/m"));
        assert_eq!(dirs[1].as_str(), Some("/abs"));
        let point = PluginSpec::parse_word("point:radius=0.1", "--body").unwrap();
        assert_eq!(with_paths_from(&point, Path::new("/x")), point);
    }
}
