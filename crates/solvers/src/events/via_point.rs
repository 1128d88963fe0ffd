//! The `via-point` event: the position at time `t` is measured with standard deviation
//! `sigma`. Between grid states the position is read off the cubic Hermite curve through
//! the two neighbouring states' positions and velocities (the same curve the collision
//! checks use), so the factor stays affine; a `t` within 1e-9 of the interval length from
//! a grid time is snapped onto that state.

use clamp_api::registry::{
    Builder, ParamDefault, ParamSpec, ParamType, ParamValue, Params, Plugin,
};
use clamp_api::{EventContext, Factor, InputKind, Likelihood, NoiseModel, Result};
use nalgebra::{DMatrix, DVector};

use super::common::{check_dim, check_scaled, param_error, sigma};
use crate::factors::{hermite_weights, selection, LinearFactor};

/// Kind name of the via-point factor.
pub const VIA_POINT_KIND: &str = "via-point";

const PARAMS: &[ParamSpec] = &[
    ParamSpec::new(
        "t",
        ParamType::Float,
        ParamDefault::Required,
        "time of the via-point (s), within the prior's time grid",
    ),
    ParamSpec::new(
        "position",
        ParamType::FloatList,
        ParamDefault::Required,
        "position at time t, one value per coordinate (m or rad)",
    ),
    ParamSpec::new(
        "sigma",
        ParamType::Float,
        ParamDefault::Float(1e-3),
        "standard deviation of the measurement (> 0)",
    ),
];

/// The via-point event: `‖p(t) − p‖² / σ²`.
pub struct ViaPointEvent {
    params: Params,
    t: f64,
    position: Vec<f64>,
    sigma: f64,
}

/// The `via-point` plugin's declaration.
const PLUGIN: Plugin = Plugin::new(
    "via-point",
    "position at time t (Hermite-interpolated between grid states) with standard deviation sigma",
    PARAMS,
    Builder::Likelihood(build),
);

impl ViaPointEvent {
    /// The via-point at `position` (the state's coordinates) at time `t` with the
    /// default `sigma`; errors name `origin` and the fields under `prefix`.
    pub fn at(t: f64, position: &[f64], origin: &str, prefix: &str) -> Result<Self> {
        let values = [
            ("t", ParamValue::Float(t)),
            ("position", ParamValue::FloatList(position.to_vec())),
        ];
        Self::from_params(&Params::from_values(&PLUGIN, &values, origin, prefix)?)
    }

    /// The via-point at `position` at time `t` with standard deviation `sigma`; errors
    /// as [`ViaPointEvent::at`].
    pub fn new(t: f64, position: &[f64], sigma: f64, origin: &str, prefix: &str) -> Result<Self> {
        let values = [
            ("t", ParamValue::Float(t)),
            ("position", ParamValue::FloatList(position.to_vec())),
            ("sigma", ParamValue::Float(sigma)),
        ];
        Self::from_params(&Params::from_values(&PLUGIN, &values, origin, prefix)?)
    }

    /// Build from checked parameters.
    /// `sigma` must square to a normal, finite number, and the position divided by it
    /// too ([`crate::sigma`]).
    pub fn from_params(params: &Params) -> Result<Self> {
        let sigma = sigma(params, "sigma")?;
        let position = params.list("position")?.to_vec();
        check_scaled(params, "position", &position, sigma)?;
        Ok(ViaPointEvent {
            params: params.clone(),
            t: params.f64("t")?,
            position,
            sigma,
        })
    }
}

fn build(params: &Params) -> Result<Box<dyn Likelihood>> {
    Ok(Box::new(ViaPointEvent::from_params(params)?))
}

inventory::submit! { PLUGIN }

/// `(i, s)`: the grid interval `[t_i, t_{i+1}]` holding `t` and the fraction `s` in it;
/// `s = 0` means exactly state `i`.
fn locate(times: &[f64], t: f64) -> Option<(usize, f64)> {
    let (first, last) = (times[0], times[times.len() - 1]);
    if !(first..=last).contains(&t) {
        return None;
    }
    let i = times.partition_point(|&ti| ti <= t).saturating_sub(1);
    if i + 1 >= times.len() {
        return Some((times.len() - 1, 0.0));
    }
    let s = (t - times[i]) / (times[i + 1] - times[i]);
    if s < 1e-9 {
        Some((i, 0.0))
    } else if s > 1.0 - 1e-9 {
        Some((i + 1, 0.0))
    } else {
        Some((i, s))
    }
}

impl Likelihood for ViaPointEvent {
    fn factors(&self, ctx: &EventContext<'_>) -> Result<Vec<Box<dyn Factor>>> {
        let d = ctx.names.len();
        check_dim(&self.params, "position", self.position.len(), d)?;
        let times = ctx.times;
        let (i, s) = locate(times, self.t).ok_or_else(|| {
            param_error(
                &self.params,
                "t",
                InputKind::InvalidValue,
                format!(
                    "found {}, expected a time within the prior's grid {} .. {} s",
                    self.t,
                    times[0],
                    times[times.len() - 1]
                ),
            )
        })?;
        let b = DVector::from_vec(self.position.clone());
        let noise = NoiseModel::isotropic(self.sigma);
        let f = if s == 0.0 {
            LinearFactor::new(
                VIA_POINT_KIND,
                vec![i],
                vec![selection(d, 0, 2 * d)],
                b,
                noise,
            )
        } else {
            let w = hermite_weights(s, times[i + 1] - times[i]);
            let block = |wp: f64, wv: f64| {
                let mut m = DMatrix::zeros(d, 2 * d);
                for k in 0..d {
                    m[(k, k)] = wp;
                    m[(k, d + k)] = wv;
                }
                m
            };
            LinearFactor::new(
                VIA_POINT_KIND,
                vec![i, i + 1],
                vec![block(w[0], w[1]), block(w[2], w[3])],
                b,
                noise,
            )
        };
        Ok(vec![Box::new(f)])
    }
}

#[cfg(test)]
mod tests {
    use super::locate;

    #[test]
    fn times_are_located_and_snapped() {
        let t = [0.0, 1.0, 2.0];
        assert_eq!(locate(&t, 0.0), Some((0, 0.0)));
        assert_eq!(locate(&t, 2.0), Some((2, 0.0)));
        assert_eq!(locate(&t, 1.0), Some((1, 0.0)));
        assert_eq!(locate(&t, 1.0 - 1e-12), Some((1, 0.0)));
        let (i, s) = locate(&t, 1.25).unwrap();
        assert_eq!(i, 1);
        assert!((s - 0.25).abs() < 1e-15);
        assert_eq!(locate(&t, 2.5), None);
        assert_eq!(locate(&t, -0.1), None);
    }
}
