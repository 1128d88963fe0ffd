//! What a reproduction can be taken at its word for, independent of the solver that made
//! it: the certified clearance of its continuous path ([`certify_clearance`]), its motion
//! against limits ([`check_motion`]), and the verdict on both with the events' residuals
//! ([`Assessment`]): `valid`, or `invalid` with every reason.

mod clearance;
mod motion;
mod verdict;

pub use clearance::{
    certify_clearance, certify_clearance_per_obstacle, clearance_below, ClearanceCertificate,
    ClosestPoint, DEFAULT_TOLERANCE,
};
pub use motion::{check_motion, CoordinateMotion, Limits, MotionCheck};
pub use verdict::{Assessment, EventResidual, Reason, Thresholds, Verdict};
