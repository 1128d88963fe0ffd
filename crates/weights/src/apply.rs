//! Weights of every state of a whole [`Trajectory`] or [`Demonstration`], and their
//! summary.

use clamp_api::{
    Body, Demonstration, Error, InputKind, Location, PointBody, Result, Scene, SignedDistance,
    Trajectory, Weight, WeightContext, WeightFunction,
};

/// Refuse a body that reads more coordinates than the data has (`d`).
fn check_body(body: &dyn Body, d: usize, origin: &str) -> Result<()> {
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
    Ok(())
}

/// Refuse a weight that is not a number in `[0, 1]` (a NaN, say), naming `origin` and
/// the state: whatever a weight function computes, no such weight reaches a learner.
fn check_weights(weights: Vec<Weight>, times: &[f64], origin: &str) -> Result<Vec<Weight>> {
    match weights
        .iter()
        .position(|w| !(0.0..=1.0).contains(&w.weight))
    {
        None => Ok(weights),
        Some(i) => Err(Error::input(
            origin,
            Location::Field(format!("states[{i}]")),
            InputKind::InvalidValue,
            format!(
                "the weight function gave {} at state {i} (t = {}, clearance {}); expected a \
                 weight in [0, 1]: the function cannot weigh this state (a weight for \
                 another kind of demonstration, e.g. `body-hinge` on task-space demos?)",
                weights[i].weight, times[i], weights[i].clearance
            ),
        )),
    }
}

/// Weights of the samples of a `d × n` column-major position block (`d` rows) at
/// `times`, checking the body's dimension and finiteness first and every weight after.
/// `origin` names the data in errors.
fn weigh_columns(
    weight: &dyn WeightFunction,
    positions: &[f64],
    d: usize,
    times: &[f64],
    ctx: &WeightContext<'_>,
    origin: &str,
) -> Result<Vec<Weight>> {
    check_body(ctx.body, d, origin)?;
    if let Some(k) = positions.iter().position(|v| !v.is_finite()) {
        return Err(Error::input(
            origin,
            Location::Field(format!("positions[{}][{}]", k / d, k % d)),
            InputKind::NonFinite,
            "positions must be finite",
        ));
    }
    let weights = positions
        .chunks_exact(d)
        .map(|p| weight.weight(p, ctx))
        .collect();
    check_weights(weights, times, origin)
}

/// Weights of every sample of a demonstration, with the signed distance `sdf` of the
/// room it was recorded in and the robot `body`. Only positions are read. Errors: a body
/// reading more coordinates than the demonstration has, a non-finite position, or a
/// weight that is not in `[0, 1]`, each naming the demonstration.
pub fn weigh_demonstration_with(
    weight: &dyn WeightFunction,
    demo: &Demonstration,
    sdf: &dyn SignedDistance,
    body: &dyn Body,
) -> Result<Vec<Weight>> {
    weigh_columns(
        weight,
        demo.positions().as_slice(),
        demo.position_dim(),
        demo.times(),
        &WeightContext { sdf, body },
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

/// Weights of every state of a trajectory that came from `origin` (the demonstration's
/// file, named in errors), with a signed distance and a body. Each state `[p; v]` is
/// given to the weight function whole. Errors: a body reading more coordinates than the
/// trajectory has, or a weight that is not in `[0, 1]` (naming the state).
pub fn weigh_trajectory_from(
    weight: &dyn WeightFunction,
    trajectory: &Trajectory,
    origin: &str,
    sdf: &dyn SignedDistance,
    body: &dyn Body,
) -> Result<Vec<Weight>> {
    check_body(body, trajectory.position_dim(), origin)?;
    let ctx = WeightContext { sdf, body };
    let weights = (0..trajectory.len())
        .map(|i| weight.weight(trajectory.state(i), &ctx))
        .collect();
    check_weights(weights, trajectory.times(), origin)
}

/// The weight of every state of every preprocessed demo as `clamp learn` weighs them:
/// `trajectories[k]` is `demos[k]` preprocessed (its file named in errors), the position a
/// point of radius 0 in `scene`. One vector of weights per demo.
pub fn weigh_preprocessed(
    weight: &dyn WeightFunction,
    demos: &[Demonstration],
    trajectories: &[Trajectory],
    scene: &Scene,
) -> Result<Vec<Vec<f64>>> {
    trajectories
        .iter()
        .zip(demos)
        .map(|(t, demo)| {
            let body = PointBody::new(t.position_dim(), 0.0);
            Ok(
                weigh_trajectory_from(weight, t, demo.source(), scene, &body)?
                    .iter()
                    .map(|w| w.weight)
                    .collect(),
            )
        })
        .collect()
}

/// [`weigh_trajectory_from`] with the origin `trajectory`.
pub fn weigh_trajectory_with(
    weight: &dyn WeightFunction,
    trajectory: &Trajectory,
    sdf: &dyn SignedDistance,
    body: &dyn Body,
) -> Result<Vec<Weight>> {
    weigh_trajectory_from(weight, trajectory, "trajectory", sdf, body)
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
