//! Built-in scenarios that imitate the paper's human demonstrations (§VI): the *reaching*
//! skill among three boxes and the *placing* skill over a large obstacle that is later
//! removed. Each yields demonstrations with the scene each was recorded in, and the rooms
//! to reproduce the skill in.

mod path;
mod placing;
mod reaching;
mod timing;

use std::path::Path;
use std::sync::Arc;

use crate::api::io::{format_scene, write_atomic, write_demonstration};
use crate::api::{Demonstration, Result, Scene};

pub use placing::placing;
pub use reaching::reaching;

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
