//! The `goal` event: the last state's position (and optionally a zero final velocity) is
//! measured with standard deviation `sigma`. A constrained solver may hold it exactly.

use clamp_api::registry::{
    Builder, ParamDefault, ParamSpec, ParamType, ParamValue, Params, Plugin,
};
use clamp_api::{EventContext, Factor, Likelihood, NoiseModel, Result};
use nalgebra::{DMatrix, DVector};

use super::common::{check_dim, check_outside, check_scaled, sigma};
use super::target::{Space, Target, SPACE_CHOICES};
use super::task_endpoint::task_endpoint;
use crate::factors::{selection, LinearFactor};

/// Kind name of the goal factor.
pub const GOAL_KIND: &str = "goal";

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "position",
        ParamType::FloatList,
        ParamDefault::Required,
        "goal position, one value per coordinate of its space (m or rad)",
    ),
    ParamSpec::new(
        "zero_velocity",
        ParamType::Bool,
        ParamDefault::Bool(false),
        "also ask for zero velocity at the goal",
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

/// The goal event: `‖p_N − p‖² / σ²`, plus `‖v_N‖² / σ²` with `zero_velocity`.
pub struct GoalEvent {
    params: Params,
    space: Space,
    position: Vec<f64>,
    zero_velocity: bool,
    sigma: f64,
}

/// The `goal` plugin's declaration.
const PLUGIN: Plugin = Plugin::new(
    "goal",
    "goal position (optionally with zero final velocity) with standard deviation sigma",
    PARAMS,
    Builder::Likelihood(build),
);

impl GoalEvent {
    /// The goal at `target` with the default `sigma`, the final velocity left to the
    /// prior; errors name `origin` and the fields under `prefix`.
    pub fn at(target: &Target, origin: &str, prefix: &str) -> Result<Self> {
        Self::from_params(&Params::from_values(
            &PLUGIN,
            &target.values(),
            origin,
            prefix,
        )?)
    }

    /// The goal at `target`, also at rest when `zero_velocity`, with standard deviation
    /// `sigma`; errors as [`GoalEvent::at`].
    pub fn new(
        target: &Target,
        zero_velocity: bool,
        sigma: f64,
        origin: &str,
        prefix: &str,
    ) -> Result<Self> {
        let mut values = target.values().to_vec();
        values.push(("sigma", ParamValue::Float(sigma)));
        values.push(("zero_velocity", ParamValue::Bool(zero_velocity)));
        Self::from_params(&Params::from_values(&PLUGIN, &values, origin, prefix)?)
    }

    /// The event's checked parameters (for the word that says what was used).
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Build from checked parameters.
    /// `sigma` must square to a normal, finite number, and the position divided by it
    /// too ([`crate::sigma`]).
    pub fn from_params(params: &Params) -> Result<Self> {
        let sigma = sigma(params, "sigma")?;
        let position = params.list("position")?.to_vec();
        check_scaled(params, "position", &position, sigma)?;
        Ok(GoalEvent {
            params: params.clone(),
            space: params.choice("space")?,
            position,
            zero_velocity: params.bool("zero_velocity")?,
            sigma,
        })
    }
}

fn build(params: &Params) -> Result<Box<dyn Likelihood>> {
    Ok(Box::new(GoalEvent::from_params(params)?))
}

inventory::submit! { PLUGIN }

impl Likelihood for GoalEvent {
    fn factors(&self, ctx: &EventContext<'_>) -> Result<Vec<Box<dyn Factor>>> {
        let d = ctx.names.len();
        let rest = self.zero_velocity.then(|| vec![0.0; self.position.len()]);
        if let Some(f) = task_endpoint(
            &self.params,
            self.space,
            GOAL_KIND,
            ctx.times.len() - 1,
            &self.position,
            rest.as_deref(),
            "zero_velocity",
            self.sigma,
            ctx,
        )? {
            return Ok(vec![f]);
        }
        check_dim(&self.params, "position", self.position.len(), d)?;
        check_outside(&self.params, "position", &self.position, ctx)?;
        let last = ctx.times.len() - 1;
        let (a, b) = if self.zero_velocity {
            let mut b = self.position.clone();
            b.resize(2 * d, 0.0);
            (DMatrix::identity(2 * d, 2 * d), b)
        } else {
            (selection(d, 0, 2 * d), self.position.clone())
        };
        let f = LinearFactor::new(
            GOAL_KIND,
            vec![last],
            vec![a],
            DVector::from_vec(b),
            NoiseModel::isotropic(self.sigma),
        )
        .equality();
        Ok(vec![Box::new(f)])
    }
}
