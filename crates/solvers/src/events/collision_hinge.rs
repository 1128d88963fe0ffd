//! The `collision-hinge` event: `h = max(0, ε − (sdf(c) − r))` with standard deviation
//! `sigma` for every sphere `(c, r)` of the [`Body`](clamp_api::Body) of the context, at
//! every state, and at `checks_between` equally spaced points of the cubic Hermite curve
//! between consecutive states, so a thin obstacle cannot be jumped over. The sphere
//! radius is the body's (the task-space point body has radius 0 unless told otherwise).

use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{ClearanceChecks, EventContext, Factor, InputKind, Likelihood, Location, Result};

use super::common::{check_scaled, param_error, sigma};
use crate::factors::HingeFactor;
use crate::memory::problem_bytes;
use clamp_api::budget::{f64s, require};

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "epsilon",
        ParamType::Float,
        ParamDefault::Float(0.05),
        "safety distance ε (m, ≥ 0): the hinge is active where clearance < ε",
    ),
    ParamSpec::new(
        "sigma",
        ParamType::Float,
        ParamDefault::Float(0.01),
        "standard deviation σ_obs of the hinge (m, > 0); smaller pushes harder",
    ),
    ParamSpec::new(
        "checks_between",
        ParamType::Int,
        ParamDefault::Int(0),
        "extra checks on the Hermite curve between consecutive states (≥ 0)",
    ),
];

/// The collision hinge event.
pub struct CollisionHingeEvent {
    epsilon: f64,
    sigma: f64,
    checks_between: usize,
    params: Params,
}

impl CollisionHingeEvent {
    /// Build from checked parameters.
    /// `sigma` must square to a normal, finite number, and `epsilon` divided by it too
    /// ([`crate::sigma`]).
    pub fn from_params(params: &Params) -> Result<Self> {
        let sigma = sigma(params, "sigma")?;
        let epsilon = params.non_negative("epsilon")?;
        check_scaled(params, "epsilon", &[epsilon], sigma)?;
        Ok(CollisionHingeEvent {
            epsilon,
            sigma,
            checks_between: params.usize("checks_between")?,
            params: params.clone(),
        })
    }
}

fn build(params: &Params) -> Result<Box<dyn Likelihood>> {
    Ok(Box::new(CollisionHingeEvent::from_params(params)?))
}

inventory::submit! {
    Plugin::new(
        "collision-hinge",
        "hinge max(0, ε − (sdf − r)) on every body sphere at every state and between states",
        PARAMS,
        Builder::Likelihood(build),
    )
}

impl CollisionHingeEvent {
    /// The body must read the prior's position coordinates.
    fn check_body(&self, ctx: &EventContext<'_>) -> Result<()> {
        let d = ctx.names.len();
        if ctx.body.position_dim() != d {
            return Err(param_error(
                &self.params,
                "epsilon",
                InputKind::DimensionMismatch,
                format!(
                    "the body reads {} position coordinates, the prior has {d}",
                    ctx.body.position_dim()
                ),
            ));
        }
        Ok(())
    }
}

impl CollisionHingeEvent {
    /// Refuse checks whose factors (a row per sphere at every state and every check
    /// between states, four curve weights per check) need more memory than the budget
    /// allows ([`crate::memory`]), naming `checks_between`.
    fn check_memory(&self, ctx: &EventContext<'_>) -> Result<()> {
        let (n, spheres) = (ctx.times.len() as u128, ctx.body.sphere_count() as u128);
        let checks = (n.saturating_sub(1)).saturating_mul(self.checks_between as u128);
        let rows = n.saturating_add(checks).saturating_mul(spheres);
        let what = format!(
            "checks_between = {} ({checks} checks of {spheres} spheres over {} intervals)",
            self.checks_between,
            n.saturating_sub(1)
        );
        // Every row's residual and Jacobians, and four curve weights per check.
        let bytes = problem_bytes(0, ctx.state_dim, rows, 2).saturating_add(f64s(4 * checks));
        // The budget's message, at the parameter's field of the event's origin.
        require(bytes, self.params.origin(), Location::Whole, &what).map_err(|e| {
            let message = e.as_input().map_or(e.to_string(), |i| i.message.clone());
            param_error(
                &self.params,
                "checks_between",
                InputKind::InvalidSize,
                message,
            )
        })
    }
}

impl ClearanceChecks for CollisionHingeEvent {
    fn margin(&self) -> f64 {
        self.epsilon
    }

    fn checked_fractions(&self) -> Vec<f64> {
        let n = self.checks_between;
        (1..=n).map(|j| j as f64 / (n + 1) as f64).collect()
    }

    /// One hinge factor per interval, over its points.
    fn factors_at(
        &self,
        ctx: &EventContext<'_>,
        points: &[(usize, f64)],
    ) -> Result<Vec<Box<dyn Factor>>> {
        self.check_body(ctx)?;
        let mut by_interval: Vec<(usize, Vec<f64>)> = Vec::new();
        for &(i, s) in points {
            if i + 1 >= ctx.times.len() || !(s > 0.0 && s < 1.0) {
                return Err(param_error(
                    &self.params,
                    "checks_between",
                    InputKind::InvalidValue,
                    format!(
                        "a check at interval {i}, fraction {s}: expected an interval of the grid and 0 < s < 1"
                    ),
                ));
            }
            match by_interval.iter_mut().find(|(j, _)| *j == i) {
                Some((_, f)) => f.push(s),
                None => by_interval.push((i, vec![s])),
            }
        }
        Ok(by_interval
            .into_iter()
            .map(|(i, fractions)| {
                Box::new(HingeFactor::at_fractions(
                    i,
                    ctx.times[i + 1] - ctx.times[i],
                    &fractions,
                    self.epsilon,
                    self.sigma,
                    ctx.sdf.clone(),
                    ctx.body.clone(),
                )) as Box<dyn Factor>
            })
            .collect())
    }
}

impl Likelihood for CollisionHingeEvent {
    fn clearance_checks(&self) -> Option<&dyn ClearanceChecks> {
        Some(self)
    }

    fn factors(&self, ctx: &EventContext<'_>) -> Result<Vec<Box<dyn Factor>>> {
        self.check_body(ctx)?;
        let n = ctx.times.len();
        self.check_memory(ctx)?;
        let mut out: Vec<Box<dyn Factor>> = Vec::with_capacity(2 * n);
        for i in 0..n {
            out.push(Box::new(HingeFactor::at_state(
                i,
                self.epsilon,
                self.sigma,
                ctx.sdf.clone(),
                ctx.body.clone(),
            )));
        }
        if self.checks_between > 0 {
            for i in 0..n.saturating_sub(1) {
                out.push(Box::new(HingeFactor::between(
                    i,
                    ctx.times[i + 1] - ctx.times[i],
                    self.checks_between,
                    self.epsilon,
                    self.sigma,
                    ctx.sdf.clone(),
                    ctx.body.clone(),
                )));
            }
        }
        Ok(out)
    }
}
