//! # clamp-api
//!
//! The vocabulary every clamp crate speaks: the core types ([`Trajectory`],
//! [`Demonstration`], [`GaussMarkovPrior`], [`Scene`]), the plugin traits
//! ([`WeightFunction`], [`PriorLearner`], [`IncrementalLearner`], [`Likelihood`],
//! [`Factor`], [`MapSolver`], [`SignedDistance`], [`Body`]), the plugin [`registry`] on
//! `inventory`, the readers and writers of clamp's files ([`io`]) and the [`Error`] type.
//!
//! ```
//! use clamp_api::{io, SignedDistance};
//! use nalgebra::Vector3;
//!
//! let scene = io::parse_scene(
//!     "[[obstacle]]\nshape = \"sphere\"\nradius = 0.1\nposition = [0.0, 0.0, 0.0]\n",
//!     "room.toml",
//! )?;
//! let d = scene.distance(&Vector3::new(0.3, 0.0, 0.0));
//! assert!((d - 0.2).abs() < 1e-12);
//!
//! let bad = io::parse_demonstration("t,x\n0,0\n0.1,NaN\n0.2,1\n0.3,2\n", "demo.csv");
//! assert_eq!(bad.unwrap_err().to_string(),
//!     "demo.csv:3: column `x`: not a finite number: found `NaN`, expected a finite number");
//! # Ok::<(), clamp_api::Error>(())
//! ```
#![warn(missing_docs)]

pub mod body;
pub mod budget;
pub mod certificate;
pub mod demonstration;
pub mod error;
pub mod factor;
pub mod hermite;
pub mod io;
pub mod jacobian_check;
pub mod learner;
pub mod likelihood;
pub mod linalg;
pub mod noise;
pub mod prior;
pub mod registry;
pub mod scene;
pub mod sdf;
pub mod solver;
pub mod task_map;
pub mod trajectory;
pub mod weight;

pub use body::{Body, BodyContext, PointBody};
pub use demonstration::Demonstration;
pub use error::{Error, InputError, InputKind, Location, Result};
pub use factor::{ClearanceRows, ConstraintKind, Factor, FactorRole, FactorStructure, HingeRows};
pub use learner::{IncrementalLearner, LearnReport, Learned, PriorLearner, Regularisation};
pub use likelihood::{ClearanceChecks, EventContext, Likelihood};
pub use noise::NoiseModel;
pub use prior::{GaussMarkovPrior, Transition};
pub use scene::{Obstacle, Scene, Shape};
pub use sdf::SignedDistance;
pub use solver::{FactorGraph, MapSolver, Solution, SolveReport, Termination};
pub use task_map::TaskMap;
pub use trajectory::Trajectory;
pub use weight::{Weight, WeightContext, WeightFunction};

pub use nalgebra;
