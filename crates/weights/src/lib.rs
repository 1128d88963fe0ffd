//! # clamp-weights
//!
//! Importance weights of demonstration states (paper §V): a state that came close to an
//! obstacle of the room it was recorded in gets a small weight, so the learner does not
//! mistake a detour around clutter for the skill. Plugins `uniform` (plain CLAMP) and
//! `obstacle-hinge` (paper eq. 9), helpers weighing whole demonstrations, and a
//! precomputed [`DistanceField`] for scenes with many obstacles.
//!
//! ```
//! use clamp_api::{io, nalgebra::DMatrix, Demonstration};
//! use clamp_weights::{weigh_demonstration, ObstacleHinge, WeightSummary};
//!
//! let room = io::parse_scene(
//!     "[[obstacle]]\nshape = \"box\"\nsize = [0.2, 0.2, 0.2]\nposition = [0.5, 0.0, 0.0]\n",
//!     "room.toml",
//! )?;
//! // A straight pass along x at y = 0.15, 0.05 m above the box's side face.
//! let n = 11;
//! let demo = Demonstration::new(
//!     "demo.csv",
//!     vec!["x".into(), "y".into(), "z".into()],
//!     (0..n).map(|i| i as f64 * 0.1).collect(),
//!     DMatrix::from_fn(3, n, |r, c| [c as f64 * 0.1, 0.15, 0.0][r]),
//!     None,
//! )?;
//! let w = weigh_demonstration(&ObstacleHinge::new(0.3, 0.01)?, &demo, &room)?;
//! assert!(w[0].weight > 0.99);                          // 0.4 m away: full weight
//! assert!(w[5].weight < 1e-6);                          // 0.05 m above the box
//! assert!((w[5].clearance - 0.05).abs() < 1e-12);
//! println!("{:?}", WeightSummary::of(&w));
//! # Ok::<(), clamp_api::Error>(())
//! ```
#![warn(missing_docs)]

mod apply;
mod clearance;
pub mod field;
mod hinge;
mod uniform;

pub use apply::{
    weigh_demonstration, weigh_demonstration_with, weigh_preprocessed, weigh_trajectory,
    weigh_trajectory_from, weigh_trajectory_with, WeightSummary,
};
pub use clearance::clearance;
pub use field::DistanceField;
pub use hinge::{ObstacleHinge, DEFAULT_EPSILON, DEFAULT_SIGMA, MAX_LENGTH, MIN_SIGMA};
pub use uniform::Uniform;
