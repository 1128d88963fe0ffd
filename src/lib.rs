//! # clamp
//!
//! Importance-weighted skill learning from demonstrations recorded in cluttered rooms
//! (Rana, Mukadam, Ahmadzadeh, Chernova, Boots, IROS 2018), built on CLAMP: demonstrations
//! become a Gaussian trajectory prior, and a skill is reproduced in a new room by MAP
//! inference of that prior times the events of the room.
//!
//! This facade re-exports the workspace crates and links every plugin crate, so that the
//! plugin registry holds all of clamp's plugins:
//!
//! ```
//! use clamp::api::registry::Registry;
//! let registry = clamp::registry()?;
//! for plugin in registry.plugins() {
//!     println!("{} {}: {}", plugin.kind(), plugin.name, plugin.summary);
//! }
//! # Ok::<(), clamp::api::Error>(())
//! ```
#![warn(missing_docs)]

pub use clamp_api as api;
pub use clamp_jaco2 as jaco2;
pub use clamp_prior as prior;
pub use clamp_solvers as solvers;
pub use clamp_weights as weights;

pub mod arm;
pub mod arm_tasks;
pub mod body;
pub mod experiment;
pub mod heldout;
pub mod learner_state;
pub mod plot;
pub mod reproduction;
pub mod scenario;

/// The registry of every plugin linked into this program: clamp's own and those of any
/// crate that `inventory::submit!`s a [`api::registry::Plugin`].
pub fn registry() -> api::Result<&'static api::registry::Registry> {
    api::registry::Registry::global()
}
