//! [`WeightFunction`]: the importance weight of a demonstration state (paper §V).

use crate::body::Body;
use crate::sdf::SignedDistance;

/// What a weight function may look at besides the state: the scene the demonstration was
/// recorded in and the robot body.
#[derive(Clone, Copy)]
pub struct WeightContext<'a> {
    /// Signed distance of the scene the demonstration was recorded in.
    pub sdf: &'a dyn SignedDistance,
    /// The body whose spheres the state places (task space: the end effector point).
    pub body: &'a dyn Body,
}

/// The weight of one state and the clearance it was computed from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weight {
    /// Clearance used (signed distance minus sphere radius, smallest over the spheres the
    /// function considers), m.
    pub clearance: f64,
    /// Importance weight in `[0, 1]`.
    pub weight: f64,
}

/// An importance weighting function `w(x)` (paper eq. 9): small for states that an obstacle
/// of the demonstration room probably pushed off the skill.
pub trait WeightFunction: Send + Sync {
    /// Weight of the state `x = [p; v]` given its context.
    fn weight(&self, state: &[f64], ctx: &WeightContext<'_>) -> Weight;
}
