//! # clamp-prior
//!
//! Learning the Gaussian trajectory prior from demonstrations (paper §IV):
//! [`preprocess`] (spline velocities, DTW alignment, resampling onto one grid), the
//! [`BatchLearner`] (plugin `batch`, weighted ridge regression per step) and the
//! incremental learner (plugin `incremental`, matrix-normal inverse-Wishart updates with a
//! resumable JSON state), and [`rollout`]s of a learned prior.
//!
//! Every learned prior has finite entries and symmetric positive definite `Σ0` and `Q_i`:
//! degenerate data (one demo, fewer demos than unknowns, zero weights, identical demos,
//! any units) is handled by documented fallbacks and a variance floor ([`floor`]), and the
//! report lists each one.
//!
//! ```
//! use clamp_api::nalgebra::DMatrix;
//! use clamp_api::{Demonstration, PriorLearner};
//! use clamp_prior::{preprocess, rollout, BatchLearner, BatchParams, Preprocessing};
//!
//! let times: Vec<f64> = (0..20).map(|i| i as f64 * 0.1).collect();
//! let demos: Vec<Demonstration> = (0..3)
//!     .map(|k| {
//!         let pos = DMatrix::from_fn(1, 20, |_, i| (i as f64 * 0.1).sin() + 0.01 * k as f64);
//!         Demonstration::new(format!("demo{k}"), vec!["x".into()], times.clone(), pos, None)
//!     })
//!     .collect::<Result<_, _>>()?;
//! let trajectories = preprocess(&demos, &Preprocessing::default())?;
//! let weights = vec![vec![1.0; 20]; 3];
//! // The paper's learner: the prior's mean is the demos' mean.
//! let paper = BatchLearner::new(BatchParams::paper()).learn(&trajectories, &weights)?;
//! let r = rollout(&paper.prior);
//! assert!((r.means[19][0] - (1.9f64.sin() + 0.01)).abs() < 1e-3);
//! // The default shrinks every step toward constant velocity with κ = 0.5 pseudo-demos
//! // against these 3: its mean bends less than the demos (a reproduction's goal event
//! // pins the end), and its noise says how uncertain the dynamics are.
//! let default = BatchLearner::default().learn(&trajectories, &weights)?;
//! let m = rollout(&default.prior).means[19][0];
//! assert!(m > 1.9f64.sin() + 0.01 && m < 1.9 * 1.0 + 0.01);
//! # Ok::<(), clamp_api::Error>(())
//! ```
#![warn(missing_docs)]

pub mod batch;
pub mod conjugate;
pub mod dense;
pub mod dtw;
pub mod eigen;
pub mod floor;
pub mod incremental;
pub mod magnitude;
pub mod memory;
pub mod mniw;
pub mod moments;
pub mod options;
pub mod preprocess;
pub mod report;
pub mod resample;
pub mod rollout;
pub mod scale;
pub mod smooth;
pub mod spline;
pub mod state;
mod state_check;
pub mod structure;

pub use batch::{BatchLearner, BatchParams};
pub use dtw::{dtw, Warp};
pub use floor::Floor;
pub use incremental::{Incremental, IncrementalLearnerPlugin, IncrementalParams};
pub use preprocess::{
    name_demo, preprocess, preprocess_onto, with_velocities, with_velocities_from, Align, Duration,
    Preprocessing, VelocitySource,
};
pub use rollout::{check_rollout, rollout, rollout_from, sample, Rollout};
pub use scale::CoordinateScale;
pub use state::{STATE_FORMAT, STATE_VERSION};
pub use structure::Structure;
