//! `clamp learn DEMO.csv... --scene ROOM.toml --learner NAME:params --weight NAME:params
//! --align none|dtw --velocity auto|given|spline|smooth [--smooth-window S] --steps N
//! [--duration first|mean|S] -o prior.json [--state learner.json]`,
//! or the same keys from `--config learn.toml` (flags override the file).
//!
//! Everything is read, checked, preprocessed, weighed and learned before anything is
//! written. With an incremental learner, `--state` also writes the learner's state, with a
//! `pipeline` section (preprocessing, weight, reference demo on the grid) so that
//! `clamp update` treats new demos exactly as these.
//!
//! The weight defaults to the paper's `obstacle-hinge` (its registry defaults, ε = 0.3 m,
//! σ = 0.01 m) when a scene is given, and to `uniform` without one (no obstacles known).
//! Before learning, one line on stderr says what is used, every parameter resolved:
//! `learn: learner batch:lambda=1e-6,...; weight obstacle-hinge:epsilon=0.3,sigma=0.01
//! (default with a scene); align none; velocity auto; steps 50`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clamp::api::io;
use clamp::api::registry::{spec_word, PluginKind, PluginSpec};
use clamp::api::{Demonstration, Error, InputKind, LearnReport, Location, Result, Scene};
use clamp::learner_state::{assimilate, state_text, Pipeline};
use clamp::prior::{Align, Duration, Preprocessing, VelocitySource};

/// Arguments of `clamp learn`.
#[derive(clap::Args)]
pub struct Args {
    /// Demonstration CSV files (the first is the reference of the time grid).
    demos: Vec<PathBuf>,
    /// The scene the demonstrations were recorded in (TOML); none: an empty room.
    #[arg(long)]
    scene: Option<PathBuf>,
    /// Learner, `NAME:key=value,...` (default `batch`).
    #[arg(long)]
    learner: Option<String>,
    /// Weighting function, `NAME:key=value,...`; default with a scene the paper's
    /// `obstacle-hinge` (ε = 0.3 m, σ = 0.01 m), without one `uniform`.
    #[arg(long)]
    weight: Option<String>,
    /// Time alignment: none (default) or dtw.
    #[arg(long)]
    align: Option<String>,
    /// Sakoe-Chiba band radius of dtw, in samples.
    #[arg(long)]
    band: Option<usize>,
    /// Velocities: auto (default; given columns, else spline), given or spline.
    #[arg(long)]
    velocity: Option<String>,
    /// Number of steps N of the common grid (default: the first demo's samples).
    #[arg(long)]
    steps: Option<usize>,
    /// Window (s) of `--velocity smooth` (default 0.25).
    #[arg(long, value_name = "SECONDS")]
    smooth_window: Option<f64>,
    /// Duration of the common grid: mean (default; of the demos' durations), first (the
    /// first demo's) or a number of seconds. Every demo is mapped onto it.
    #[arg(long)]
    duration: Option<String>,
    /// Read demos, scene, learner, weight, align, band, velocity, steps, output and state
    /// from a TOML file (paths relative to it); flags override it.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Output prior JSON.
    #[arg(long, short)]
    output: Option<PathBuf>,
    /// Also write the incremental learner's state here.
    #[arg(long)]
    state: Option<PathBuf>,
}

/// Read demos and attach nothing: the scene is given once for all.
pub fn read_demos(paths: &[PathBuf]) -> Result<Vec<Demonstration>> {
    if paths.is_empty() {
        return Err(Error::input(
            "clamp learn",
            Location::Whole,
            InputKind::TooFewRows,
            "no demonstration files given",
        ));
    }
    paths.iter().map(|p| io::read_demonstration(p)).collect()
}

/// The scene, or an empty room.
pub fn read_scene(path: Option<&Path>) -> Result<Scene> {
    match path {
        Some(p) => io::read_scene(p),
        None => io::parse_scene("", "empty scene"),
    }
}

/// The default learner.
pub const DEFAULT_LEARNER: &str = "batch";

/// The default weight: the paper's obstacle hinge where a scene says where the obstacles
/// are, `uniform` where none is known; with the words that say so on stderr.
pub fn default_weight(with_scene: bool) -> (&'static str, &'static str) {
    if with_scene {
        ("obstacle-hinge", "default with a scene")
    } else {
        ("uniform", "default without a scene")
    }
}

/// A plugin as used: `NAME:key=value,...` with every parameter resolved (defaults
/// included), and ` (why)` when it was not chosen explicitly.
pub fn used_plugin(kind: PluginKind, spec: &PluginSpec, why: Option<&str>) -> Result<String> {
    let word = spec_word(&clamp::registry()?.check(kind, spec)?);
    Ok(match why {
        Some(why) => format!("{word} ({why})"),
        None => word,
    })
}

