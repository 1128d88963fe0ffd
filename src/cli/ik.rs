//! `clamp ik --robot jaco2|PATH.urdf [--base LINK] [--tip LINK] IN.csv -o OUT.csv
//! [--initial q1,...]`: a task-space path to joint angles, each row seeded with the
//! previous row's solution.

use std::path::PathBuf;
use std::process::ExitCode;

use clamp::api::{io, Error, InputKind, Location, Result};
use clamp::jaco2::{home_configuration, to_joint_space, IkOptions};

use super::chain::ChainArgs;

/// Arguments of `clamp ik`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    chain: ChainArgs,
    /// Task-space CSV `t,x,y,z` of end-effector positions (optionally `dx,dy,dz`).
    input: PathBuf,
    /// Output CSV `t,q1..q7` (and `dq1..dq7` when velocities are given).
    #[arg(short, long)]
    output: PathBuf,
    /// Joint angles (comma-separated, rad) the first row's IK starts from; default the
    /// JACO2's home pose, for another chain the middle of its joint ranges.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    initial: Option<Vec<f64>>,
}

/// Solve IK along the path and write the joint-space CSV.
pub fn run(args: Args) -> Result<ExitCode> {
    let robot = &args.chain.load()?;
    let initial = args.initial.unwrap_or_else(|| home_configuration(robot));
    if initial.len() != robot.dof() {
        return Err(Error::input(
            "--initial",
            Location::Whole,
            InputKind::DimensionMismatch,
            format!(
                "found {} values, expected {} joint angles",
                initial.len(),
                robot.dof()
            ),
        ));
    }
    if let Some((j, v)) = initial.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::input(
            "--initial",
            Location::Field(format!("q{}", j + 1)),
            InputKind::NonFinite,
            format!("found `{v}`, expected a finite joint angle (rad)"),
        ));
    }
    io::FilePlan::new()
        .input("the input", &args.input)
        .output("-o", &args.output)
        .check()?;
    let demo = io::read_demonstration(&args.input)?;
    let out = to_joint_space(robot, &demo, &initial, IkOptions::default())?;
    io::write_atomic(&args.output, io::format_demonstration(&out).as_bytes())?;
    println!(
        "{}: {} rows, columns t,{}",
        args.output.display(),
        out.len(),
        out.names().join(",")
    );
    Ok(ExitCode::SUCCESS)
}
