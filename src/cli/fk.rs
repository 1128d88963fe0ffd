//! `clamp fk --robot jaco2|PATH.urdf [--base LINK] [--tip LINK] IN.csv -o OUT.csv
//! [--frames tip|all]`: joint-space recordings to end-effector (and link) positions.

use std::path::PathBuf;
use std::process::ExitCode;

use clamp::api::{io, Result};
use clamp::jaco2::{to_task_space, FrameSet};

use super::chain::ChainArgs;

/// Arguments of `clamp fk`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    chain: ChainArgs,
    /// Joint-space CSV `t,q1..q7` (optionally `dq1..dq7`, which give `dx,dy,dz`).
    input: PathBuf,
    /// Output CSV: `t,x,y,z` of the end effector (and `dx,dy,dz` for given velocities).
    #[arg(short, long)]
    output: PathBuf,
    /// `tip`: the end effector only; `all`: also `link_k_x, link_k_y, link_k_z` for the
    /// origin of every moving link.
    #[arg(long, default_value = "tip", value_parser = ["tip", "all"])]
    frames: String,
}

/// Map every row through forward kinematics and write the task-space CSV.
pub fn run(args: Args) -> Result<ExitCode> {
    let robot = args.chain.load()?;
    io::FilePlan::new()
        .input("the input", &args.input)
        .output("-o", &args.output)
        .check()?;
    let demo = io::read_demonstration(&args.input)?;
    let frames = if args.frames == "all" {
        FrameSet::All
    } else {
        FrameSet::Tip
    };
    let out = to_task_space(&robot, &demo, frames)?;
    io::write_atomic(&args.output, io::format_demonstration(&out).as_bytes())?;
    println!(
        "{}: {} rows, columns t,{}",
        args.output.display(),
        out.len(),
        out.names().join(",")
    );
    Ok(ExitCode::SUCCESS)
}
