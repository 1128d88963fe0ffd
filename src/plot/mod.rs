//! Plots of an experiment (plotters; every figure as `<stem>.svg` and `<stem>.png`,
//! 1200×800, each file written whole or not at all): demonstrations among the obstacles,
//! priors as mean ± 1σ tubes (paper Fig. 4), reproductions per room (Fig. 5), the
//! incremental prior after each update (Figs. 7–8), weights along each demo, and the
//! JACO2 arm along a joint-space path. Spatial panels show both axes at one scale.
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
mod demos;
mod incremental;
mod priors;
mod render;
mod reproductions;
mod style;
mod tube;
mod view;
mod weights;

pub use arm::arm;
pub use demos::demos;
pub use incremental::incremental;
pub use priors::priors;
pub use reproductions::reproductions;
pub use weights::weights;
