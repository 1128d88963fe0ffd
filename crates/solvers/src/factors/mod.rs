//! Factors of the MAP problem: the prior's, the affine events' and the collision hinge.

mod hermite;
mod hinge;
mod linear;
mod prior;

pub use hermite::{hermite_position, hermite_weights};
pub use hinge::{HingeFactor, COLLISION_KIND};
pub use linear::{selection, LinearFactor};
pub use prior::{initial_factor, prior_factors, transition_factor, PRIOR_KIND};
