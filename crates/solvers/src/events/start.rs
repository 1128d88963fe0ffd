//! The `start` event: the first state's position (and optionally velocity) is measured
//! with standard deviation `sigma`. A constrained solver may hold it exactly.

use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{EventContext, Factor, Likelihood, NoiseModel, Result};
use nalgebra::{DMatrix, DVector};

use super::common::{check_dim, check_outside, check_scaled, sigma};
use super::task_endpoint::task_endpoint;
use crate::factors::{selection, LinearFactor};

/// Kind name of the start factor.
pub const START_KIND: &str = "start";

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "position",
        ParamType::FloatList,
        ParamDefault::Required,
        "start position, one value per coordinate (m or rad); with a robot body also an end-effector position x;y;z",
    ),
    ParamSpec::new(
        "velocity",
        ParamType::FloatList,
        ParamDefault::Unset,
        "start velocity, one value per coordinate; unset: velocity left to the prior",
    ),
    ParamSpec::new(
        "sigma",
        ParamType::Float,
        ParamDefault::Float(1e-3),
        "standard deviation of the measurement (> 0)",
    ),
];

/// The start event: `‖[p_0; v_0] − [p; v]‖² / σ²` (velocity part only when given).
pub struct StartEvent {
    params: Params,
    position: Vec<f64>,
    velocity: Option<Vec<f64>>,
    sigma: f64,
}

impl StartEvent {
    /// Build from checked parameters.
    /// `sigma` must square to a normal, finite number, and the position and velocity
    /// divided by it too ([`crate::sigma`]).
    pub fn from_params(params: &Params) -> Result<Self> {
        let sigma = sigma(params, "sigma")?;
        let position = params.list("position")?.to_vec();
        let velocity = params.opt_list("velocity")?.map(<[f64]>::to_vec);
        check_scaled(params, "position", &position, sigma)?;
        check_scaled(
            params,
            "velocity",
            velocity.as_deref().unwrap_or(&[]),
            sigma,
        )?;
        Ok(StartEvent {
            params: params.clone(),
            position,
            velocity,
            sigma,
        })
    }
}

fn build(params: &Params) -> Result<Box<dyn Likelihood>> {
    Ok(Box::new(StartEvent::from_params(params)?))
}

inventory::submit! {
    Plugin::new(
        "start",
        "start state: position (and optionally velocity) with standard deviation sigma",
        PARAMS,
        Builder::Likelihood(build),
    )
}

impl Likelihood for StartEvent {
    fn factors(&self, ctx: &EventContext<'_>) -> Result<Vec<Box<dyn Factor>>> {
        let d = ctx.names.len();
        if let Some(f) = task_endpoint(
            &self.params,
            START_KIND,
            0,
            &self.position,
            self.velocity.as_deref(),
            "velocity",
            self.sigma,
            ctx,
        )? {
            return Ok(vec![f]);
        }
        check_dim(&self.params, "position", self.position.len(), d)?;
        check_outside(&self.params, "position", &self.position, ctx)?;
        let (a, b) = match &self.velocity {
            Some(v) => {
                check_dim(&self.params, "velocity", v.len(), d)?;
                let mut b = self.position.clone();
                b.extend_from_slice(v);
                (DMatrix::identity(2 * d, 2 * d), b)
            }
            None => (selection(d, 0, 2 * d), self.position.clone()),
        };
        let f = LinearFactor::new(
            START_KIND,
            vec![0],
            vec![a],
            DVector::from_vec(b),
            NoiseModel::isotropic(self.sigma),
        )
        .equality();
        Ok(vec![Box::new(f)])
    }
}