/// The preprocessing as used: `align none; velocity auto; steps N`, `steps` the grid's
/// resolved number of steps and `why` where it came from when not given.
pub fn used_preprocessing(opts: &Preprocessing, steps: usize, why: Option<&str>) -> String {
    let align = match (opts.align, opts.band) {
        (Align::None, _) => "none".to_string(),
        (Align::Dtw, None) => "dtw (no band)".to_string(),
        (Align::Dtw, Some(b)) => format!("dtw (band {b})"),
    };
    let velocity = opts.velocity_word();
    let steps = match why {
        Some(why) => format!("{steps} ({why})"),
        None => steps.to_string(),
    };
    let duration = opts.duration.word();
    format!("align {align}; velocity {velocity}; steps {steps}; duration {duration}")
}

/// Print the short report.
pub fn print_report(report: &LearnReport, steps: usize, dim: usize, written: &[&Path]) {
    println!(
        "learned from {} demos with `{}`: {steps} steps, state dimension {dim}",
        report.demos, report.learner
    );
    let mut kinds: Vec<(&str, usize, f64, Option<usize>)> = vec![];
    for r in &report.regularisations {
        match kinds.iter_mut().find(|k| k.0 == r.what) {
            Some(k) => {
                k.1 += 1;
                k.2 = k.2.max(r.amount);
            }
            None => kinds.push((&r.what, 1, r.amount, r.step)),
        }
    }
    if kinds.is_empty() {
        println!("regularisations: none");
    }
    for (what, count, amount, first) in kinds {
        let at = match (count, first) {
            (1, None) => "at the initial state".to_string(),
            (1, Some(s)) => format!("at step {s}"),
            (c, _) => format!("at {c} places"),
        };
        println!("regularised: {what} {at}, largest amount {amount:.3e}");
    }
    for n in &report.notes {
        println!("note: {n}");
    }
    for p in written {
        println!("wrote {}", p.display());
    }
}

fn flag<T>(a: Option<T>, b: Option<T>) -> Option<T> {
    a.or(b)
}

/// Merge the flags with `--config`.
fn resolve(args: Args) -> Result<(Args, Option<toml::Value>, Option<toml::Value>)> {
    let Some(cfg) = args.config.clone() else {
        return Ok((args, None, None));
    };
    let origin = cfg.display().to_string();
    let table = io::parse_toml(&io::read_text(&cfg)?, &origin)?;
    let base = cfg.parent().map(Path::to_path_buf).unwrap_or_default();
    let known = [
        "demos",
        "scene",
        "learner",
        "weight",
        "align",
        "band",
        "velocity",
        "steps",
        "smooth_window",
        "duration",
        "output",
        "state",
    ];
    if let Some(k) = table.keys().find(|k| !known.contains(&k.as_str())) {
        return Err(Error::input(
            &origin,
            Location::Field(k.clone()),
            InputKind::UnknownField,
            format!("unknown key; accepted: {}", known.join(", ")),
        ));
    }
    let bad = |k: &str, want: &str| {
        Error::input(
            &origin,
            Location::Field(k.into()),
            InputKind::WrongType,
            format!("expected {want}"),
        )
    };
    let path = |k: &str| -> Result<Option<PathBuf>> {
        match table.get(k) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(base.join(s))),
            Some(_) => Err(bad(k, "a path (string)")),
        }
    };
    let text = |k: &str| -> Result<Option<String>> {
        match table.get(k) {
            None => Ok(None),
            Some(toml::Value::String(s)) => Ok(Some(s.clone())),
            Some(_) => Err(bad(k, "a string")),
        }
    };
    let count = |k: &str| -> Result<Option<usize>> {
        match table.get(k) {
            None => Ok(None),
            Some(toml::Value::Integer(i)) if *i >= 0 => Ok(Some(*i as usize)),
            Some(_) => Err(bad(k, "a non-negative integer")),
        }
    };
    let number = |k: &str| -> Result<Option<f64>> {
        match table.get(k) {
            None => Ok(None),
            Some(toml::Value::Float(f)) => Ok(Some(*f)),
            Some(toml::Value::Integer(i)) => Ok(Some(*i as f64)),
            Some(_) => Err(bad(k, "a number")),
        }
    };
    let duration = match table.get("duration") {
        None => None,
        Some(toml::Value::String(s)) => Some(s.clone()),
        Some(toml::Value::Float(f)) => Some(f.to_string()),
        Some(toml::Value::Integer(i)) => Some(i.to_string()),
        Some(_) => return Err(bad("duration", "first, mean or a number of seconds")),
    };
    let mut demos = args.demos.clone();
    if demos.is_empty() {
        if let Some(v) = table.get("demos") {
            let list = v
                .as_array()
                .ok_or_else(|| bad("demos", "a list of paths"))?;
            for (i, d) in list.iter().enumerate() {
                let s = d
                    .as_str()
                    .ok_or_else(|| bad(&format!("demos[{i}]"), "a path (string)"))?;
                demos.push(base.join(s));
            }
        }
    }
    let learner = if args.learner.is_none() {
        table.get("learner").cloned()
    } else {
        None
    };
    let weight = if args.weight.is_none() {
        table.get("weight").cloned()
    } else {
        None
    };
    let merged = Args {
        demos,
        scene: flag(args.scene, path("scene")?),
        learner: args.learner,
        weight: args.weight,
        align: flag(args.align, text("align")?),
        band: flag(args.band, count("band")?),
        velocity: flag(args.velocity, text("velocity")?),
        steps: flag(args.steps, count("steps")?),
        smooth_window: flag(args.smooth_window, number("smooth_window")?),
        duration: flag(args.duration, duration),
        config: args.config,
        output: flag(args.output, path("output")?),
        state: flag(args.state, path("state")?),
    };
    Ok((merged, learner, weight))
}

