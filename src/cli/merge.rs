//! `clamp merge DIR... --out DIR`: join the outputs of `clamp run --shard` jobs.

use std::path::PathBuf;
use std::process::ExitCode;

use clamp::api::Result;

/// Arguments of `clamp merge`.
#[derive(clap::Args)]
pub struct Args {
    /// Output folders of the shards.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Where to write the joined `metrics.json` and `summary.md`.
    #[arg(long, short)]
    out: PathBuf,
}

/// Merge the shards and print the summary.
pub fn run(args: Args) -> Result<ExitCode> {
    let m = clamp::experiment::merge(&args.shards, &args.out)?;
    print!("{}", clamp::experiment::summary_md(&m));
    Ok(ExitCode::SUCCESS)
}
