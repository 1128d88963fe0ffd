//! `clamp reproduce`: MAP reproduction of a learned prior in a scene, under start, goal
//! and other events, by a chosen solver; writes the trajectory CSV and a JSON report.
//! The body — the point (`--radius`), a body plugin (`--body`), a robot arm (`--robot`,
//! whose whole arm then reproduces the end-effector prior) — is one choice ([`body`]),
//! and every body reproduces through [`clamp::reproduction::Setup`] into the same report.

mod body;
mod events;

use events::Events;

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use clamp::api::registry::{spec_word, PluginKind, PluginSpec, Registry};
use clamp::api::{
    io, Error, GaussMarkovPrior, InputKind, Location, MapSolver, Result, Scene, Trajectory,
};
use clamp::body::ReproductionBody;
use clamp::reproduction::{
    parse_thresholds, report_json, Checks, ReportInfo, Reproduction, Request, Setup,
};
use clamp::solvers::problem::coarse::Coarsening;
use clamp::solvers::refine::RefineParams;

/// The `format` of the report JSON that `--report` writes.
pub(crate) use clamp::reproduction::REPORT_FORMAT;

/// The files `clamp reproduce` reads (prior, scene, events) and writes (trajectory,
/// report; with the arm `ee_out` too), to be checked distinct before any work.
pub fn files(args: &Args, ee_out: Option<&std::path::Path>) -> io::FilePlan {
    let mut plan = io::FilePlan::new();
    plan.input("--prior", &args.prior);
    if let Some(s) = &args.scene {
        plan.input("--scene", s);
    }
    if let Some(e) = &args.events_file {
        plan.input("--events", e);
    }
    plan.output("-o", &args.output);
    if let Some(e) = ee_out {
        plan.output("--ee-out", e);
    }
    if let Some(r) = &args.report {
        plan.output("--report", r);
    }
    plan
}

/// Read the prior of `--prior`: a prior whose rollout blows up (an unstable one, which a
/// learner of today refuses to write) is bad input naming the file, not a solve that
/// fails deep in the solver.
pub fn read_prior(path: &std::path::Path) -> Result<GaussMarkovPrior> {
    let prior = io::read_prior(path)?;
    clamp::prior::check_rollout(&prior).map_err(|e| {
        Error::input(
            path.display().to_string(),
            Location::Whole,
            InputKind::InvalidValue,
            e.to_string()
                .trim_start_matches("numerical failure: ")
                .to_string(),
        )
    })?;
    Ok(prior)
}

/// Write the trajectories and the report (when asked for) together, or none of them.
pub fn write_outputs(
    args: &Args,
    trajectories: &[(&std::path::Path, &Trajectory)],
    report: &str,
) -> Result<()> {
    let mut outputs = io::Transaction::new();
    for (path, t) in trajectories {
        io::check_readable(t)?;
        outputs.stage(path, io::format_trajectory(t).as_bytes())?;
    }
    if let Some(path) = &args.report {
        outputs.stage(path, format!("{report}\n").as_bytes())?;
    }
    outputs.commit()
}

/// Arguments of `clamp reproduce`.
#[derive(clap::Args)]
pub struct Args {
    /// The learned prior (JSON).
    #[arg(long)]
    prior: PathBuf,
    /// The reproduction scene (TOML); no scene: free space.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Start position `x,y,z` (one value per coordinate of the prior; with `--robot` the
    /// end effector's).
    #[arg(long, allow_hyphen_values = true)]
    start: Option<String>,
    /// Goal position `x,y,z` (with `--robot` the end effector's).
    #[arg(long, allow_hyphen_values = true)]
    goal: Option<String>,
    /// Another event as `NAME:key=value,...` (repeatable), e.g.
    /// `collision-hinge:epsilon=0.05,sigma=0.01` or `via-point:t=1.5,position=0.1;0.2;0.3`.
    #[arg(long = "event", allow_hyphen_values = true)]
    events: Vec<String>,
    /// A TOML file of events: `[[event]]` tables with `name = "..."` and parameters.
    #[arg(long = "events")]
    events_file: Option<PathBuf>,
    /// The MAP solver as `NAME:key=value,...`.
    #[arg(long, default_value = "gauss-newton")]
    solver: String,
    /// A registered robot body as `NAME:key=value,...`; default: the end effector as one
    /// sphere of radius `--radius` at the task-space position.
    #[arg(long)]
    body: Option<String>,
    /// Radius of the task-space end-effector sphere (m).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    radius: f64,
    /// Output trajectory CSV (positions and velocities; with `--robot`
    /// `t,q1..q7,dq1..dq7`).
    #[arg(long, short)]
    output: PathBuf,
    /// Output report JSON.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Solve this many times and report the median solve time (initial guess, coarse
    /// stage and solve).
    #[arg(long, default_value_t = 1)]
    repeat: usize,
    /// Solve on a coarser grid first: `auto` (grids of 200 steps and more, to about 100
    /// intervals), `off`, or a stride `S` (every `S`-th state). The coarse solution,
    /// interpolated by the prior, starts the fine solve; a stride of more than half the
    /// steps solves directly. Task space; with `--robot` the whole arm is solved
    /// directly.
    #[arg(long, default_value = "auto")]
    coarse: String,
    /// Leave the collision hinge out: without it the obstacles of `--scene` are only
    /// checked (certified), not avoided. By default a scene with obstacles and no
    /// clearance event gets `collision-hinge` with its defaults.
    #[arg(long)]
    no_collision: bool,
    /// The verdict's thresholds as `key=value,...`: `min_clearance` (m, default 0),
    /// `max_event_sigmas` (3), `velocity_scale` (1), `velocity_tolerance` (0.01 of the
    /// limit), `limit_tolerance` (1e-6), `max_speed`, `max_acceleration` (none).
    #[arg(long, allow_hyphen_values = true)]
    verdict: Option<String>,
    /// Most re-solves that add clearance checks where the continuous path comes closer
    /// than half the collision margin between checked points (0: off).
    #[arg(long, default_value_t = 3)]
    refine_passes: usize,
    #[command(flatten)]
    arm: body::ArmArgs,
}

