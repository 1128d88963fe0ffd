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

    /// For an event that keeps the body clear of obstacles (a collision hinge): how it
    /// checks the clearance at chosen points of the path, so that a solve can add checks
    /// where the certified clearance of the continuous path falls below the event's
    /// margin between the points it checks already. The default, `None`, is an event
    /// that has nothing to do with clearance.
    fn clearance_checks(&self) -> Option<&dyn ClearanceChecks> {
        None
    }
}

/// The clearance checks of an event that keeps the body clear of obstacles
/// ([`Likelihood::clearance_checks`]).
pub trait ClearanceChecks: Send + Sync {
    /// The clearance the event wants (m): its checks act where the clearance is below it.
    fn margin(&self) -> f64;

    /// The fractions `s ∈ (0, 1)` of every interval the event checks already, besides
    /// the states themselves (empty: only the states).
    fn checked_fractions(&self) -> Vec<f64>;

    /// The factors that check the clearance of every body sphere at `points` of the
    /// path, each `(interval, fraction)`: the fraction `s ∈ (0, 1)` of the cubic Hermite
    /// curve from state `interval` to `interval + 1`.
    fn factors_at(
        &self,
        ctx: &EventContext<'_>,
        points: &[(usize, f64)],
    ) -> Result<Vec<Box<dyn Factor>>>;
}
