//! The event likelihood plugins: `start`, `goal`, `via-point`, `collision-hinge`.

mod collision_hinge;
mod common;
mod goal;
mod start;
mod target;
mod task_endpoint;
mod via_point;

pub use collision_hinge::CollisionHingeEvent;
pub use common::{check_dim, check_outside, check_scaled, param_error, sigma};
pub use goal::{GoalEvent, GOAL_KIND};
pub use start::{StartEvent, START_KIND};
pub use target::{Space, Target, SPACE_CHOICES};
pub use task_endpoint::task_endpoint;
pub use via_point::{ViaPointEvent, VIA_POINT_KIND};
