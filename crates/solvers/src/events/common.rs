//! Checks shared by the events: dimensions against the prior, and end points that must
//! not lie inside an obstacle.

use clamp_api::registry::Params;
use clamp_api::{Error, EventContext, InputKind, Result};
use nalgebra::Vector3;

use crate::sigma::{scaled_problem, sigma_problem};

/// A bad-input error for parameter `name` of the event, of the given class.
pub fn param_error(params: &Params, name: &str, kind: InputKind, msg: impl Into<String>) -> Error {
    match params.invalid(name, msg) {
        Error::Input(mut e) => {
            e.kind = kind;
            Error::Input(e)
        }
        other => other,
    }
}

/// The standard deviation `name`: a finite number whose square is normal and finite
/// ([`crate::sigma`]); anything else is bad input naming the parameter.
pub fn sigma(params: &Params, name: &str) -> Result<f64> {
    let v = params.f64(name)?;
    match sigma_problem(v) {
        None => Ok(v),
        Some(msg) => Err(params.invalid(name, msg)),
    }
}

/// Refuse values of parameter `name` (positions, a margin) that, measured with
/// standard deviation `sigma`, give an infinite cost ([`scaled_problem`]).
pub fn check_scaled(params: &Params, name: &str, values: &[f64], sigma: f64) -> Result<()> {
    match scaled_problem(values, sigma) {
        None => Ok(()),
        Some(msg) => Err(params.invalid(name, msg)),
    }
}

/// `found` coordinates for parameter `name` where the prior has `expected`.
pub fn check_dim(params: &Params, name: &str, found: usize, expected: usize) -> Result<()> {
    if found == expected {
        Ok(())
    } else {
        Err(param_error(
            params,
            name,
            InputKind::DimensionMismatch,
            format!("{found} coordinates, but the prior has {expected} position coordinates"),
        ))
    }
}

/// Refuse an end point whose body spheres lie inside an obstacle of the scene: no
/// trajectory can start or end there without collision, so this is bad input.
pub fn check_outside(
    params: &Params,
    name: &str,
    position: &[f64],
    ctx: &EventContext<'_>,
) -> Result<()> {
    let body = &ctx.body;
    if body.position_dim() != position.len() {
        return Err(param_error(
            params,
            name,
            InputKind::DimensionMismatch,
            format!(
                "{} coordinates, but the body reads {}",
                position.len(),
                body.position_dim()
            ),
        ));
    }
    let mut centres = vec![Vector3::zeros(); body.sphere_count()];
    body.centres(position, &mut centres, None);
    for (k, c) in centres.iter().enumerate() {
        let clearance = ctx.sdf.distance(c) - body.radius(k);
        if clearance < 0.0 {
            return Err(param_error(
                params,
                name,
                InputKind::InvalidValue,
                format!(
                    "lies inside an obstacle (body sphere {k} penetrates by {:.4} m); \
                     expected a point in free space",
                    -clearance
                ),
            ));
        }
    }
    Ok(())
}
