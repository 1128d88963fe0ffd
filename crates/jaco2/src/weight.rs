//! [`BodyHinge`]: the importance weight of a joint-space state from the smallest
//! clearance of any JACO2 body sphere (plugin `body-hinge`).

use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{scene, Body, Result, Weight, WeightContext, WeightFunction};
use nalgebra::Vector3;

use crate::body::ArmBody;
use crate::spheres::JACO2_SPHERES;

/// The hinge weight over the whole arm: for a joint-space state `[q1..q7, q̇...]`,
/// `c = max(0, ε − min_k (sdf(centre_k) − r_k))` over the JACO2 body spheres placed by
/// forward kinematics of `q`, and `w = exp(−c² / (2σ²))` (paper eq. 9 with the hinge of
/// the collision event, applied to every sphere rather than the end effector only).
/// The scene is the context's signed distance; the body is the JACO2 arm, since the
/// weight knows it. A state shorter than 7 has no arm pose and gets weight 1, with the
/// empty-scene clearance [`scene::FAR`].
#[derive(Debug, Clone)]
pub struct BodyHinge {
    body: ArmBody,
    epsilon: f64,
    sigma: f64,
}

impl BodyHinge {
    /// The weight with safety distance `epsilon` (m, ≥ 0) and width `sigma` (m, > 0).
    pub fn new(epsilon: f64, sigma: f64) -> Self {
        BodyHinge {
            body: ArmBody::jaco2(),
            epsilon,
            sigma,
        }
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
        if state.len() < dof {
            return Weight {
                clearance: scene::FAR,
                weight: 1.0,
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
    Ok(Box::new(BodyHinge::new(
        p.non_negative("epsilon")?,
        p.positive("sigma")?,
    )))
}

inventory::submit! {
    Plugin::new(
        "body-hinge",
        "hinge weight on the smallest clearance of any JACO2 body sphere (joint-space states q1..q7)",
        PARAMS,
        Builder::Weight(build),
    )
}
