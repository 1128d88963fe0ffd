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
    /// Where to write the joined run: the folder the unsharded run would have written
    /// (a new or empty folder, or one clamp wrote, whose earlier outputs are replaced).
    #[arg(long, short)]
    out: PathBuf,
}

/// Merge the shards and print the summary.
pub fn run(args: Args) -> Result<ExitCode> {
    let registry = clamp::registry()?;
    let m = clamp::experiment::merge(&args.shards, &args.out, registry)?;
    print!("{}", clamp::experiment::summary_md(&m));
    Ok(ExitCode::SUCCESS)
}
