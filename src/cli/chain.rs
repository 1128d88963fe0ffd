//! The robot flags `clamp fk`, `clamp ik` and `clamp spheres` share: `--robot`, `--base`,
//! `--tip`.

use clamp::api::Result;
use clamp::jaco2::{load_robot, Robot};

/// A kinematic chain as the command line names it.
#[derive(clap::Args)]
pub struct ChainArgs {
    /// The robot: `jaco2`, or the path of a URDF file (its chain from `--base` to
    /// `--tip`).
    #[arg(long, default_value = "jaco2")]
    pub robot: String,
    /// The chain's base link; default the JACO2's `root`, a URDF's root link.
    #[arg(long)]
    pub base: Option<String>,
    /// The chain's tip link; default the JACO2's end effector, a URDF's only leaf link.
    #[arg(long)]
    pub tip: Option<String>,
}

impl ChainArgs {
    /// The chain; errors name `--robot`.
    pub fn load(&self) -> Result<Robot> {
        load_robot(
            &self.robot,
            self.base.as_deref(),
            self.tip.as_deref(),
            "--robot",
        )
    }
}
