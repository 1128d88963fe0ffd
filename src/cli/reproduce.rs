//! `clamp reproduce`: MAP reproduction of a learned prior in a scene, under start, goal
//! and other events, by a chosen solver; writes the trajectory CSV and a JSON report.
//! With `--robot`, the whole arm reproduces the end-effector prior ([`arm`]).

mod arm;
mod events;

use events::Events;

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;

use clamp::api::registry::{spec_word, PluginKind, PluginSpec, Registry};
use clamp::api::{
    io, Body, BodyContext, Error, GaussMarkovPrior, InputKind, Location, MapSolver, PointBody,
    Result, Scene, Trajectory,
};
use clamp::reproduction::{obstacle_clearances, parse_thresholds, solve_task, Checks, Reproduced};
use clamp::solvers::events::Target;
use clamp::solvers::problem::assemble;
use clamp::solvers::problem::coarse::{Coarsening, StagedReport};
use clamp::solvers::refine::RefineParams;
use serde_json::json;

/// Format and version of the report file.
/// The `format` of the report JSON that `--report` writes.
pub(crate) const REPORT_FORMAT: &str = "clamp-reproduce-report";
const REPORT_VERSION: u32 = 1;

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
    arm: arm::ArmArgs,
}

/// Parse `x,y,z` given to `flag`.
fn parse_point(text: &str, flag: &str) -> Result<Vec<f64>> {
    parse_values(text, flag, "x,y,z")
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
    // Checked first, so a bad value is refused with `--robot` too (which solves directly).
    let coarsening = Coarsening::parse(&args.coarse, "--coarse", Location::Whole)?;
    files(&args, None).check()?;
    check_numbers(&args)?;
    if let Some(robot) = args.arm.robot() {
        let robot = robot.to_string();
        return arm::run(args, &robot);
    }
    let registry = Registry::global()?;
    let prior = read_prior(&args.prior)?;
    let scene = match &args.scene {
        Some(p) => io::read_scene(p)?,
        None => Scene::empty(),
    };
    let body: Arc<dyn Body> = match &args.body {
        Some(word) => {
            let spec = PluginSpec::parse_word(word, "--body")?;
            let ctx = BodyContext {
                position_dim: prior.position_dim(),
            };
            Arc::from(registry.body(&spec, &ctx)?)
        }
        None => Arc::new(PointBody::new(prior.position_dim(), args.radius)),
    };
    let mut events = Events::new(registry);
    if let Some(s) = &args.start {
        events.start(&Target::State(parse_point(s, "--start")?), "--start")?;
    }
    if let Some(g) = &args.goal {
        events.goal(&Target::State(parse_point(g, "--goal")?), "--goal")?;
    }
    events.extend_from(&args)?;
    let added = events.collision_default(&scene, &args)?;
    let checks = checks(&args)?;
    let (solver, solver_word) = solver(registry, &args.solver)?;
    eprintln!(
        "reproduce: solver {solver_word}; events {}{}",
        events.words(),
        if added { ADDED } else { "" }
    );
    let events = events.list;
    let scene = Arc::new(scene);

    let mut seconds = Vec::with_capacity(args.repeat);
    let mut done: Option<Reproduced> = None;
    for _ in 0..args.repeat {
        let graph = assemble(&prior, scene.clone(), body.clone(), &events)?;
        let s = solve_task(
            graph,
            &prior,
            scene.clone(),
            body.clone(),
            &events,
            solver.as_ref(),
            coarsening,
            &checks,
        )?;
        seconds.push(s.solution.report.seconds);
        done = Some(s);
    }
    let done = done.expect("repeat ≥ 1");
    let traj = Trajectory::new(
        prior.names().to_vec(),
        prior.times().to_vec(),
        done.solution.states.clone(),
    )
    .map_err(|e| Error::Numerical(format!("the solution is not a valid trajectory: {e}")))?;

    let total: f64 = done.cost_by_kind.iter().map(|(_, c)| c).sum();
    let clearances =
        obstacle_clearances(&scene, body.as_ref(), &done.solution.states, prior.times())?;
    let a = &done.assessment;
    let report = report_json(
        &Outcome {
            report: done.report(),
            refine: &done.refine,
            assessment: a,
            cost_by_kind: &done.cost_by_kind,
            clearances: &clearances,
        },
        args.repeat,
        seconds.clone(),
        serde_json::Map::new(),
    )?;

    write_outputs(&args, &[(&args.output, &traj)], &report)?;
    let r = &done.solution.report;
    let status = if r.converged {
        "converged"
    } else {
        "NOT converged"
    };
    let stage = done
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
    eprintln!(
        "{}: {status} ({:?}) after {} iterations{stage}{refined}, cost {:.6}, {}, median solve {:.3} ms; wrote {}",
        r.solver,
        r.termination,
        r.iterations,
        total,
        certified_line(a),
        1e3 * median(seconds),
        args.output.display()
    );
    eprintln!("verdict: {}", a.verdict.summary());
    Ok(if a.verdict.valid {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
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

/// What a reproduction's report is made of.
pub(crate) struct Outcome<'a> {
    /// The solve report with its coarse stage.
    pub report: StagedReport,
    /// The refinement's report.
    pub refine: &'a clamp::solvers::refine::RefineReport,
    /// Certificate and verdict.
    pub assessment: &'a clamp::api::certificate::Assessment,
    /// The cost by factor kind.
    pub cost_by_kind: &'a [(String, f64)],
    /// The certified clearance to each obstacle.
    pub clearances: &'a [clamp::reproduction::ObstacleClearance],
}

/// The report JSON of a reproduction: `extra` fields (the arm's) first, then the
/// verdict, the solve, the refinement, the timing, the cost, the certificate, the
/// motion, the events and the thresholds.
pub(crate) fn report_json(
    o: &Outcome<'_>,
    repeat: usize,
    seconds: Vec<f64>,
    extra: serde_json::Map<String, serde_json::Value>,
) -> Result<String> {
    let a = o.assessment;
    let total: f64 = o.cost_by_kind.iter().map(|(_, c)| c).sum();
    let mut report = serde_json::Map::new();
    report.insert("format".into(), json!(REPORT_FORMAT));
    report.insert("version".into(), json!(REPORT_VERSION));
    report.extend(extra);
    let rest = json!({
        "valid": a.verdict.valid,
        "converged": o.report.solve.converged,
        "verdict": a.verdict,
        "solve": o.report,
        "refine": o.refine,
        "repeat": repeat,
        "median_seconds": median(seconds.clone()),
        "seconds": seconds,
        "cost": {
            "total": total,
            "by_kind": o
                .cost_by_kind
                .iter()
                .map(|(k, c)| (k.clone(), json!(c)))
                .collect::<serde_json::Map<_, _>>(),
        },
        "clearance": {
            "min": a.clearance.as_ref().map(|c| c.closest.clearance),
            "lower_bound": a.clearance.as_ref().map(|c| c.lower_bound),
            "certificate": a.clearance,
            "obstacles": o.clearances,
        },
        "motion": a.motion,
        "events": a.events,
        "thresholds": a.thresholds,
    });
    if let serde_json::Value::Object(m) = rest {
        report.extend(m);
    }
    serde_json::to_string_pretty(&report).map_err(|e| Error::Numerical(format!("report: {e}")))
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
