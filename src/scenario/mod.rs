//! Built-in scenarios that imitate the paper's human demonstrations (§VI): the *reaching*
//! skill among three boxes and the *placing* skill over a large obstacle that is later
//! removed. Each yields demonstrations with the scene each was recorded in, and the rooms
//! to reproduce the skill in.

pub(crate) mod path;
mod placing;
mod reaching;
pub(crate) mod timing;

use std::path::Path;
use std::sync::Arc;

use crate::api::io::{format_scene, write_atomic, write_demonstration};
use crate::api::{budget, Demonstration, Error, InputKind, Location, Result, Scene};

pub use placing::placing;
pub use reaching::reaching;

/// The built-in scenarios.
pub const NAMES: &[&str] = &["reaching", "placing"];

/// Demonstrations generated when none are asked for: 8 reaching demos, 3 placing demos
/// with the obstacle (and as many without).
pub fn default_demos(scenario: &str) -> usize {
    if scenario == "placing" {
        3
    } else {
        8
    }
}

/// Values a run keeps per sample of a generated demonstration: its time, positions and
/// velocities, its weight, and the copies generation and preprocessing make.
const VALUES_PER_SAMPLE: u128 = 32;

/// Refuse a number of demonstrations (`count`, as given: placing records as many again
/// without the obstacle) that `scenario` cannot generate or a run could not hold: 0, or
/// more than the memory budget allows. `origin` and `location` name where it was given
/// (`--demos`, or an experiment's `data.demos`). `clamp synth` and `clamp run` both call
/// it, so synth never writes a manifest that run refuses.
pub fn check_demos(scenario: &str, count: usize, origin: &str, location: Location) -> Result<()> {
    if count == 0 {
        return Err(Error::input(
            origin,
            location,
            InputKind::InvalidValue,
            "found 0, expected at least 1 demonstration",
        ));
    }
    let (demos, samples) = if scenario == "placing" {
        (2 * count as u128, placing::SAMPLES as u128)
    } else {
        (count as u128, reaching::SAMPLES as u128)
    };
    let values = demos
        .saturating_mul(samples)
        .saturating_mul(VALUES_PER_SAMPLE);
    budget::require(
        budget::f64s(values),
        origin,
        location,
        &format!("{count} {scenario} demonstrations of {samples} samples"),
    )
}

/// A generated scenario: demonstrations in the order they were recorded, the scene of
/// each, and named rooms for reproduction.
pub struct Scenario {
    /// The scenario's name (`reaching`, `placing`).
    pub name: &'static str,
    /// Demonstrations, each with the scene it was recorded in.
    pub demos: Vec<Demonstration>,
    /// Named scenes; every demo's scene is one of them.
    pub scenes: Vec<(String, Arc<Scene>)>,
    /// Name of the scene of each demo.
    pub demo_scene: Vec<String>,
    /// The goal the demos share (reaching) or the start (placing).
    pub anchor: [f64; 3],
}

impl Scenario {
    /// Write `demo_NN.csv`, one TOML per scene and `scenario.toml` (the manifest: each
    /// demo's file and scene, in recording order) into `dir`, creating it.
    pub fn write(&self, dir: &Path) -> Result<()> {
        std::fs::create_dir_all(dir).map_err(|e| crate::api::Error::io(dir, &e))?;
        let mut manifest = format!(
            "# clamp synth {}\nscenario = \"{}\"\n\n",
            self.name, self.name
        );
        for (name, scene) in &self.scenes {
            write_atomic(
                &dir.join(format!("{name}.toml")),
                format_scene(scene).as_bytes(),
            )?;
        }
        for (k, (demo, scene)) in self.demos.iter().zip(&self.demo_scene).enumerate() {
            let file = format!("demo_{:02}.csv", k + 1);
            write_demonstration(&dir.join(&file), demo)?;
            manifest.push_str(&format!(
                "[[demo]]\nfile = \"{file}\"\nscene = \"{scene}.toml\"\n\n"
            ));
        }
        write_atomic(&dir.join("scenario.toml"), manifest.as_bytes())
    }
}
