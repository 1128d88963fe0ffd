//! `clamp reproduce --robot jaco2 ...`: whole-arm reproduction of a task-space prior
//! ([`clamp::arm`]). The start is a configuration (`--start-q q1,..,q7`) or an
//! end-effector position (`--start x,y,z`), the goal likewise (`--goal-q`, `--goal`).
//! Writes the joint-space trajectory `t,q1..q7,dq1..dq7` to `-o`, the end-effector path
//! `t,x,y,z,dx,dy,dz` to `--ee-out` (default `<stem>_ee.csv` beside `-o`) and the report
//! JSON, whose clearance is every body sphere's minimum per obstacle, certified along the
//! joint-space Hermite curve, with the joints against their limits and the verdict.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use clamp::api::registry::Registry;
use clamp::api::{io, Error, InputKind, Location, Result, Scene};
use clamp::arm::{check_velocity_scale, ArmProblem, ArmReproduction, ArmSetup, InitialGuess};
use clamp::jaco2::collision::FitOptions;
use clamp::jaco2::{home_configuration, load_arm, ArmSpec, Endpoint};
use clamp::reproduction::obstacle_clearances;
use clamp::solvers::problem::coarse::StagedReport;
use clamp::solvers::problem::ArmParams;
use nalgebra::Vector3;
use serde_json::json;

use super::{
    certified_line, checks, median, parse_values, report_json, solver, Args, Events, Outcome, ADDED,
};

/// The whole-arm options of `clamp reproduce`.
#[derive(clap::Args)]
pub struct ArmArgs {
    /// Reproduce with this robot's whole arm (`jaco2`, or the path of a URDF file): the
    /// prior acts on its end effector through forward kinematics, every body sphere
    /// avoids the obstacles.
    #[arg(long, conflicts_with_all = ["body", "radius"])]
    robot: Option<String>,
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
    /// Initial guess: `ik` of the prior's mean end-effector path, or the `straight` line
    /// in joint space from the start to the goal configuration.
    #[arg(long, requires = "robot", value_parser = ["ik", "straight"])]
    initial: Option<String>,
    /// Output CSV of the end-effector path `t,x,y,z,dx,dy,dz`; default `<stem>_ee.csv`
    /// beside `-o`.
    #[arg(long, requires = "robot")]
    ee_out: Option<PathBuf>,
    /// Hinge the joint velocities at their URDF limits in the solve too (positions are
    /// always hinged); the verdict checks both either way.
    #[arg(long, requires = "robot")]
    velocity_limits: bool,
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
    /// The robot, when whole-arm reproduction is asked for.
    pub fn robot(&self) -> Option<&str> {
        self.robot.as_deref()
    }
}

