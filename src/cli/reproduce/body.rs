//! The body flags of `clamp reproduce`, made into one body choice: `--robot jaco2|PATH`
//! with `--base`, `--tip`, `--spheres`, `--protrusion`, `--package-path` and
//! `--velocity-scale` become the `jaco2` or `urdf` body plugin's parameters, `--body`
//! names any body plugin, and neither is the point of `--radius` — the same spec an
//! experiment's `body` table gives, resolved by [`ReproductionBody::resolve`]. The
//! whole-arm options (`--start-q`, `--goal-q`, `--qc`, `--initial`, `--ee-out`,
//! `--velocity-limits`) go to the request.

use std::path::{Path, PathBuf};

use clamp::api::registry::PluginSpec;
use clamp::api::{Error, InputKind, Location, Result};
use clamp::arm::{check_velocity_scale, InitialGuess};
use clamp::reproduction::{ArmOptions, End};
use clamp::solvers::problem::ArmParams;

use super::parse_values;

/// The robot flags of `clamp reproduce` and its whole-arm options.
#[derive(clap::Args)]
pub struct ArmArgs {
    /// Reproduce with this robot's whole arm (`jaco2`, or the path of a URDF file): the
    /// prior acts on its end effector through forward kinematics, every body sphere
    /// avoids the obstacles.
    #[arg(long, conflicts_with_all = ["body", "radius"])]
    pub robot: Option<String>,
    /// The chain's base link; default the JACO2's `root`, a URDF's root link.
    #[arg(long, requires = "robot")]
    base: Option<String>,
    /// The chain's tip link; default the JACO2's end effector, a URDF's only leaf link.
    #[arg(long, requires = "robot")]
    tip: Option<String>,
    /// The arm's collision spheres from a spheres file (`clamp spheres` writes one);
    /// default the JACO2's hand-made set, or spheres fitted to the URDF's geometry.
    #[arg(long, requires = "robot")]
    spheres: Option<PathBuf>,
    /// How far a fitted sphere may reach beyond the geometry it covers (m).
    #[arg(long, default_value_t = 0.02, requires = "robot")]
    protrusion: f64,
    /// A folder searched first for a URDF's `package://` meshes (repeatable).
    #[arg(long = "package-path", requires = "robot")]
    package_path: Vec<PathBuf>,
    /// Start configuration `q1,..,q7` (rad), instead of an end-effector `--start`.
    #[arg(
        long,
        allow_hyphen_values = true,
        conflicts_with = "start",
        requires = "robot"
    )]
    start_q: Option<String>,
    /// Goal configuration `q1,..,q7` (rad), instead of an end-effector `--goal`.
    #[arg(
        long,
        allow_hyphen_values = true,
        conflicts_with = "goal",
        requires = "robot"
    )]
    goal_q: Option<String>,
    /// Power spectral density of the joint-space GP prior (rad²/s³, > 0): smaller keeps
    /// the joint accelerations smaller. Default 1.
    #[arg(long, allow_hyphen_values = true, requires = "robot")]
    qc: Option<f64>,
    /// Initial guess: the `straight` line in joint space from the start to the goal
    /// configuration (the default), or `ik` of the prior's mean end-effector path; an
    /// invalid solution is solved again from the other, then between other start and
    /// goal configurations (`--no-retry`: not).
    #[arg(long, requires = "robot", value_parser = ["ik", "straight"])]
    initial: Option<String>,
    /// Output CSV of the end-effector path `t,x,y,z,dx,dy,dz`; default `<stem>_ee.csv`
    /// beside `-o`.
    #[arg(long, requires = "robot")]
    ee_out: Option<PathBuf>,
    /// Hinge the joint velocities at their URDF limits in the solve (the default; positions
    /// are always hinged); the verdict checks both either way.
    #[arg(long, requires = "robot", conflicts_with = "no_velocity_limits")]
    velocity_limits: bool,
    /// Leave the joint velocities to the verdict: no velocity hinge in the solve.
    #[arg(long, requires = "robot")]
    no_velocity_limits: bool,
    /// Keep the first solution even when it is invalid (no second solve from the other
    /// initial guess).
    #[arg(long, requires = "robot")]
    no_retry: bool,
    /// Multiply the URDF's joint velocity limits by this factor (> 0) for the solve and
    /// the verdict: `0.5` asks for half the rated speeds.
    #[arg(
        long,
        default_value_t = 1.0,
        requires = "robot",
        allow_hyphen_values = true
    )]
    velocity_scale: f64,
}

