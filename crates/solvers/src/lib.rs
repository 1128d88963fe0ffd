//! # clamp-solvers
//!
//! Reproduction as MAP inference (paper eq. 3): the learned [`GaussMarkovPrior`] times the
//! likelihood of the events of a new room. This crate holds the factors of the prior
//! ([`factors`]), the event plugins `start`, `goal`, `via-point` and `collision-hinge`
//! ([`events`]), the problem ([`problem`]: assembly, [`problem::assemble`]; the default
//! initial guess, [`problem::initial::conditional_mean`]; the arm's assembly), the linear
//! algebra of a step ([`linear`]), the two MAP solvers, `gauss-newton` ([`GaussNewton`],
//! sparse Cholesky in faer) and `clarabel-sqp` ([`ClarabelSqp`]), and coarse-to-fine
//! solves of either ([`problem::coarse::solve`]: a coarser grid of the same
//! problem first, the default for grids of 200 steps and more).
//!
//! ```
//! use std::sync::Arc;
//! use clamp_api::{GaussMarkovPrior, MapSolver, PointBody, Scene, Transition};
//! use clamp_api::registry::{PluginSpec, Registry};
//! use clamp_api::nalgebra::{DMatrix, DVector};
//!
//! // A 1-D constant-velocity prior over 11 states.
//! let dt = 0.1;
//! let phi = DMatrix::from_row_slice(2, 2, &[1.0, dt, 0.0, 1.0]);
//! let tr = Transition { phi, u: DVector::zeros(2), q: DMatrix::identity(2, 2) * 1e-3 };
//! let prior = GaussMarkovPrior::new("prior", vec!["x".into()],
//!     (0..=10).map(|i| i as f64 * dt).collect(), DVector::zeros(2),
//!     DMatrix::identity(2, 2), vec![tr; 10])?;
//! let registry = Registry::global()?;
//! let goal = registry.likelihood(&PluginSpec::parse_word("goal:position=1", "--goal")?)?;
//! let graph = clamp_solvers::problem::assemble(&prior, Arc::new(Scene::empty()),
//!     Arc::new(PointBody::new(1, 0.0)), &[goal])?;
//! let initial = clamp_solvers::problem::initial::conditional_mean(&graph)?;
//! let solver = registry.solver(&PluginSpec::named("gauss-newton", "--solver"))?;
//! let solution = solver.solve(&graph, &initial)?;
//! assert!(solution.report.converged);
//! assert!((solution.states[(0, 10)] - 1.0).abs() < 1e-3);
//! # Ok::<(), clamp_api::Error>(())
//! ```
#![warn(missing_docs)]

pub mod assess;
mod check;
mod damping;
pub mod events;
pub mod factors;
pub mod gauss_newton;
pub mod hold;
pub mod linear;
pub mod linearize;
pub mod memory;
pub mod problem;
pub mod refine;
pub mod sigma;
pub mod sqp;

pub use clamp_api::GaussMarkovPrior;
pub use gauss_newton::{Acceleration, Damping, GaussNewton, GaussNewtonParams};
pub use problem::coarse::{CoarseGrid, CoarseStage, Coarsening, Staged, StagedReport};
pub use sqp::{ClarabelSqp, Curvature, Endpoints, SqpParams, WarmStart};
