//! `clamp heldout [--demos K] [--seed S] [--skill NAME]... [--method LABEL=LEARNER@WEIGHT]...
//! [--out ROWS.csv]`: the leave-one-out benchmark of [`clamp::heldout`] on the synthetic
//! skills; prints the median RMSE and DTW distance of every method, per skill and over all.

use std::path::PathBuf;
use std::process::ExitCode;

use clamp::api::{io, Error, InputKind, Location, Result};
use clamp::heldout::skills::{skill, SKILLS};
use clamp::heldout::{leave_one_out, medians, Method, Row};
use clamp::prior::{Duration, Preprocessing, VelocitySource};

/// The methods compared when no `--method` is given.
const DEFAULT_METHODS: &[(&str, &str, &str)] = &[
    ("constant velocity, weighted", "batch", "obstacle-hinge"),
    ("constant velocity, unweighted", "batch", "uniform"),
    (
        "constant velocity full, weighted",
        "batch:structure=full",
        "obstacle-hinge",
    ),
    (
        "constant velocity incremental, weighted",
        "incremental",
        "obstacle-hinge",
    ),
    ("paper, weighted", "batch:prior=paper", "obstacle-hinge"),
    ("paper, unweighted", "batch:prior=paper", "uniform"),
    (
        "paper full, weighted",
        "batch:prior=paper,structure=full",
        "obstacle-hinge",
    ),
];

/// Arguments of `clamp heldout`.
#[derive(clap::Args)]
pub struct Args {
    /// Demonstrations per skill (each is held out once).
    #[arg(long, default_value_t = 8)]
    demos: usize,
    /// Random seed of the skills' demonstrations.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// A skill to run (repeatable; default: reach, stroke, place).
    #[arg(long = "skill", value_name = "NAME")]
    skills: Vec<String>,
    /// A method `LABEL=LEARNER@WEIGHT`, e.g. `full=batch:structure=full@obstacle-hinge`
    /// (repeatable; default: the built-in comparison). The baselines always run.
    #[arg(long = "method", value_name = "LABEL=LEARNER@WEIGHT")]
    methods: Vec<String>,
    /// Write every score (`skill,method,held_out,rmse,dtw`) to this CSV.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Velocities of the demos: auto (default), spline or smooth.
    #[arg(long)]
    velocity: Option<String>,
    /// Window (s) of `--velocity smooth`.
    #[arg(long, value_name = "SECONDS")]
    smooth_window: Option<f64>,
    /// Duration of the common grid: mean (default), first or seconds.
    #[arg(long)]
    duration: Option<String>,
}

fn parse_method(text: &str) -> Result<Method> {
    let bad = |why: &str| {
        Error::input(
            "--method",
            Location::Whole,
            InputKind::InvalidValue,
            format!("found {text:?}, expected LABEL=LEARNER@WEIGHT ({why})"),
        )
    };
    let (label, rest) = text.split_once('=').ok_or_else(|| bad("no '='"))?;
    let (learner, weight) = rest.rsplit_once('@').ok_or_else(|| bad("no '@'"))?;
    if label.is_empty() {
        return Err(bad("empty label"));
    }
    Method::learned(label, learner, weight)
}

/// The methods asked for (or the default ones), then the two baselines.
fn methods(args: &Args) -> Result<Vec<Method>> {
    let mut out = if args.methods.is_empty() {
        DEFAULT_METHODS
            .iter()
            .map(|(l, learner, weight)| Method::learned(l, learner, weight))
            .collect::<Result<Vec<_>>>()?
    } else {
        args.methods
            .iter()
            .map(|m| parse_method(m))
            .collect::<Result<Vec<_>>>()?
    };
    out.push(Method::StraightLine);
    out.push(Method::BlendedMean);
    Ok(out)
}

fn rows_csv(rows: &[Row]) -> String {
    let mut out = String::from("skill,method,held_out,rmse,dtw\n");
    for r in rows {
        out.push_str(&format!(
            "{},\"{}\",\"{}\",{:.6e},{:.6e}\n",
            r.skill, r.method, r.held_out, r.score.rmse, r.score.dtw
        ));
    }
    out
}

/// The table of medians in millimetres: one row per method, RMSE and DTW per skill and
/// over all.
fn table(rows: &[Row], methods: &[Method], skills: &[String]) -> String {
    let mut out = String::from("| method |");
    for s in skills {
        out.push_str(&format!(" {s} RMSE | {s} DTW |"));
    }
    out.push_str(" all RMSE | all DTW |\n|---|");
    out.push_str(&"---:|".repeat(2 * skills.len() + 2));
    out.push('\n');
    for m in methods {
        out.push_str(&format!("| {} |", m.label()));
        let cells = skills
            .iter()
            .map(|s| Some(s.as_str()))
            .chain(std::iter::once(None));
        for s in cells {
            let med = medians(rows, m.label(), s);
            out.push_str(&format!(" {:.1} | {:.1} |", 1e3 * med.rmse, 1e3 * med.dtw));
        }
        out.push('\n');
    }
    out
}

/// Run the benchmark and print its table.
pub fn run(args: Args) -> Result<ExitCode> {
    if args.demos < 3 {
        return Err(Error::input(
            "--demos",
            Location::Whole,
            InputKind::InvalidValue,
            format!(
                "found {}, expected at least 3 (two to learn from, one held out)",
                args.demos
            ),
        ));
    }
    let skills: Vec<String> = if args.skills.is_empty() {
        SKILLS.iter().map(|s| s.to_string()).collect()
    } else {
        args.skills.clone()
    };
    if let Some(s) = skills.iter().find(|s| !SKILLS.contains(&s.as_str())) {
        return Err(Error::input(
            "--skill",
            Location::Whole,
            InputKind::InvalidValue,
            format!("found {s:?}, expected one of {}", SKILLS.join(", ")),
        ));
    }
    let methods = methods(&args)?;
    let preprocessing = Preprocessing {
        velocity: VelocitySource::parse_or_auto(args.velocity.as_deref(), "--velocity")?,
        smooth_window: args.smooth_window,
        duration: Duration::parse_or_default(args.duration.as_deref(), "--duration")?,
        ..Default::default()
    };
    let registry = clamp::registry()?;
    let mut rows = Vec::new();
    for name in &skills {
        let demos = skill(name, args.demos, args.seed)?;
        rows.extend(leave_one_out(
            name,
            &demos,
            &methods,
            &preprocessing,
            registry,
        )?);
        eprintln!("heldout: {name} done ({} demos held out)", demos.len());
    }
    if let Some(path) = &args.out {
        io::write_atomic(path, rows_csv(&rows).as_bytes())?;
    }
    println!(
        "Median distance (mm) of the reproduction to the held-out demo, {} demos per skill, seed {}, velocity {}, duration {}:\n",
        args.demos,
        args.seed,
        preprocessing.velocity_word(),
        preprocessing.duration.word()
    );
    print!("{}", table(&rows, &methods, &skills));
    Ok(ExitCode::SUCCESS)
}
