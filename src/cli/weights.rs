//! `clamp weights DEMO.csv... --scene ROOM.toml [--weight NAME:key=value,...] -o W.csv`:
//! the importance weight of every state of every demonstration, so a researcher can see
//! what the learner will ignore before learning.
//!
//! Output CSV `demo,i,t,d,w`: `demo` is the demonstration's path as given on the command
//! line (quoted when it holds a comma or a quote), `i` the 0-based sample index, `t` its
//! time (s), `d` the clearance (m; signed distance of the body to the nearest obstacle,
//! negative inside; `1e6` in a room without obstacles) and `w` the weight. Only positions
//! are read; velocity columns, if any, are ignored.
//!
//! One line on stderr says what is used, every parameter resolved: `weights: weight
//! obstacle-hinge:epsilon=0.3,sigma=0.01 (default); body point (radius 0 m)`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;

use clamp::api::registry::{PluginKind, PluginSpec};
use clamp::api::{io, Body, Demonstration, Error, InputKind, Location, PointBody, Result, Scene};
use clamp::api::{BodyContext, Weight, WeightFunction};
use clamp::weights::{weigh_demonstration_with, WeightSummary};

use super::learn::{default_weight, used_plugin};

/// Arguments of `clamp weights`.
#[derive(clap::Args)]
pub struct Args {
    /// Demonstration CSV files.
    #[arg(required = true)]
    demos: Vec<PathBuf>,
    /// The scene (TOML) the demonstrations were recorded in: once for all of them, or once
    /// per demonstration, in the same order.
    #[arg(long, required = true)]
    scene: Vec<PathBuf>,
    /// The weight function as `NAME:key=value,...`, e.g.
    /// `obstacle-hinge:epsilon=0.3,sigma=0.01` or `uniform`; default the paper's
    /// `obstacle-hinge` (ε = 0.3 m, σ = 0.01 m).
    #[arg(long)]
    weight: Option<String>,
    /// A registered robot body as `NAME:key=value,...`; default: the task-space position
    /// as one sphere of radius `--radius`.
    #[arg(long)]
    body: Option<String>,
    /// Radius of the task-space sphere (m).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    radius: f64,
    /// Output CSV `demo,i,t,d,w`.
    #[arg(long, short)]
    output: PathBuf,
}

/// The scene of each demonstration: one for all, or one each.
fn scenes(paths: &[PathBuf], demos: usize) -> Result<Vec<Arc<Scene>>> {
    let read: Vec<Arc<Scene>> = paths
        .iter()
        .map(|p| io::read_scene(p).map(Arc::new))
        .collect::<Result<_>>()?;
    match read.len() {
        1 => Ok(vec![read[0].clone(); demos]),
        n if n == demos => Ok(read),
        n => Err(Error::input(
            "--scene",
            Location::Whole,
            InputKind::DimensionMismatch,
            format!(
                "given {n} times for {demos} demonstrations; expected once (for all) or once \
                 per demonstration"
            ),
        )),
    }
}

/// A CSV field: as is, or quoted when it holds a comma, a quote or a line break.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// The output table of every demonstration's weights.
fn format_weights(rows: &[(String, &Demonstration, Vec<Weight>)]) -> String {
    let mut out = String::from("demo,i,t,d,w\n");
    for (name, demo, weights) in rows {
        let name = csv_field(name);
        for (i, (t, w)) in demo.times().iter().zip(weights).enumerate() {
            // `{:?}` keeps every digit and writes tiny weights as `1.9e-44`.
            out.push_str(&format!(
                "{name},{i},{t:?},{:?},{:?}\n",
                w.clearance, w.weight
            ));
        }
    }
    out
}

fn label(p: &Path) -> String {
    p.display().to_string()
}

/// Read and check every input, weigh every state, then write the table and print one
/// summary line per demonstration.
pub fn run(args: Args) -> Result<ExitCode> {
    let registry = clamp::registry()?;
    io::FilePlan::new()
        .inputs("demo", &args.demos)
        .inputs("--scene", &args.scene)
        .output("-o", &args.output)
        .check()?;
    if !(args.radius.is_finite() && args.radius >= 0.0) {
        return Err(Error::input(
            "--radius",
            Location::Whole,
            InputKind::InvalidValue,
            format!("found {}, expected a finite radius ≥ 0 (m)", args.radius),
        ));
    }
    let (word, why) = match &args.weight {
        Some(w) => (w.as_str(), None),
        // `--scene` is required: the obstacles are known.
        None => (default_weight(true).0, Some("default")),
    };
    let weight_spec = PluginSpec::parse_word(word, "--weight")?;
    let weight: Box<dyn WeightFunction> = registry.weight(&weight_spec)?;
    let body_spec = args
        .body
        .as_deref()
        .map(|word| PluginSpec::parse_word(word, "--body"))
        .transpose()?;
    if let Some(spec) = &body_spec {
        registry.check(PluginKind::Body, spec)?;
    }
    let demos: Vec<Demonstration> = args
        .demos
        .iter()
        .map(|p| io::read_demonstration(p))
        .collect::<Result<_>>()?;
    let scenes = scenes(&args.scene, demos.len())?;
    eprintln!(
        "weights: weight {}; body {}",
        used_plugin(PluginKind::Weight, &weight_spec, why)?,
        match &body_spec {
            Some(spec) => used_plugin(PluginKind::Body, spec, None)?,
            None => format!("point (radius {} m)", args.radius),
        }
    );

    let mut rows = Vec::with_capacity(demos.len());
    for ((path, demo), scene) in args.demos.iter().zip(&demos).zip(&scenes) {
        let ctx = BodyContext {
            position_dim: demo.position_dim(),
        };
        let body: Box<dyn Body> = match &body_spec {
            Some(spec) => registry.body(spec, &ctx)?,
            None => Box::new(PointBody::new(ctx.position_dim, args.radius)),
        };
        let w = weigh_demonstration_with(weight.as_ref(), demo, scene.as_ref(), body.as_ref())?;
        rows.push((label(path), demo, w));
    }

    io::write_atomic(&args.output, format_weights(&rows).as_bytes())?;
    for (name, _, w) in &rows {
        let s = WeightSummary::of(w);
        println!(
            "{name}: {} states, mean weight {:.3}, {:.1}% below 0.5, min clearance {:.3} m",
            s.count,
            s.mean,
            100.0 * s.below_half,
            s.min_clearance
        );
    }
    println!("wrote {}", args.output.display());
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_with_commas_or_quotes_are_quoted() {
        assert_eq!(csv_field("a/b.csv"), "a/b.csv");
        assert_eq!(csv_field("a,b.csv"), "\"a,b.csv\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
    }
}