/// The files `clamp learn` reads (demos, scene, config) and writes (the prior, the
/// state), to be checked distinct before any work.
fn files(args: &Args, output: &Path) -> io::FilePlan {
    let mut plan = io::FilePlan::new();
    plan.inputs("demo", &args.demos);
    if let Some(s) = &args.scene {
        plan.input("--scene", s);
    }
    if let Some(c) = &args.config {
        plan.input("--config", c);
    }
    plan.output("-o", output);
    if let Some(s) = &args.state {
        plan.output("--state", s);
    }
    plan
}

/// Learn and write.
pub fn run(args: Args) -> Result<ExitCode> {
    let (args, cfg_learner, cfg_weight) = resolve(args)?;
    let cfg_origin = args
        .config
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_default();
    let spec = |word: &Option<String>, cfg: &Option<toml::Value>, flag: &str, default: &str| match (
        word, cfg,
    ) {
        (Some(w), _) => PluginSpec::parse_word(w, flag),
        (None, Some(v)) => PluginSpec::from_toml(v, &cfg_origin, flag.trim_start_matches('-')),
        (None, None) => PluginSpec::parse_word(default, flag),
    };
    let learner_spec = spec(&args.learner, &cfg_learner, "--learner", DEFAULT_LEARNER)?;
    let (weight_default, weight_why) = default_weight(args.scene.is_some());
    let weight_spec = spec(&args.weight, &cfg_weight, "--weight", weight_default)?;
    let defaulted = |word: &Option<String>, cfg: &Option<toml::Value>, why| {
        (word.is_none() && cfg.is_none()).then_some(why)
    };
    let opts = Preprocessing {
        align: args
            .align
            .as_deref()
            .map_or(Ok(Align::None), |s| Align::parse(s, "--align"))?,
        velocity: VelocitySource::parse_or_auto(args.velocity.as_deref(), "--velocity")?,
        steps: args.steps,
        band: args.band,
        smooth_window: args.smooth_window,
        duration: Duration::parse_or_default(args.duration.as_deref(), "--duration")?,
    };
    let Some(output) = args.output.clone() else {
        return Err(Error::input(
            "clamp learn",
            Location::Field("--output".into()),
            InputKind::MissingField,
            "expected -o PRIOR.json",
        ));
    };
    files(&args, &output).check()?;
    let registry = clamp::registry()?;
    let learner = registry.learner(&learner_spec)?;
    let weight = registry.weight(&weight_spec)?;
    let demos = read_demos(&args.demos)?;
    let scene = read_scene(args.scene.as_deref())?;
    let trajectories = clamp::prior::preprocess(&demos, &opts)?;
    eprintln!(
        "learn: learner {}; weight {}; {}",
        used_plugin(
            PluginKind::Learner,
            &learner_spec,
            defaulted(&args.learner, &cfg_learner, "default"),
        )?,
        used_plugin(
            PluginKind::Weight,
            &weight_spec,
            defaulted(&args.weight, &cfg_weight, weight_why),
        )?,
        used_preprocessing(
            &opts,
            trajectories[0].len() - 1,
            opts.steps.is_none().then_some("the first demo's samples"),
        ),
    );
    let weights =
        clamp::weights::weigh_preprocessed(weight.as_ref(), &demos, &trajectories, &scene)?;
    let (learned, state) = match &args.state {
        None => (
            learner
                .learn(&trajectories, &weights)
                .map_err(|e| clamp::prior::name_demo(e, &demos))?,
            None,
        ),
        Some(_) => {
            let Some(mut inc) = learner.incremental() else {
                return Err(Error::input(
                    "--state",
                    Location::Whole,
                    InputKind::InvalidValue,
                    format!("learner `{}` is not incremental and has no state; use --learner incremental", learner_spec.name),
                ));
            };
            assimilate(inc.as_mut(), &demos, &trajectories, &weights)?;
            let pipeline = Pipeline::new(opts, &weight_spec, &trajectories[0]);
            let state = state_text(learner.as_ref(), inc.as_ref(), &pipeline)?;
            (inc.prior()?, Some(state))
        }
    };
    let prior = &learned.prior;
    let mut written = vec![output.as_path()];
    let mut outputs = io::Transaction::new();
    outputs.stage(&output, io::format_prior(prior).as_bytes())?;
    if let (Some(path), Some(state)) = (&args.state, &state) {
        outputs.stage(path, state.as_bytes())?;
        written.push(path.as_path());
    }
    outputs.commit()?;
    let mut report = learned.report.clone();
    report.notes.push(clamp::prior::preprocess::note(
        &opts,
        &demos,
        &trajectories[0],
    ));
    print_report(&report, prior.steps(), prior.state_dim(), &written);
    Ok(ExitCode::SUCCESS)
}
