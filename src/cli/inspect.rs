//! `clamp inspect FILE...`: what a clamp file is and what it holds, or its first error.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clamp::api::io;
use clamp::api::{Error, InputKind, Location, Result};

/// Arguments of `clamp inspect`.
#[derive(clap::Args)]
pub struct Args {
    /// Files to inspect (`.csv` demonstration or trajectory, `.toml` scene, `.json` prior).
    #[arg(required = true)]
    files: Vec<PathBuf>,
}

fn describe(path: &Path) -> Result<String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    match ext.as_str() {
        "csv" => {
            let demo = io::read_demonstration(path)?;
            let what = if demo.velocities().is_some() {
                "trajectory (demonstration with velocity columns)"
            } else {
                "demonstration (positions; velocities to be estimated)"
            };
            Ok(format!(
                "{what}: {} position coordinates [{}], {} rows, t = {} .. {} s ({} s)",
                demo.position_dim(),
                demo.names().join(", "),
                demo.len(),
                demo.times()[0],
                demo.times()[demo.len() - 1],
                demo.duration()
            ))
        }
        "toml" => {
            let scene = io::read_scene(path)?;
            let mut s = format!("scene: {} obstacles", scene.len());
            for o in scene.obstacles() {
                let p = o.position();
                s.push_str(&format!(
                    "\n  {:<10} {:<8} at [{}, {}, {}]",
                    o.label(),
                    o.shape().name(),
                    p.x,
                    p.y,
                    p.z
                ));
            }
            Ok(s)
        }
        "json" => {
            let text = io::read_text(path)?;
            let origin = path.display().to_string();
            let value = io::parse_json(&text, &origin)?;
            match value.get("format").and_then(|f| f.as_str()) {
                Some(io::PRIOR_FORMAT) => {
                    let prior = io::prior_from_json(value, &origin)?;
                    let t = prior.times();
                    Ok(format!(
                        "prior: {} position coordinates [{}] (state dimension {}), {} steps, t = {} .. {} s",
                        prior.position_dim(),
                        prior.names().join(", "),
                        prior.state_dim(),
                        prior.steps(),
                        t[0],
                        t[t.len() - 1]
                    ))
                }
                Some(clamp::prior::STATE_FORMAT) => {
                    let l = clamp::prior::state::from_json(&value, &origin)?;
                    let grid = l.posterior.as_ref().map_or("no demos yet".into(), |p| {
                        format!("[{}], {} steps", p.names.join(", "), p.steps.len())
                    });
                    Ok(format!(
                        "learner state: incremental ({}), {} demos assimilated, {grid}",
                        l.params.structure.name(),
                        l.count
                    ))
                }
                other => Err(Error::input(
                    origin,
                    Location::Field("format".into()),
                    InputKind::UnknownFormat,
                    format!(
                        "found {}, expected \"{}\"",
                        other.map_or("no format".into(), |f| format!("\"{f}\"")),
                        io::PRIOR_FORMAT
                    ),
                )),
            }
        }
        _ => Err(Error::input(
            path.display().to_string(),
            Location::Whole,
            InputKind::UnknownFormat,
            "expected a .csv (demonstration, trajectory), .toml (scene) or .json (prior) file",
        )),
    }
}

/// Inspect every file; the first bad one ends the command with its error.
pub fn run(args: Args) -> Result<ExitCode> {
    for f in &args.files {
        let summary = describe(f)?;
        println!("{}: {summary}", f.display());
    }
    Ok(ExitCode::SUCCESS)
}
