//! Start and goal events of a joint-space problem given in task space: when the event's
//! [`Space`] is `task` (or `auto`, the body has a [`TaskMap`](clamp_api::TaskMap) — a
//! robot arm — and the position has the map's task dimension rather than the joint
//! count), the event measures the end effector — `‖m(x)_p − p‖² / σ²` (and the task
//! velocity when given) — instead of the configuration.

use clamp_api::registry::Params;
use clamp_api::{EventContext, Factor, InputKind, NoiseModel, PointBody, Result};
use nalgebra::{DMatrix, DVector};

use super::common::{check_dim, param_error};
use super::target::Space;
use crate::factors::{selection, LinearFactor, MappedFactor};

/// The task-space factor of a start or goal event at state `key`, or `None` when the
/// event is in the state's own coordinates (`space = state`; with `auto`: no task map, or
/// `position` has the joint count). A task position inside an obstacle, of the wrong
/// length, a velocity of the wrong length, or `space = task` on a body without a task
/// map is an `Err`.
#[allow(clippy::too_many_arguments)]
pub fn task_endpoint(
    params: &Params,
    space: Space,
    kind: &str,
    key: usize,
    position: &[f64],
    velocity: Option<&[f64]>,
    velocity_name: &str,
    sigma: f64,
    ctx: &EventContext<'_>,
) -> Result<Option<Box<dyn Factor>>> {
    let map = match (space, ctx.body.task_map()) {
        (Space::State, _) | (Space::Auto, None) => return Ok(None),
        (Space::Task, None) => {
            return Err(param_error(
                params,
                "space",
                InputKind::InvalidValue,
                "`task` needs a body with a task map (a robot arm); this body has none: \
                 give the position in the state's coordinates (space = state)",
            ))
        }
        (_, Some(map)) => map,
    };
    let m = map.task_position_dim();
    if space == Space::Auto && (position.len() == ctx.names.len() || position.len() != m) {
        return Ok(None);
    }
    if position.len() != m {
        return Err(param_error(
            params,
            "position",
            InputKind::DimensionMismatch,
            format!(
                "{} coordinates, but the end effector has {m} task coordinates",
                position.len()
            ),
        ));
    }
    let clearance = ctx.sdf.distance(&PointBody::point(position));
    if clearance < 0.0 {
        return Err(param_error(
            params,
            "position",
            InputKind::InvalidValue,
            format!(
                "the end-effector position lies inside an obstacle (by {:.4} m); \
                 expected a point in free space",
                -clearance
            ),
        ));
    }
    let (a, b) = match velocity {
        Some(v) => {
            check_dim(params, velocity_name, v.len(), m)?;
            let mut b = position.to_vec();
            b.extend_from_slice(v);
            (DMatrix::identity(2 * m, 2 * m), b)
        }
        None => (selection(m, 0, 2 * m), position.to_vec()),
    };
    let f = LinearFactor::new(
        kind,
        vec![key],
        vec![a],
        DVector::from_vec(b),
        NoiseModel::isotropic(sigma),
    )
    .equality();
    Ok(Some(Box::new(MappedFactor::new(f, map))))
}
