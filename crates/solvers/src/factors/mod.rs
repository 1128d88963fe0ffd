//! Factors of the MAP problem: the prior's, the affine events' and the collision hinge;
//! for whole-arm problems also the prior through a task map, the joint-space GP prior and
//! the joint-limit hinge.

mod gp_prior;
mod hinge;
mod joint_limit;
mod linear;
mod map_cache;
mod mapped;
mod prior;

pub use clamp_api::hermite::{hermite_position, hermite_weights};
pub use gp_prior::{gp_phi, gp_prior_factor, gp_q, GP_PRIOR_KIND};
pub use hinge::{HingeFactor, COLLISION_KIND};
pub use joint_limit::{JointLimitFactor, JOINT_LIMIT_KIND};
pub use linear::{selection, LinearFactor};
pub use map_cache::MapCache;
pub use mapped::{mapped_prior_factors, MappedFactor};
pub use prior::{initial_factor, prior_factors, transition_factor, PRIOR_KIND};
