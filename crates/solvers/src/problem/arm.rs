//! Whole-arm problem assembly: joint states `[q; q̇]` (`D = 2n`), the learned task-space
//! prior acting through the body's [`TaskMap`](clamp_api::TaskMap) (end-effector
//! position `fk(q)` and velocity `J(q) q̇`, with the full derivative), GPMP2's
//! constant-velocity Gaussian-process prior in joint space, a joint-limit hinge at every
//! state, and the events in joint space: `start` and `goal` take a configuration (`n`
//! values) or an end-effector position (the map's task dimension), `collision-hinge`
//! covers every body sphere at every state and on the joint-space Hermite curves.

use std::sync::Arc;

use clamp_api::{
    Body, Error, EventContext, Factor, FactorGraph, GaussMarkovPrior, InputKind, Likelihood,
    Location, Result, SignedDistance,
};
use serde::{Deserialize, Serialize};

use super::{finish, require_prior_problem};
use crate::factors::{gp_prior_factor, mapped_prior_factors, JointLimitFactor};
use crate::sigma::sigma_problem;

/// Settings of [`assemble_arm`]; defaults in the field docs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ArmParams {
    /// Power spectral density `Q_c` of the joint-space GP prior, the same for every joint
    /// (rad²/s³, > 0): smaller keeps the joint accelerations smaller. Default `1`.
    pub qc: f64,
    /// Margin ε of the joint-limit hinge (rad, ≥ 0): positions are kept within
    /// `lower + ε ..= upper − ε` at the states, so that the curve between them stays
    /// within the limits. Default `0.01`.
    pub limit_epsilon: f64,
    /// Standard deviation of the joint-limit hinge (rad, and rad/s for the velocity
    /// hinge; > 0). Default `1e-2`: with the margins, stiff enough to hold the limits and
    /// soft enough for Gauss-Newton to converge in few iterations.
    pub limit_sigma: f64,
    /// Also hinge the joint velocities at their limits. Default `true`.
    pub velocity_limits: bool,
    /// Share of each velocity limit the velocity hinge keeps free (in `0 ..< 1`): the
    /// hinge holds `|q̇| ≤ (1 − margin) · limit` at the states, so that the curve between
    /// them stays within the limit. Default `0.1`.
    pub velocity_margin: f64,
}

impl Default for ArmParams {
    fn default() -> Self {
        ArmParams {
            qc: 1.0,
            limit_epsilon: 0.01,
            limit_sigma: 1e-2,
            velocity_limits: true,
            velocity_margin: 0.1,
        }
    }
}

impl ArmParams {
    /// Refuse values outside the documented ranges: `qc` a normal positive number (it
    /// is inverted), `limit_epsilon` finite ≥ 0, `limit_sigma` a standard deviation
    /// whose square is normal and finite ([`crate::sigma`]).
    pub fn validate(&self) -> Result<()> {
        let bad = |name: &str, msg: String| {
            Err(Error::input(
                "arm parameters",
                Location::Field(name.into()),
                InputKind::InvalidValue,
                msg,
            ))
        };
        let range = "expected a finite value in the documented range";
        if !(self.qc.is_finite() && self.qc >= f64::MIN_POSITIVE) {
            return bad("qc", format!("found {:e}, {range} (> 0, normal)", self.qc));
        }
        if !(self.limit_epsilon.is_finite() && self.limit_epsilon >= 0.0) {
            return bad(
                "limit_epsilon",
                format!("found {}, {range}", self.limit_epsilon),
            );
        }
        if !(self.velocity_margin >= 0.0 && self.velocity_margin < 1.0) {
            return bad(
                "velocity_margin",
                format!(
                    "found {}, expected a share in 0 ..< 1",
                    self.velocity_margin
                ),
            );
        }
        if let Some(msg) = sigma_problem(self.limit_sigma) {
            return bad("limit_sigma", msg);
        }
        Ok(())
    }
}

/// The joints of an arm, one entry each, base to tip.
#[derive(Debug, Clone, PartialEq)]
pub struct Joints {
    /// Coordinate names (`q1..qn`): the position names of the joint-space trajectory.
    pub names: Vec<String>,
    /// Lower position limits (rad; `-∞` for none).
    pub lower: Vec<f64>,
    /// Upper position limits (rad; `+∞` for none).
    pub upper: Vec<f64>,
    /// Velocity limits (rad/s; `+∞` for none).
    pub velocity: Vec<f64>,
}

fn body_error(msg: String) -> Error {
    Error::input("body", Location::Whole, InputKind::DimensionMismatch, msg)
}

/// The MAP problem of reproducing the task-space `prior` with the whole arm `body` (whose
/// [`Body::task_map`] maps its joint states to the prior's task states) under `events`,
/// in a scene with signed distance `sdf`. Factors, in order: the prior through the task
/// map (kind `prior`), the GP prior between consecutive states (`gp-prior`), the
/// joint-limit hinge at every state (`joint-limit`), then the events'.
pub fn assemble_arm(
    prior: &GaussMarkovPrior,
    sdf: Arc<dyn SignedDistance>,
    body: Arc<dyn Body>,
    joints: &Joints,
    events: &[Box<dyn Likelihood>],
    params: &ArmParams,
) -> Result<FactorGraph> {
    params.validate()?;
    let map = body.task_map().ok_or_else(|| {
        body_error("the body has no task map: whole-arm reproduction needs a robot body".into())
    })?;
    let n = joints.names.len();
    if map.task_position_dim() != prior.position_dim() {
        return Err(body_error(format!(
            "the robot's task space has {} coordinates, the prior has {}",
            map.task_position_dim(),
            prior.position_dim()
        )));
    }
    let lens = [
        joints.lower.len(),
        joints.upper.len(),
        joints.velocity.len(),
    ];
    if map.joint_position_dim() != n || body.position_dim() != n || lens.iter().any(|&l| l != n) {
        return Err(body_error(format!(
            "joint counts disagree: {n} names, limits {lens:?}, task map {}, body {}",
            map.joint_position_dim(),
            body.position_dim()
        )));
    }
    let eps = params.limit_epsilon;
    if let Some(k) = (0..n).find(|&k| {
        (joints.lower[k] + eps)
            .partial_cmp(&(joints.upper[k] - eps))
            .is_none_or(|o| o.is_gt())
    }) {
        return Err(Error::input(
            "arm parameters",
            Location::Field("limit_epsilon".into()),
            InputKind::InvalidValue,
            format!(
                "joint `{}`: limits {} ..= {} leave no room for a margin of {eps} rad",
                joints.names[k], joints.lower[k], joints.upper[k]
            ),
        ));
    }
    require_prior_problem(prior, 2 * n)?;
    let times = prior.times();
    let mut factors = mapped_prior_factors(prior, &map)?;
    let qc = vec![params.qc; n];
    for i in 0..prior.steps() {
        factors.push(Box::new(gp_prior_factor(i, times[i + 1] - times[i], &qc)?));
    }
    for i in 0..times.len() {
        let mut f = JointLimitFactor::new(
            i,
            joints.lower.clone(),
            joints.upper.clone(),
            eps,
            params.limit_sigma,
        );
        if params.velocity_limits {
            let keep = 1.0 - params.velocity_margin;
            f = f.with_velocity(joints.velocity.iter().map(|v| v * keep).collect(), 0.0);
        }
        factors.push(Box::new(f) as Box<dyn Factor>);
    }
    let ctx = EventContext {
        times,
        names: &joints.names,
        state_dim: 2 * n,
        sdf,
        body,
    };
    for e in events {
        factors.extend(e.factors(&ctx)?);
    }
    finish(factors, times.len(), 2 * n)
}
