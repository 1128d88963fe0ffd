//! `clamp ik --robot jaco2 IN.csv -o OUT.csv [--initial q1,...,q7]`: a task-space path to
//! joint angles, each row seeded with the previous row's solution.

use std::path::PathBuf;
use std::process::ExitCode;

use clamp::api::{io, Error, InputKind, Location, Result};
use clamp::jaco2::{robot_by_name, to_joint_space, IkOptions, JACO2_HOME};

/// Arguments of `clamp ik`.
#[derive(clap::Args)]
pub struct Args {
    /// The robot whose kinematics to use.
    #[arg(long, default_value = "jaco2")]
    robot: String,
    /// Task-space CSV `t,x,y,z` of end-effector positions (optionally `dx,dy,dz`).
    input: PathBuf,
    /// Output CSV `t,q1..q7` (and `dq1..dq7` when velocities are given).
    #[arg(short, long)]
    output: PathBuf,
    /// Joint angles (comma-separated, rad) the first row's IK starts from; default the
    /// robot's home pose.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    initial: Option<Vec<f64>>,
}

/// Solve IK along the path and write the joint-space CSV.
pub fn run(args: Args) -> Result<ExitCode> {
    let body = robot_by_name(&args.robot, "--robot")?;
    let robot = body.robot();
    let initial = args.initial.unwrap_or_else(|| JACO2_HOME.to_vec());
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