impl ArmArgs {
    /// The body the flags choose, as a body plugin spec: `--robot` (its chain and sphere
    /// flags as parameters), else `--body`, else the point of radius `radius`.
    pub fn spec(&self, body: Option<&str>, radius: f64) -> Result<PluginSpec> {
        let Some(robot) = &self.robot else {
            return match body {
                Some(word) => PluginSpec::parse_word(word, "--body"),
                None => {
                    let mut spec = PluginSpec::named("point", "--radius");
                    spec.textual = false;
                    spec.table
                        .insert("radius".into(), toml::Value::Float(radius));
                    Ok(spec)
                }
            };
        };
        check_velocity_scale(self.velocity_scale, "--velocity-scale")?;
        let urdf = robot != "jaco2";
        let mut spec = PluginSpec::named(if urdf { "urdf" } else { "jaco2" }, "--robot");
        spec.textual = false;
        let mut put = |k: &str, v: toml::Value| {
            spec.table.insert(k.into(), v);
        };
        let text = |s: &str| toml::Value::String(s.to_string());
        let path = |p: &Path| toml::Value::String(p.display().to_string());
        if urdf {
            put("path", text(robot));
            put("protrusion", toml::Value::Float(self.protrusion));
            let dirs = self.package_path.iter().map(|p| path(p)).collect();
            put("package_path", toml::Value::Array(dirs));
        }
        if let Some(b) = &self.base {
            put("base", text(b));
        }
        if let Some(t) = &self.tip {
            put("tip", text(t));
        }
        if let Some(s) = &self.spheres {
            put("spheres", path(s));
        }
        put("velocity_scale", toml::Value::Float(self.velocity_scale));
        Ok(spec)
    }

    /// The start and goal: for an arm `--start` (end effector) or `--start-q` (joints),
    /// exactly one, and the same for the goal; in task space `--start` and `--goal`,
    /// each optional.
    pub fn ends(
        &self,
        start: Option<&str>,
        goal: Option<&str>,
        arm: bool,
    ) -> Result<(Option<End>, Option<End>)> {
        if !arm {
            let point = |text: Option<&str>, flag: &str| {
                text.map(|t| parse_values(t, flag, "x,y,z").map(|v| End::position(v, flag, "")))
                    .transpose()
            };
            return Ok((point(start, "--start")?, point(goal, "--goal")?));
        }
        let s = endpoint(start, self.start_q.as_deref(), ["--start", "--start-q"])?;
        let g = endpoint(goal, self.goal_q.as_deref(), ["--goal", "--goal-q"])?;
        Ok((Some(s), Some(g)))
    }

    /// The whole-arm settings: `--qc` (checked), `--no-velocity-limits`, `--initial`,
    /// `--no-retry`.
    pub fn options(&self) -> Result<ArmOptions> {
        let params = ArmParams {
            qc: self.qc.unwrap_or(ArmParams::default().qc),
            velocity_limits: !self.no_velocity_limits,
            ..ArmParams::default()
        };
        params.validate().map_err(|e| e.with_origin("--qc"))?;
        let initial = match &self.initial {
            Some(word) => InitialGuess::parse(word, "--initial")?,
            None => InitialGuess::default(),
        };
        Ok(ArmOptions {
            params,
            initial,
            retry: !self.no_retry,
            ik_seed: None,
        })
    }

    /// The end-effector output: `--ee-out`, default `<stem>_ee.csv` beside `output`.
    pub fn ee_out(&self, output: &Path) -> PathBuf {
        self.ee_out.clone().unwrap_or_else(|| {
            let stem = output
                .file_stem()
                .map_or_else(|| "trajectory".into(), |s| s.to_string_lossy().into_owned());
            output.with_file_name(format!("{stem}_ee.csv"))
        })
    }
}

/// The endpoint given by a position flag (`--start`) or a configuration flag
/// (`--start-q`): exactly one is needed.
fn endpoint(position: Option<&str>, configuration: Option<&str>, names: [&str; 2]) -> Result<End> {
    match (position, configuration) {
        (Some(text), None) => {
            let p = parse_values(text, names[0], "x,y,z")?;
            if p.len() != 3 {
                return Err(Error::input(
                    names[0],
                    Location::Whole,
                    InputKind::DimensionMismatch,
                    format!(
                        "{} values, expected an end-effector position x,y,z",
                        p.len()
                    ),
                ));
            }
            Ok(End::position(p, names[0], ""))
        }
        (None, Some(text)) => Ok(End::configuration(
            parse_values(text, names[1], "q1,..,qn")?,
            names[1],
            "",
        )),
        _ => Err(Error::input(
            names[0],
            Location::Whole,
            InputKind::MissingField,
            format!(
                "whole-arm reproduction needs `{}` (end-effector x,y,z) or `{}` (joint angles)",
                names[0], names[1]
            ),
        )),
    }
}
