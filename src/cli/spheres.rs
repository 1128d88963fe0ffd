//! `clamp spheres --robot jaco2|PATH.urdf [--base LINK] [--tip LINK] [--protrusion M]
//! [--package-path DIR]... -o spheres.toml [--plot spheres.svg|png] [--config q1,..]`:
//! the collision spheres of a chain, fitted to its URDF's collision geometry (the JACO2:
//! its hand-made set), as a spheres file that `clamp reproduce --spheres` takes back;
//! one line per link with its sphere count; with `--plot`, a figure of the spheres over
//! the chain at `--config` (default the home configuration) in three views.

use std::path::PathBuf;
use std::process::ExitCode;

use clamp::api::{io, Result};
use clamp::jaco2::collision::{fit_spheres, spheres_toml, FitOptions, LinkSphere};
use clamp::jaco2::JACO2_SPHERES;

use super::chain::ChainArgs;

/// Arguments of `clamp spheres`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    chain: ChainArgs,
    /// How far a sphere may reach beyond the geometry it covers (m).
    #[arg(long, default_value_t = 0.02)]
    protrusion: f64,
    /// A folder searched first for `package://` meshes (repeatable); then
    /// `ROS_PACKAGE_PATH`, then the URDF's folder and the two above it.
    #[arg(long = "package-path")]
    package_path: Vec<PathBuf>,
    /// Output spheres file (TOML).
    #[arg(short, long)]
    output: PathBuf,
    /// Also draw the spheres over the chain's links (x–y, x–z, y–z views) into this file
    /// (`.svg` or `.png`).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// The configuration drawn, `q1,..,qn` (rad; m for a prismatic joint); default the
    /// JACO2's home pose, the middle of the joint ranges of any other chain.
    #[arg(long, requires = "plot", allow_hyphen_values = true)]
    config: Option<String>,
}

/// The configuration `--config` gives (one finite value per joint), or the home one.
fn configuration(args: &Args, robot: &clamp::jaco2::Robot) -> Result<Vec<f64>> {
    let Some(text) = &args.config else {
        return Ok(clamp::jaco2::home_configuration(robot));
    };
    let q = text
        .split(',')
        .enumerate()
        .map(|(k, v)| {
            v.trim().parse::<f64>().map_err(|_| {
                clamp::api::Error::input(
                    "--config",
                    clamp::api::Location::Field(format!("[{k}]")),
                    clamp::api::InputKind::NotANumber,
                    format!("found `{}`, expected a number (write q1,..,qn)", v.trim()),
                )
            })
        })
        .collect::<Result<Vec<f64>>>()?;
    robot.check_joints(&q, "--config")?;
    Ok(q)
}

/// Fit (or, for the JACO2, take) the spheres, write the file and say what each link got.
pub fn run(args: Args) -> Result<ExitCode> {
    let mut plan = io::FilePlan::new();
    plan.output("-o", &args.output);
    if let Some(p) = &args.plot {
        plan.output("--plot", p);
        let ext = p
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        if !matches!(ext.as_deref(), Some("svg" | "png")) {
            return Err(clamp::api::Error::input(
                "--plot",
                clamp::api::Location::Whole,
                clamp::api::InputKind::InvalidValue,
                format!(
                    "found `{}`, expected a file name ending in .svg or .png",
                    p.display()
                ),
            ));
        }
    }
    plan.check()?;
    let robot = args.chain.load()?;
    let q = configuration(&args, &robot)?;
    if args.chain.robot == "jaco2" && (args.chain.base.is_some() || args.chain.tip.is_some()) {
        return Err(clamp::api::Error::input(
            "--robot",
            clamp::api::Location::Whole,
            clamp::api::InputKind::InvalidValue,
            "the JACO2's hand-made spheres are for its whole chain: leave out --base and --tip",
        ));
    }
    let (spheres, lines) = if args.chain.robot == "jaco2" {
        // The hand-made set, on the links that carry its frames.
        let spheres: Vec<LinkSphere> = JACO2_SPHERES
            .iter()
            .filter_map(|s| {
                let link = robot
                    .links()
                    .iter()
                    .find(|l| l.frame == s.frame && l.pose == clamp::jaco2::Pose::identity())?;
                Some(LinkSphere {
                    link: link.name.clone(),
                    centre: s.centre,
                    radius: s.radius,
                })
            })
            .collect();
        let lines = vec![format!("{}: the JACO2's hand-made set", robot.name())];
        (spheres, lines)
    } else {
        let options = FitOptions {
            protrusion: args.protrusion,
            package_dirs: args.package_path.clone(),
        };
        let fitted = fit_spheres(&args.chain.robot, &robot, &options)?;
        let lines = fitted
            .links
            .iter()
            .map(|l| {
                format!(
                    "{}: {} collision elements, {} spheres, protrusion ≤ {:.4} m",
                    l.link, l.elements, l.spheres, l.protrusion
                )
            })
            .collect();
        (fitted.spheres, lines)
    };
    let mut outputs = io::Transaction::new();
    outputs.stage(&args.output, spheres_toml(&spheres).as_bytes())?;
    if let Some(p) = &args.plot {
        let title = format!("{}: {} collision spheres", robot.name(), spheres.len());
        let bytes = clamp::plot::spheres_figure(p, &title, &robot, &spheres, &q, "--plot")?;
        outputs.stage(p, &bytes)?;
    }
    outputs.commit()?;
    for l in lines {
        println!("{l}");
    }
    println!(
        "wrote {} spheres to {}{}",
        spheres.len(),
        args.output.display(),
        args.plot.as_ref().map_or(String::new(), |p| format!(
            " and their plot to {}",
            p.display()
        ))
    );
    Ok(ExitCode::SUCCESS)
}
