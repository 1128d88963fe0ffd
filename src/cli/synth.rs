//! `clamp synth reaching|placing --out DIR [--seed S] [--demos K]`: write a built-in
//! scenario's demonstrations and scenes.

use std::path::PathBuf;
use std::process::ExitCode;

use clamp::api::{Location, Result};
use clamp::scenario::{check_demos, default_demos, placing, reaching};

/// Which built-in scenario.
#[derive(Clone, Copy, clap::ValueEnum)]
enum Which {
    /// Reaching a common goal among three boxes (paper §VI, Figs. 3–5).
    Reaching,
    /// Placing over a large obstacle that is later removed (paper §VI, Figs. 6–8).
    Placing,
}

/// Arguments of `clamp synth`.
#[derive(clap::Args)]
pub struct Args {
    /// The scenario.
    #[arg(value_enum)]
    scenario: Which,
    /// Output folder (created if missing).
    #[arg(long, short)]
    out: PathBuf,
    /// Random seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Number of demonstrations (reaching), or of demos recorded with the obstacle
    /// (placing; as many again are recorded without it).
    #[arg(long)]
    demos: Option<usize>,
}

/// Generate and write the scenario. A number of demos that `clamp run` would refuse
/// (0, or more than the memory budget holds) is refused here, before anything is written.
pub fn run(args: Args) -> Result<ExitCode> {
    let name = match args.scenario {
        Which::Reaching => "reaching",
        Which::Placing => "placing",
    };
    let k = args.demos.unwrap_or_else(|| default_demos(name));
    check_demos(name, k, "--demos", Location::Whole)?;
    let scenario = match args.scenario {
        Which::Reaching => reaching(k, args.seed)?,
        Which::Placing => placing(k, k, args.seed)?,
    };
    scenario.write(&args.out)?;
    println!(
        "{}: {} demonstrations and {} scenes written to {} (manifest: scenario.toml)",
        scenario.name,
        scenario.demos.len(),
        scenario.scenes.len(),
        args.out.display()
    );
    Ok(ExitCode::SUCCESS)
}
