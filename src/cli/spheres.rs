//! `clamp spheres --robot jaco2|PATH.urdf [--base LINK] [--tip LINK] [--protrusion M]
//! [--package-path DIR]... -o spheres.toml`: the collision spheres of a chain, fitted to
//! its URDF's collision geometry (the JACO2: its hand-made set), as a spheres file that
//! `clamp reproduce --spheres` takes back; one line per link with its sphere count.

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
}

/// Fit (or, for the JACO2, take) the spheres, write the file and say what each link got.
pub fn run(args: Args) -> Result<ExitCode> {
    io::FilePlan::new().output("-o", &args.output).check()?;
    let robot = args.chain.load()?;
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
    io::write_atomic(&args.output, spheres_toml(&spheres).as_bytes())?;
    for l in lines {
        println!("{l}");
    }
    println!(
        "wrote {} spheres to {}",
        spheres.len(),
        args.output.display()
    );
    Ok(ExitCode::SUCCESS)
}
