//! `clamp run [EXPERIMENT.toml] [--out DIR] [--shard K/N] [--resume] [--list]`: the main
//! job.

use std::path::PathBuf;
use std::process::ExitCode;

use clamp::api::registry::{spec_word, PluginKind, PluginSpec, Registry};
use clamp::api::{Error, InputKind, Location, Result};
use clamp::experiment::{
    run_with, slug, Choices, Experiment, RunOptions, Shard, BUILTIN_NAME, BUILTIN_REACHING,
    NAME_MAX,
};

/// Arguments of `clamp run`.
#[derive(clap::Args)]
pub struct Args {
    /// The experiment file; without one, the built-in reaching experiment
    /// (`examples/reaching.toml`).
    experiment: Option<PathBuf>,
    /// Output folder: new, empty, or one an earlier run wrote (its outputs are replaced);
    /// default `runs/<experiment name>`, or `runs/<experiment name>-shard-K-of-N` with
    /// `--shard`, so that the shards of one split never share a folder.
    #[arg(long, short)]
    out: Option<PathBuf>,
    /// Run only every N-th case, starting with the K-th (`K/N`), e.g. one Slurm array
    /// task each; join the shards with `clamp merge`.
    #[arg(long)]
    shard: Option<String>,
    /// Continue a run that was stopped: skip the (variant, case) pairs it finished into
    /// the output folder (same resolved configuration; another one is refused).
    #[arg(long)]
    resume: bool,
    /// Print the variants (a `[sweep]` expanded) and the cases with the shard of each
    /// (of N with `--shard K/N`, else 1/1), and run nothing.
    #[arg(long)]
    list: bool,
}

/// The plugins of a variant with their resolved parameters, as words the flags take
/// (`config.toml` in the output folder holds the same, as TOML).
fn used(registry: &Registry, c: &Choices) -> String {
    let word = |kind: PluginKind, spec: &PluginSpec| {
        registry
            .check(kind, spec)
            .map_or_else(|_| spec.name.clone(), |p| spec_word(&p))
    };
    let events: Vec<String> = c
        .events
        .iter()
        .map(|e| word(PluginKind::Likelihood, e))
        .collect();
    format!(
        "learner {}; weight {}; solver {}; events {}; body {}; coarse {}",
        word(PluginKind::Learner, &c.learner),
        word(PluginKind::Weight, &c.weight),
        word(PluginKind::Solver, &c.solver),
        if events.is_empty() {
            "none".into()
        } else {
            events.join(", ")
        },
        word(PluginKind::Body, &c.body),
        c.coarse
    )
}

/// `runs/<name>` (`runs/<name>-shard-K-of-N` for a shard): the output folder of an
/// experiment run without `--out`.
fn default_out(exp: &Experiment, shard: Option<Shard>) -> Result<PathBuf> {
    let mut name = slug(&exp.name);
    if let (false, Some(s)) = (name.is_empty(), shard) {
        name = format!("{name}-shard-{}-of-{}", s.index, s.count);
    }
    if name.is_empty() || name.len() > NAME_MAX {
        return Err(Error::input(
            exp.origin.clone(),
            Location::Field("name".into()),
            InputKind::InvalidValue,
            format!(
                "found `{}`, which makes the folder name `{name}` of the default output \
                 runs/<name>; expected a name of 1 to {NAME_MAX} bytes, or --out DIR",
                exp.name
            ),
        ));
    }
    Ok(PathBuf::from("runs").join(name))
}

/// A position for the listing: `[0.1, -0.2, 0.3]`, or `default`.
fn position(p: &Option<Vec<f64>>) -> String {
    match p {
        Some(v) => format!(
            "[{}]",
            v.iter()
                .map(|x| format!("{x}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        None => "default".into(),
    }
}

/// The listing of `--list`: every variant, every case with its shard of `count`, and
/// how many pairs each shard runs.
fn listing(exp: &Experiment, count: usize) -> String {
    use std::fmt::Write as _;
    let (v, c) = (exp.variants.len(), exp.cases.len());
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: {v} variants × {c} cases = {} pairs",
        exp.name,
        v * c
    );
    let _ = writeln!(s, "\nvariants:");
    for (k, var) in exp.variants.iter().enumerate() {
        let _ = writeln!(s, "  {:>4}  {}", k + 1, var.name);
    }
    let _ = writeln!(
        s,
        "\ncases (shard K of {count} runs cases K, K + {count}, K + {}, ...):",
        2 * count
    );
    let shards: Vec<Shard> = (1..=count).map(|index| Shard { index, count }).collect();
    let shard_of = |i: usize| shards.iter().position(|s| s.holds(i)).map_or(0, |k| k + 1);
    for (i, case) in exp.cases.iter().enumerate() {
        let _ = writeln!(
            s,
            "  {:>4}  shard {}/{count}  {}  scene {}, start {}, goal {}",
            i + 1,
            shard_of(i),
            case.name,
            case.scene.as_deref().unwrap_or("none"),
            position(&case.start),
            position(&case.goal)
        );
    }
    let per: Vec<String> = shards
        .iter()
        .map(|shard| format!("{}", (0..c).filter(|&i| shard.holds(i)).count() * v))
        .collect();
    let _ = writeln!(s, "\npairs per shard (1..{count}): {}", per.join(", "));
    s
}

/// Run the experiment, write its outputs and print the summary.
pub fn run(args: Args) -> Result<ExitCode> {
    let registry = clamp::registry()?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    let exp = match &args.experiment {
        Some(p) => Experiment::read(p, registry)?,
        None => Experiment::parse(
            BUILTIN_REACHING,
            BUILTIN_NAME,
            std::path::Path::new("."),
            registry,
        )?,
    };
    if args.list {
        print!("{}", listing(&exp, shard.map_or(1, |s| s.count)));
        return Ok(ExitCode::SUCCESS);
    }
    let out = match args.out {
        Some(o) => o,
        None => default_out(&exp, shard)?,
    };
    eprintln!(
        "clamp run: {} — {} variants × {} cases → {}",
        exp.name,
        exp.variants.len(),
        exp.cases.len(),
        out.display()
    );
    for v in &exp.variants {
        eprintln!("clamp run: {}: {}", v.name, used(registry, &v.choices));
    }
    let options = RunOptions {
        shard,
        resume: args.resume,
        keep_results: false,
    };
    let outcome = run_with(&exp, &out, &options, registry)?;
    print!("{}", outcome.summary.text());
    let invalid = outcome.summary.invalid();
    if !invalid.is_empty() {
        eprintln!(
            "clamp run: warning: not valid: {} (reasons in summary.md)",
            invalid.join(", ")
        );
    }
    println!("\nOutputs in {}", out.display());
    Ok(ExitCode::SUCCESS)
}
