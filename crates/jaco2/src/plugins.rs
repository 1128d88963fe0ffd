//! The robot body plugins: `jaco2` (the embedded JACO2) and `urdf` (any serial chain of
//! a URDF file), both an [`ArmBody`] built by [`load_arm`] from an [`ArmSpec`] that
//! [`ArmSpec::from_params`] reads from the plugin's parameters, so a command-line flag
//! and an experiment's `body` table describe an arm the same way.

use std::path::PathBuf;

use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{Body, BodyContext, Result};

use crate::body::ArmBody;
use crate::collision::FitOptions;
use crate::{load_arm, ArmSpec};

/// The parameters of both robot bodies, `path` aside.
macro_rules! chain_params {
    () => {
        [
            ParamSpec::new(
                "base",
                ParamType::Str,
                ParamDefault::Unset,
                "the chain's base link (default: the URDF's root; the JACO2's `root`)",
            ),
            ParamSpec::new(
                "tip",
                ParamType::Str,
                ParamDefault::Unset,
                "the chain's tip link (default: the only leaf; the JACO2's end effector)",
            ),
            ParamSpec::new(
                "spheres",
                ParamType::Str,
                ParamDefault::Unset,
                "a spheres file (`clamp spheres` writes one) instead of the default set",
            ),
            ParamSpec::new(
                "velocity_scale",
                ParamType::Float,
                ParamDefault::Float(1.0),
                "factor (> 0) on the URDF's joint velocity limits, for solve and verdict",
            ),
        ]
    };
}

const JACO2_PARAMS: &[ParamSpec] = &chain_params!();

const URDF_PARAMS: &[ParamSpec] = &{
    let [base, tip, spheres, scale] = chain_params!();
    [
        ParamSpec::new(
            "path",
            ParamType::Str,
            ParamDefault::Required,
            "the URDF file",
        ),
        base,
        tip,
        spheres,
        ParamSpec::new(
            "protrusion",
            ParamType::Float,
            ParamDefault::Float(0.02),
            "how far a fitted sphere may reach beyond the geometry it covers (m, > 0)",
        ),
        ParamSpec::new(
            "package_path",
            ParamType::StrList,
            ParamDefault::Unset,
            "folders searched first for `package://` meshes",
        ),
        scale,
    ]
};

fn optional(params: &Params, name: &str) -> Option<String> {
    params
        .get(name)
        .and_then(|_| params.str(name).ok())
        .map(str::to_string)
}

impl ArmSpec {
    /// The arm the parameters of a `jaco2` or `urdf` body plugin describe (paths as
    /// given: a caller that reads them from a file joins them to its folder first).
    /// A `velocity_scale` that is not > 0 is refused naming its field.
    pub fn from_params(params: &Params) -> Result<ArmSpec> {
        params.positive("velocity_scale")?;
        let robot = match params.plugin() {
            "urdf" => params.str("path")?.to_string(),
            _ => "jaco2".to_string(),
        };
        let fit = if params.plugin() == "urdf" {
            FitOptions {
                protrusion: params.positive("protrusion")?,
                package_dirs: params
                    .str_list("package_path")?
                    .iter()
                    .map(PathBuf::from)
                    .collect(),
            }
        } else {
            FitOptions::default()
        };
        Ok(ArmSpec {
            robot,
            base: optional(params, "base"),
            tip: optional(params, "tip"),
            spheres: optional(params, "spheres").map(PathBuf::from),
            fit,
        })
    }
}

fn build(params: &Params, _: &BodyContext) -> Result<Box<dyn Body>> {
    let spec = ArmSpec::from_params(params)?;
    let body: ArmBody = load_arm(&spec, params.origin())?;
    Ok(Box::new(body))
}

inventory::submit! {
    Plugin::new(
        "jaco2",
        "Kinova JACO2 arm (j2s7s300): 35 collision spheres placed by forward kinematics of q1..q7",
        JACO2_PARAMS,
        Builder::Body(build),
    )
}

inventory::submit! {
    Plugin::new(
        "urdf",
        "any serial arm of a URDF file: spheres fitted to its collision geometry, placed by forward kinematics of its joints",
        URDF_PARAMS,
        Builder::Body(build),
    )
}
