//! `clamp fk --robot jaco2|PATH.urdf [--base LINK] [--tip LINK] IN.csv -o OUT.csv
//! [--frames tip|all]`: joint-space recordings to end-effector (and link) positions.

use std::path::PathBuf;
use std::process::ExitCode;

use clamp::api::{io, Result};
use clamp::jaco2::{load_robot, to_task_space, FrameSet};

/// Arguments of `clamp fk`.
#[derive(clap::Args)]
pub struct Args {
    /// The robot: `jaco2`, or the path of a URDF file (its chain from `--base` to
    /// `--tip`).
    #[arg(long, default_value = "jaco2")]
    robot: String,
    /// The chain's base link; default the JACO2's `root`, a URDF's root link.
    #[arg(long)]
    base: Option<String>,
    /// The chain's tip link; default the JACO2's end effector, a URDF's only leaf link.
    #[arg(long)]
    tip: Option<String>,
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
    let robot = load_robot(
        &args.robot,
        args.base.as_deref(),
        args.tip.as_deref(),
        "--robot",
    )?;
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