/// Parse comma-separated finite numbers given to `flag`, written like `hint`.
fn parse_values(text: &str, flag: &str, hint: &str) -> Result<Vec<f64>> {
    text.split(',')
        .enumerate()
        .map(|(k, s)| {
            let v: f64 = s.trim().parse().map_err(|_| {
                Error::input(
                    flag,
                    Location::Field(format!("[{k}]")),
                    InputKind::NotANumber,
                    format!("found `{}`, expected a number (write {hint})", s.trim()),
                )
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(Error::input(
                    flag,
                    Location::Field(format!("[{k}]")),
                    InputKind::NonFinite,
                    format!("found `{}`, expected a finite number", s.trim()),
                ))
            }
        })
        .collect()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The most solves `--repeat` asks for: timing needs tens, not millions.
const MAX_REPEAT: usize = 10_000;

/// `--repeat` in 1 ..= [`MAX_REPEAT`], `--radius` finite, ≥ 0 and of a size whose square
/// does not overflow.
fn check_numbers(args: &Args) -> Result<()> {
    if !(1..=MAX_REPEAT).contains(&args.repeat) {
        return Err(Error::input(
            "--repeat",
            Location::Whole,
            InputKind::InvalidValue,
            format!("found {}, expected 1 to {MAX_REPEAT} solves", args.repeat),
        ));
    }
    if args.radius < 0.0 || clamp::api::linalg::out_of_range(args.radius).is_some() {
        return Err(Error::input(
            "--radius",
            Location::Whole,
            InputKind::InvalidValue,
            format!(
                "found {:e}, expected a finite radius ≥ 0 (m) of at most {:e}",
                args.radius,
                clamp::api::linalg::MAX_MAGNITUDE
            ),
        ));
    }
    Ok(())
}

/// Reproduce, write the outputs, and exit 1 unless the verdict is valid.
pub fn run(args: Args) -> Result<ExitCode> {
    let coarsening = Coarsening::parse(&args.coarse, "--coarse", Location::Whole)?;
    let spec = args.arm.spec(args.body.as_deref(), args.radius)?;
    let arm = clamp::body::is_robot(&spec.name);
    let ee_out = arm.then(|| args.arm.ee_out(&args.output));
    files(&args, ee_out.as_deref()).check()?;
    check_numbers(&args)?;
    let registry = Registry::global()?;
    let (start, goal) = args
        .arm
        .ends(args.start.as_deref(), args.goal.as_deref(), arm)?;
    let options = args.arm.options()?;
    let prior = read_prior(&args.prior)?;
    let body = ReproductionBody::resolve(&spec, prior.position_dim(), registry)?;
    let scene = Arc::new(match &args.scene {
        Some(p) => io::read_scene(p)?,
        None => Scene::empty(),
    });
    let mut events = Events::new(registry);
    if !arm {
        events.note_ends(start.as_ref(), goal.as_ref())?;
    }
    events.extend_from(&args)?;
    let added = events.collision_default(&scene, &args)?;
    let checks = checks(&args)?;
    let (solver, solver_word) = solver(registry, &args.solver)?;
    let what = match body.robot() {
        Some(r) => format!(
            " ({}, whole arm); qc {}; initial {}",
            r.robot,
            options.params.qc,
            serde_json::to_value(options.initial)
                .ok()
                .and_then(|v| v.as_str().map(str::to_string))
                .unwrap_or_default()
        ),
        None => format!(
            " (body {})",
            spec_word(&registry.check(PluginKind::Body, &spec)?)
        ),
    };
    eprintln!(
        "reproduce{what}: solver {solver_word}; events {}{}",
        events.words(),
        if added { ADDED } else { "" }
    );
    let qc = options.params.qc;
    let request = Request {
        start,
        goal,
        events: events.list,
        coarse: coarsening,
        arm: options,
    };
    let mut setup = Setup::new(&prior, scene, &body, request)?;
    let mut seconds = Vec::with_capacity(args.repeat);
    let mut done: Option<Reproduction> = None;
    for _ in 0..args.repeat {
        let r = setup.solve(solver.as_ref(), &checks)?;
        seconds.push(r.report.solve.seconds);
        done = Some(r);
    }
    let done = done.expect("repeat ≥ 1");
    let report = report_json(
        &done,
        &ReportInfo {
            body: &body,
            qc: arm.then_some(qc),
            trajectory: &args.output,
            end_effector: ee_out.as_deref(),
            seconds: seconds.clone(),
        },
    )?;
    let mut written = vec![(args.output.as_path(), &done.trajectory)];
    if let (Some(path), Some(ee)) = (&ee_out, &done.end_effector) {
        written.push((path.as_path(), ee));
    }
    write_outputs(&args, &written, &report)?;
    eprintln!("{}", solved_line(&done, &body, median(seconds), &written));
    eprintln!("verdict: {}", done.assessment.verdict.summary());
    Ok(if done.assessment.verdict.valid {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The line that says how the solve went and what was written.
fn solved_line(
    done: &Reproduction,
    body: &ReproductionBody,
    median_seconds: f64,
    written: &[(&std::path::Path, &clamp::api::Trajectory)],
) -> String {
    let r = &done.report.solve;
    let status = if r.converged {
        "converged"
    } else {
        "NOT converged"
    };
    let stage = done
        .report
        .coarse
        .as_ref()
        .map_or(String::new(), |c| match &c.report {
            Some(cr) => format!(
                " (after a coarse stage on {} states: {} iterations, {:.3} ms)",
                c.states,
                cr.iterations,
                1e3 * c.seconds
            ),
            None => format!(
                " (coarse stage skipped: {})",
                c.skipped.as_deref().unwrap_or("")
            ),
        });
    let refined = match done.refine.passes {
        0 => String::new(),
        p => format!(
            ", {} checks added in {p} re-solves",
            done.refine.checks.len()
        ),
    };
    let (who, every) = match body.robot() {
        Some(robot) => (format!(" ({}, whole arm)", robot.robot), " (every sphere)"),
        None => (String::new(), ""),
    };
    let files: Vec<String> = written
        .iter()
        .map(|(p, _)| p.display().to_string())
        .collect();
    format!(
        "{}{who}: {status} ({:?}) after {} iterations{stage}{refined}, cost {:.6}, {}{every}, median solve {:.3} ms; wrote {}",
        r.solver,
        r.termination,
        r.iterations,
        done.total_cost(),
        certified_line(&done.assessment),
        1e3 * median_seconds,
        files.join(" and ")
    )
}

/// The certified clearance in words.
pub(crate) fn certified_line(a: &clamp::api::certificate::Assessment) -> String {
    match &a.clearance {
        None => "no obstacles".into(),
        Some(c) => format!(
            "certified min clearance {:.4} m (≥ {:.4} m) at t = {:.3} s near {}",
            c.closest.clearance, c.lower_bound, c.closest.time, c.closest.obstacle_label
        ),
    }
}

/// What the stderr line says of a collision hinge added by default.
const ADDED: &str =
    " (collision-hinge added: the scene has obstacles; --no-collision leaves it out)";

/// The solver of `word` (given to `--solver`) and the word of its resolved parameters.
fn solver(registry: &Registry, word: &str) -> Result<(Box<dyn MapSolver>, String)> {
    let spec = PluginSpec::parse_word(word, "--solver")?;
    let used = spec_word(&registry.check(PluginKind::Solver, &spec)?);
    Ok((registry.solver(&spec)?, used))
}

/// The refinement and verdict settings of the command line.
pub(crate) fn checks(args: &Args) -> Result<Checks> {
    let thresholds = match &args.verdict {
        Some(word) => parse_thresholds(word, "--verdict")?,
        None => Default::default(),
    };
    Ok(Checks {
        refine: RefineParams {
            passes: args.refine_passes,
            ..Default::default()
        },
        thresholds,
        ..Checks::default()
    })
}
