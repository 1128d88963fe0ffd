//! `clamp run [EXPERIMENT.toml] [--out DIR] [--shard K/N]`: the main job.

use std::path::PathBuf;
use std::process::ExitCode;

use clamp::api::registry::{spec_word, PluginKind, PluginSpec, Registry};
use clamp::api::{Error, InputKind, Location, Result};
use clamp::experiment::{
    run as run_experiment, slug, Choices, Experiment, Shard, BUILTIN_NAME, BUILTIN_REACHING,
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
    let outcome = run_experiment(&exp, &out, shard, registry)?;
    print!("{}", clamp::experiment::summary_md(&outcome.metrics));
    let invalid: Vec<String> = outcome
        .variants
        .iter()
        .flat_map(|v| {
            v.cases
                .iter()
                .filter(|c| !c.assessment.verdict.valid)
                .map(move |c| format!("{}/{}", v.name, c.case))
        })
        .collect();
    if !invalid.is_empty() {
        eprintln!(
            "clamp run: warning: not valid: {} (reasons in summary.md)",
            invalid.join(", ")
        );
    }
    println!("\nOutputs in {}", out.display());
    Ok(ExitCode::SUCCESS)
}