/// The endpoint given by a position flag (`--start`) or a configuration flag
/// (`--start-q`): exactly one is needed.
fn endpoint(
    position: Option<&str>,
    configuration: Option<&str>,
    names: [&str; 2],
) -> Result<(Endpoint, String)> {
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
            Ok((Endpoint::Position(Vector3::from_vec(p)), names[0].into()))
        }
        (None, Some(text)) => Ok((
            Endpoint::Configuration(parse_values(text, names[1], "q1,..,q7")?),
            names[1].into(),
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

/// `<stem>_ee.csv` beside `output`.
fn default_ee_path(output: &Path) -> PathBuf {
    let stem = output
        .file_stem()
        .map_or_else(|| "trajectory".into(), |s| s.to_string_lossy().into_owned());
    output.with_file_name(format!("{stem}_ee.csv"))
}

/// Whole-arm reproduction with the robot named by `--robot`.
pub fn run(args: Args, robot: &str) -> Result<ExitCode> {
    let registry = Registry::global()?;
    let arm = &args.arm;
    let spec = ArmSpec {
        robot: robot.to_string(),
        base: arm.base.clone(),
        tip: arm.tip.clone(),
        spheres: arm.spheres.clone(),
        fit: FitOptions {
            protrusion: arm.protrusion,
            package_dirs: arm.package_path.clone(),
        },
    };
    let body = load_arm(&spec, "--robot")?;
    let ee_out = arm
        .ee_out
        .clone()
        .unwrap_or_else(|| default_ee_path(&args.output));
    super::files(&args, Some(&ee_out)).check()?;
    let (start, start_origin) = endpoint(
        args.start.as_deref(),
        arm.start_q.as_deref(),
        ["--start", "--start-q"],
    )?;
    let (goal, goal_origin) = endpoint(
        args.goal.as_deref(),
        arm.goal_q.as_deref(),
        ["--goal", "--goal-q"],
    )?;
    let params = ArmParams {
        qc: arm.qc.unwrap_or(ArmParams::default().qc),
        velocity_limits: arm.velocity_limits,
        ..ArmParams::default()
    };
    params.validate().map_err(|e| e.with_origin("--qc"))?;
    check_velocity_scale(arm.velocity_scale, "--velocity-scale")?;
    let initial = InitialGuess::parse(arm.initial.as_deref().unwrap_or("ik"), "--initial")?;

    let prior = super::read_prior(&args.prior)?;
    let scene = Arc::new(match &args.scene {
        Some(p) => io::read_scene(p)?,
        None => Scene::empty(),
    });
    let mut events = Events::new(registry);
    events.extend_from(&args)?;
    let added = events.collision_default(&scene, &args)?;
    let checks = checks(&args)?;
    let (solver, solver_word) = solver(registry, &args.solver)?;
    eprintln!(
        "reproduce ({robot}, whole arm): solver {solver_word}; events {}; qc {}; initial {}{}",
        events.words(),
        params.qc,
        arm.initial.as_deref().unwrap_or("ik"),
        if added { ADDED } else { "" }
    );
    let events = events.list;
    let mut problem = ArmProblem::new(start, goal);
    problem.ik_seed = home_configuration(body.robot());
    problem.velocity_scale = arm.velocity_scale;
    problem.body = body;
    problem.start_origin = start_origin;
    problem.goal_origin = goal_origin;
    problem.events = events;
    problem.params = params.clone();
    problem.initial = initial;
    let mut setup = ArmSetup::new(&prior, scene.clone(), problem)?;

    let mut seconds = Vec::with_capacity(args.repeat);
    let mut out: Option<ArmReproduction> = None;
    for _ in 0..args.repeat {
        let s = setup.solve_checked(solver.as_ref(), &checks)?;
        seconds.push(s.report.seconds);
        out = Some(s);
    }
    let out = out.expect("repeat ≥ 1");
    let joints = &out.joints;
    let clearances = obstacle_clearances(&scene, setup.body(), joints.states(), joints.times())?;
    let a = &out.assessment;
    let total = out.total_cost();
    let mut extra = serde_json::Map::new();
    extra.insert("robot".into(), json!(robot));
    extra.insert("initial".into(), json!(initial));
    extra.insert("qc".into(), json!(params.qc));
    extra.insert(
        "outputs".into(),
        json!({
            "trajectory": args.output.display().to_string(),
            "end_effector": ee_out.display().to_string(),
        }),
    );
    let report = report_json(
        &Outcome {
            report: StagedReport {
                solve: out.report.clone(),
                coarse: None,
            },
            refine: &out.refine,
            assessment: a,
            cost_by_kind: &out.cost_by_kind,
            clearances: &clearances,
        },
        args.repeat,
        seconds.clone(),
        extra,
    )?;

    super::write_outputs(
        &args,
        &[(&args.output, &out.joints), (&ee_out, &out.end_effector)],
        &report,
    )?;
    let r = &out.report;
    let status = if r.converged {
        "converged"
    } else {
        "NOT converged"
    };
    eprintln!(
        "{} ({robot}, whole arm): {status} ({:?}) after {} iterations, cost {:.6}, {} (every sphere), median solve {:.3} ms; wrote {} and {}",
        r.solver,
        r.termination,
        r.iterations,
        total,
        certified_line(a),
        1e3 * median(seconds),
        args.output.display(),
        ee_out.display()
    );
    eprintln!("verdict: {}", a.verdict.summary());
    Ok(if a.verdict.valid {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}
