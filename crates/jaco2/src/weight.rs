//! [`BodyHinge`]: the importance weight of a joint-space state from the smallest
//! clearance of any JACO2 body sphere (plugin `body-hinge`).

use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{Body, Error, InputKind, Location, Result, Weight, WeightContext, WeightFunction};
use nalgebra::Vector3;

use crate::body::ArmBody;
use crate::spheres::JACO2_SPHERES;

/// The hinge weight over the whole arm: for a joint-space state `[q1..q7, q̇...]`,
/// `c = max(0, ε − min_k (sdf(centre_k) − r_k))` over the JACO2 body spheres placed by
/// forward kinematics of `q`, and `w = exp(−c² / (2σ²))` (paper eq. 9 with the hinge of
/// the collision event, applied to every sphere rather than the end effector only).
/// The scene is the context's signed distance; the body is the JACO2 arm, since the
/// weight knows it. It weighs joint-space states only: when the context's body does not
/// read 7 coordinates (task-space demos, whose point body reads 3) or the state is
/// shorter than 7, it has no arm pose and gives a NaN weight and clearance, which the
/// weighing helpers of `clamp-weights` refuse as bad input naming the demo (it used to
/// give weight 1 with the empty-scene clearance, ignoring the scene).
#[derive(Debug, Clone)]
pub struct BodyHinge {
    body: ArmBody,
    epsilon: f64,
    sigma: f64,
}

/// Smallest width σ (m) whose square is a normal number: `√f64::MIN_POSITIVE`.
const MIN_SIGMA: f64 = clamp_api::linalg::MIN_SQUARABLE;

/// Largest safety distance or width (m) whose square is finite: `√f64::MAX`.
const MAX_LENGTH: f64 = clamp_api::linalg::MAX_SQUARABLE;

/// Why `value` is not a length of at least `min` (`0`, or [`MIN_SIGMA`] for a width)
/// whose square is finite.
fn length_problem(value: f64, min: f64) -> Option<String> {
    if !(value.is_finite() && value >= min && value <= MAX_LENGTH) {
        Some(format!(
            "found {value:e}, expected a finite length between {min:.3e} and {MAX_LENGTH:.3e} m \
             (its square must neither overflow nor underflow)"
        ))
    } else {
        None
    }
}

impl BodyHinge {
    /// The weight with safety distance `epsilon` (m, ≥ 0) and width `sigma` (m, > 0),
    /// both with finite squares, `sigma²` not below the smallest normal number (it
    /// divides: `σ = 1e-200` would make every weight NaN).
    pub fn new(epsilon: f64, sigma: f64) -> Result<Self> {
        for (name, value, min) in [("epsilon", epsilon, 0.0), ("sigma", sigma, MIN_SIGMA)] {
            if let Some(message) = length_problem(value, min) {
                return Err(Error::input(
                    "body-hinge",
                    Location::Field(name.into()),
                    InputKind::InvalidValue,
                    message,
                ));
            }
        }
        Ok(BodyHinge {
            body: ArmBody::jaco2(),
            epsilon,
            sigma,
        })
    }

    /// The smallest clearance `sdf(centre_k) − r_k` over the spheres for joints `q`.
    pub fn clearance(&self, q: &[f64], ctx: &WeightContext<'_>) -> f64 {
        let mut centres = [Vector3::zeros(); JACO2_SPHERES.len()];
        let centres = &mut centres[..self.body.sphere_count()];
        self.body.centres(q, centres, None);
        centres
            .iter()
            .enumerate()
            .map(|(k, c)| ctx.sdf.distance(c) - self.body.radius(k))
            .fold(f64::INFINITY, f64::min)
    }
}

impl WeightFunction for BodyHinge {
    fn weight(&self, state: &[f64], ctx: &WeightContext<'_>) -> Weight {
        let dof = self.body.position_dim();
        if state.len() < dof || ctx.body.position_dim() != dof {
            return Weight {
                clearance: f64::NAN,
                weight: f64::NAN,
            };
        }
        let clearance = self.clearance(&state[..dof], ctx);
        let c = (self.epsilon - clearance).max(0.0);
        Weight {
            clearance,
            weight: (-c * c / (2.0 * self.sigma * self.sigma)).exp(),
        }
    }
}

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "epsilon",
        ParamType::Float,
        ParamDefault::Float(0.3),
        "safety distance ε (m): clearances below it lower the weight",
    ),
    ParamSpec::new(
        "sigma",
        ParamType::Float,
        ParamDefault::Float(0.01),
        "width σ of the weight's fall-off (m)",
    ),
];

fn build(p: &Params) -> Result<Box<dyn WeightFunction>> {
    let (epsilon, sigma) = (p.non_negative("epsilon")?, p.positive("sigma")?);
    for (name, value, min) in [("epsilon", epsilon, 0.0), ("sigma", sigma, MIN_SIGMA)] {
        if let Some(message) = length_problem(value, min) {
            return Err(p.invalid(name, message));
        }
    }
    Ok(Box::new(BodyHinge::new(epsilon, sigma)?))
}

inventory::submit! {
    Plugin::new(
        "body-hinge",
        "hinge weight on the smallest clearance of any JACO2 body sphere (joint-space states q1..q7)",
        PARAMS,
        Builder::Weight(build),
    )
}
