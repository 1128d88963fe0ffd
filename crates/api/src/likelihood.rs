//! [`Likelihood`]: an event of the reproduction scenario (paper eq. 2), which yields
//! factors for the MAP problem.

use std::sync::Arc;

use crate::body::Body;
use crate::error::Result;
use crate::factor::Factor;
use crate::sdf::SignedDistance;

/// What an event may look at when it makes its factors.
#[derive(Clone)]
pub struct EventContext<'a> {
    /// Times `t_0..t_N` of the prior's grid.
    pub times: &'a [f64],
    /// Position coordinate names `d`.
    pub names: &'a [String],
    /// State dimension `D = 2d`.
    pub state_dim: usize,
    /// Signed distance of the reproduction scene.
    pub sdf: Arc<dyn SignedDistance>,
    /// The body whose spheres the state places.
    pub body: Arc<dyn Body>,
}

/// An event likelihood `p(e | x) ∝ exp(−½‖h(x; e)‖²_Σ)`: start, goal, via-point, collision,
/// or one of a downstream crate's.
pub trait Likelihood: Send + Sync {
    /// The factors of this event on the given grid, scene and body. Bad event data (a time
    /// outside the grid, a position of the wrong dimension) is an `Err`.
    fn factors(&self, ctx: &EventContext<'_>) -> Result<Vec<Box<dyn Factor>>>;
}
