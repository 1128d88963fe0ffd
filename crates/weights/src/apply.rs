//! Weights of every state of a whole [`Trajectory`] or [`Demonstration`], and their
//! summary.

use clamp_api::{
    Body, Demonstration, Error, InputKind, Location, PointBody, Result, Scene, SignedDistance,
    Trajectory, Weight, WeightContext, WeightFunction,
};

/// Weights of the samples of a `d × n` column-major position block (`d` rows), checking
/// the body's dimension and finiteness first. `origin` names the data in errors.
fn weigh_columns(
    weight: &dyn WeightFunction,
    positions: &[f64],
    d: usize,
    sdf: &dyn SignedDistance,
    body: &dyn Body,
    origin: &str,
) -> Result<Vec<Weight>> {
    if body.position_dim() > d {
        return Err(Error::input(
            origin,
            Location::Whole,
            InputKind::DimensionMismatch,
            format!(
                "{d} position coordinates, but the body reads {}",
                body.position_dim()
            ),
        ));
    }
    if let Some(k) = positions.iter().position(|v| !v.is_finite()) {
        return Err(Error::input(
            origin,
            Location::Field(format!("positions[{}][{}]", k / d, k % d)),
            InputKind::NonFinite,
            "positions must be finite",
        ));
    }
    let ctx = WeightContext { sdf, body };
    Ok(positions
        .chunks_exact(d)
        .map(|p| weight.weight(p, &ctx))
        .collect())
}

/// Weights of every sample of a demonstration, with the signed distance `sdf` of the
/// room it was recorded in and the robot `body`. Only positions are read. Errors: a body
/// reading more coordinates than the demonstration has, or a non-finite position.
pub fn weigh_demonstration_with(
    weight: &dyn WeightFunction,
    demo: &Demonstration,
    sdf: &dyn SignedDistance,
    body: &dyn Body,
) -> Result<Vec<Weight>> {
    let d = demo.position_dim();
    weigh_columns(
        weight,
        demo.positions().as_slice(),
        d,
        sdf,
        body,
        demo.source(),
    )
}

/// Weights of every sample of a task-space demonstration recorded in `scene`: the body
/// is the position itself as a point ([`PointBody`] of radius 0).
pub fn weigh_demonstration(
    weight: &dyn WeightFunction,
    demo: &Demonstration,
    scene: &Scene,
) -> Result<Vec<Weight>> {
    let body = PointBody::new(demo.position_dim(), 0.0);
    weigh_demonstration_with(weight, demo, scene, &body)
}

/// Weights of every state of a trajectory, with a signed distance and a body. Each state
/// `[p; v]` is given to the weight function whole.
pub fn weigh_trajectory_with(
    weight: &dyn WeightFunction,
    trajectory: &Trajectory,
    sdf: &dyn SignedDistance,
    body: &dyn Body,
) -> Result<Vec<Weight>> {
    let d = trajectory.position_dim();
    if body.position_dim() > d {
        return Err(Error::input(
            "trajectory",
            Location::Whole,
            InputKind::DimensionMismatch,
            format!(
                "{d} position coordinates, but the body reads {}",
                body.position_dim()
            ),
        ));
    }
    let ctx = WeightContext { sdf, body };
    Ok((0..trajectory.len())
        .map(|i| weight.weight(trajectory.state(i), &ctx))
        .collect())
}

/// Weights of every state of a task-space trajectory in `scene` (point body, radius 0).
pub fn weigh_trajectory(
    weight: &dyn WeightFunction,
    trajectory: &Trajectory,
    scene: &Scene,
) -> Result<Vec<Weight>> {
    let body = PointBody::new(trajectory.position_dim(), 0.0);
    weigh_trajectory_with(weight, trajectory, scene, &body)
}

/// What the learner will make of one demonstration's weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WeightSummary {
    /// Number of states.
    pub count: usize,
    /// Mean weight.
    pub mean: f64,
    /// Fraction of states whose weight is below 0.5.
    pub below_half: f64,
    /// Smallest weight.
    pub min_weight: f64,
    /// Smallest clearance (m).
    pub min_clearance: f64,
}

impl WeightSummary {
    /// Summary of the weights of one demonstration (all zero counts for an empty slice).
    pub fn of(weights: &[Weight]) -> Self {
        let n = weights.len();
        let denom = n.max(1) as f64;
        WeightSummary {
            count: n,
            mean: weights.iter().map(|w| w.weight).sum::<f64>() / denom,
            below_half: weights.iter().filter(|w| w.weight < 0.5).count() as f64 / denom,
            min_weight: weights.iter().map(|w| w.weight).fold(1.0, f64::min),
            min_clearance: weights
                .iter()
                .map(|w| w.clearance)
                .fold(clamp_api::scene::FAR, f64::min),
        }
    }
}
