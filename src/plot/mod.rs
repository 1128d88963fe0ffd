//! Plots of an experiment (plotters; every figure as `<stem>.svg` and `<stem>.png`,
//! 1200×800 — the joints figure taller for many joints —, each file written whole or not
//! at all): demonstrations among the obstacles, priors as mean ± 1σ tubes (paper Fig. 4),
//! reproductions per room (Fig. 5) with their certified closest points and via-points
//! ([`Marks`]), the incremental prior after each update (Figs. 7–8), weights along each
//! demo, the JACO2 arm along a joint-space path, and an arm's joints over time against
//! their limits. Spatial panels show both axes at one scale; every line and area is
//! clipped to its panel.
//!
//! ```no_run
//! use std::path::Path;
//! use clamp::api::Scene;
//! # let demos: Vec<clamp::api::Trajectory> = Vec::new();
//! clamp::plot::demos(Path::new("out/demos"), "Reaching demonstrations", &demos, None, &Scene::empty())?;
//! # Ok::<(), clamp::api::Error>(())
//! ```

mod arm;
mod axes;
mod clip;
mod demos;
mod incremental;
mod joints;
mod marks;
mod priors;
mod render;
mod reproductions;
mod spheres;
mod style;
mod tube;
mod view;
mod weights;

pub use arm::{arm, arm_with, chain_with};
pub use demos::demos;
pub use incremental::incremental;
pub use joints::{joints, JointLimits};
pub use marks::Marks;
pub use priors::priors;
pub use reproductions::{reproductions, reproductions_with, ReproductionOptions};
pub use spheres::spheres_figure;
pub use weights::weights;
