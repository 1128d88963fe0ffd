//! [`Body`]: the collision spheres of a robot state, and [`PointBody`], the end effector
//! of a task-space state as one sphere.

use std::sync::Arc;

use nalgebra::{DMatrix, Vector3};

use crate::error::Result;
use crate::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use crate::task_map::TaskMap;

/// The collision geometry of a robot as spheres whose centres depend on the position
/// part `p ∈ R^d` of a state (task-space coordinates, or joint angles).
pub trait Body: Send + Sync {
    /// Number of position coordinates the body reads.
    fn position_dim(&self) -> usize;

    /// Number of spheres.
    fn sphere_count(&self) -> usize;

    /// Radius of sphere `k` (m).
    fn radius(&self, k: usize) -> f64;

    /// Sphere centres in world coordinates for positions `p` (`p.len() == position_dim()`),
    /// written to `centres` (`sphere_count()` long). When `jacobians` is given (also
    /// `sphere_count()` long, each `3 × position_dim()`), it receives `∂centre_k/∂p`.
    fn centres(
        &self,
        p: &[f64],
        centres: &mut [Vector3<f64>],
        jacobians: Option<&mut [DMatrix<f64>]>,
    );

    /// Sphere centres for positions `p` (as [`Body::centres`]), then `∂centre_k/∂p` into
    /// `jacobians[k]` for the spheres with `wanted(k, &centre_k)` (asked once per sphere,
    /// in order); the other entries of `jacobians` are unspecified. Lets a caller that
    /// needs few Jacobians (a collision hinge: only spheres near an obstacle) skip the
    /// rest. The default computes every Jacobian when any is wanted; bodies that can
    /// share work between spheres (forward kinematics) override it.
    fn centres_with_jacobians_of(
        &self,
        p: &[f64],
        centres: &mut [Vector3<f64>],
        jacobians: &mut [DMatrix<f64>],
        wanted: &mut dyn FnMut(usize, &Vector3<f64>) -> bool,
    ) {
        self.centres(p, centres, None);
        let mut any = false;
        for (k, c) in centres.iter().enumerate() {
            any |= wanted(k, c);
        }
        if any {
            self.centres(p, centres, Some(jacobians));
        }
    }

    /// An upper bound of the speed of sphere `k`'s centre, `|dc_k/dτ|`, at every position,
    /// along any motion whose position coordinates change no faster than `rates`
    /// (`|dp_j/dτ| ≤ rates[j]`, `position_dim()` long): in effect a Lipschitz bound of
    /// the centre in each coordinate. The certified clearance
    /// ([`crate::certificate`]) advances along a path by it: a bound that is too small
    /// could let it step over a collision, a larger one only costs evaluations. A body
    /// that cannot bound its spheres returns `f64::INFINITY`, and its paths are then
    /// never certified collision-free.
    fn centre_speed_bound(&self, k: usize, rates: &[f64]) -> f64;

    /// The map from this body's joint states to task states (the end effector), when the
    /// body is a robot whose positions are joint angles. Task-space bodies have none (the
    /// default).
    fn task_map(&self) -> Option<Arc<dyn TaskMap>> {
        None
    }
}

/// A task-space body: the end effector as one sphere at the position. The first three
/// position coordinates are `x, y, z`; fewer coordinates lie in the `z = 0` plane (2-D data
/// lives there), and coordinates beyond the third do not move the sphere.
#[derive(Debug, Clone, PartialEq)]
pub struct PointBody {
    dim: usize,
    radius: f64,
}

impl PointBody {
    /// A point body over `dim` position coordinates with the given sphere radius (m, ≥ 0).
    pub fn new(dim: usize, radius: f64) -> Self {
        PointBody { dim, radius }
    }

    /// The 3-D point of the first (up to) three coordinates of `p`.
    pub fn point(p: &[f64]) -> Vector3<f64> {
        let mut v = Vector3::zeros();
        for (k, x) in p.iter().take(3).enumerate() {
            v[k] = *x;
        }
        v
    }
}

/// What a body plugin is built for: the position coordinates of the prior it will move
/// along. A body of fixed dimension (an arm of its joint count) may ignore it: assembly
/// refuses a body whose [`Body::position_dim`] differs from the prior's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BodyContext {
    /// Position coordinates `d` of the prior.
    pub position_dim: usize,
}

const POINT_PARAMS: &[ParamSpec] = &[ParamSpec::new(
    "radius",
    ParamType::Float,
    ParamDefault::Float(0.0),
    "radius of the end effector's sphere (m, ≥ 0)",
)];

fn build_point(params: &Params, ctx: &BodyContext) -> Result<Box<dyn Body>> {
    let radius = params.non_negative("radius")?;
    Ok(Box::new(PointBody::new(ctx.position_dim, radius)))
}

inventory::submit! {
    Plugin::new(
        "point",
        "the end effector as one sphere of radius at the task-space position",
        POINT_PARAMS,
        Builder::Body(build_point),
    )
}

impl Body for PointBody {
    fn position_dim(&self) -> usize {
        self.dim
    }

    /// The centre is the first (up to) three coordinates: `|dc/dτ| ≤ ‖rates[..3]‖`.
    fn centre_speed_bound(&self, _k: usize, rates: &[f64]) -> f64 {
        rates.iter().take(3).map(|r| r * r).sum::<f64>().sqrt()
    }

    fn sphere_count(&self) -> usize {
        1
    }

    fn radius(&self, _k: usize) -> f64 {
        self.radius
    }

    fn centres(
        &self,
        p: &[f64],
        centres: &mut [Vector3<f64>],
        jacobians: Option<&mut [DMatrix<f64>]>,
    ) {
        centres[0] = Self::point(p);
        if let Some(j) = jacobians {
            let j = &mut j[0];
            j.fill(0.0);
            for k in 0..self.dim.min(3) {
                j[(k, k)] = 1.0;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_d_points_lie_in_the_z_plane() {
        let b = PointBody::new(2, 0.0);
        let mut c = [Vector3::zeros()];
        let mut j = [DMatrix::zeros(3, 2)];
        b.centres(&[1.0, 2.0], &mut c, Some(&mut j));
        assert_eq!(c[0], Vector3::new(1.0, 2.0, 0.0));
        assert_eq!(
            j[0],
            DMatrix::from_row_slice(3, 2, &[1., 0., 0., 1., 0., 0.])
        );
    }
}
