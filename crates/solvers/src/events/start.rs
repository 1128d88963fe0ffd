//! The `start` event: the first state's position (and optionally velocity) is measured
//! with standard deviation `sigma`. A constrained solver may hold it exactly.

use clamp_api::registry::{
    Builder, ParamDefault, ParamSpec, ParamType, ParamValue, Params, Plugin,
};
use clamp_api::{EventContext, Factor, Likelihood, NoiseModel, Result};
use nalgebra::{DMatrix, DVector};

use super::common::{check_dim, check_outside, check_scaled, sigma};
use super::target::{Space, Target, SPACE_CHOICES};
use super::task_endpoint::task_endpoint;
use crate::factors::{selection, LinearFactor};

/// Kind name of the start factor.
pub const START_KIND: &str = "start";

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "position",
        ParamType::FloatList,
        ParamDefault::Required,
        "start position, one value per coordinate of its space (m or rad)",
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
    ParamSpec::new(
        "space",
        ParamType::Choice(SPACE_CHOICES),
        ParamDefault::Str("auto"),
        "the position's coordinates: state (a point's x;y;z, an arm's joint angles), task (an arm's end effector x;y;z), auto (task when the body is an arm and the length is its task dimension, not its joint count)",
    ),
];

/// The start event: `‖[p_0; v_0] − [p; v]‖² / σ²` (velocity part only when given).
pub struct StartEvent {
    params: Params,
    space: Space,
    position: Vec<f64>,
    velocity: Option<Vec<f64>>,
    sigma: f64,
}

/// The `start` plugin's declaration.
const PLUGIN: Plugin = Plugin::new(
    "start",
    "start state: position (and optionally velocity) with standard deviation sigma",
    PARAMS,
    Builder::Likelihood(build),
);

impl StartEvent {
    /// The start at `target` with the default `sigma`, no velocity; errors name `origin`
    /// and the fields under `prefix` (`variant[0].case[1].start`).
    pub fn at(target: &Target, origin: &str, prefix: &str) -> Result<Self> {
        Self::from_params(&Params::from_values(
            &PLUGIN,
            &target.values(),
            origin,
            prefix,
        )?)
    }

    /// The start at `target` with `velocity` (in the target's space) and standard
    /// deviation `sigma`; errors as [`StartEvent::at`].
    pub fn new(
        target: &Target,
        velocity: Option<&[f64]>,
        sigma: f64,
        origin: &str,
        prefix: &str,
    ) -> Result<Self> {
        let mut values = target.values().to_vec();
        values.push(("sigma", ParamValue::Float(sigma)));
        if let Some(v) = velocity {
            values.push(("velocity", ParamValue::FloatList(v.to_vec())));
        }
        Self::from_params(&Params::from_values(&PLUGIN, &values, origin, prefix)?)
    }

    /// The event's checked parameters (for the word that says what was used).
    pub fn params(&self) -> &Params {
        &self.params
    }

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
            space: params.choice("space")?,
            position,
            velocity,
            sigma,
        })
    }
}

fn build(params: &Params) -> Result<Box<dyn Likelihood>> {
    Ok(Box::new(StartEvent::from_params(params)?))
}

inventory::submit! { PLUGIN }

impl Likelihood for StartEvent {
    fn factors(&self, ctx: &EventContext<'_>) -> Result<Vec<Box<dyn Factor>>> {
        let d = ctx.names.len();
        if let Some(f) = task_endpoint(
            &self.params,
            self.space,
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
