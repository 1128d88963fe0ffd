//! Clearance of a state: the smallest signed distance of the body's spheres to the scene.

use clamp_api::nalgebra::Vector3;
use clamp_api::WeightContext;

/// Spheres handled without allocating; bodies with more use a heap buffer.
const STACK_SPHERES: usize = 32;

/// Clearance of the state `x = [p; v]` (only the first `body.position_dim()` entries are
/// read): `min_k sdf(centre_k) − radius_k` over the body's spheres, m. With a
/// [`PointBody`](clamp_api::PointBody) of radius 0 it is the signed distance of the
/// point. A body without spheres has the scene's "no obstacle" distance
/// [`FAR`](clamp_api::scene::FAR).
pub fn clearance(state: &[f64], ctx: &WeightContext<'_>) -> f64 {
    let body = ctx.body;
    let m = body.sphere_count();
    let p = state.get(..body.position_dim()).unwrap_or(state);
    let mut stack = [Vector3::zeros(); STACK_SPHERES];
    let mut heap = Vec::new();
    let centres: &mut [Vector3<f64>] = if m <= STACK_SPHERES {
        &mut stack[..m]
    } else {
        heap.resize(m, Vector3::zeros());
        &mut heap
    };
    body.centres(p, centres, None);
    centres
        .iter()
        .enumerate()
        .map(|(k, c)| ctx.sdf.distance(c) - body.radius(k))
        .fold(clamp_api::scene::FAR, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clamp_api::{Obstacle, PointBody, Scene, Shape};

    #[test]
    fn point_clearance_is_the_signed_distance_minus_radius() {
        let scene = Scene::new(vec![Obstacle::new(
            None,
            Shape::Sphere { radius: 0.5 },
            Vector3::zeros(),
            Vector3::zeros(),
        )
        .unwrap()]);
        let body = PointBody::new(3, 0.1);
        let ctx = WeightContext {
            sdf: &scene,
            body: &body,
        };
        // Velocities after the positions are ignored.
        let c = clearance(&[1.0, 0.0, 0.0, 9.0, 9.0, 9.0], &ctx);
        assert!((c - 0.4).abs() < 1e-12);
        // 2-D data lies in the z = 0 plane.
        let body = PointBody::new(2, 0.0);
        let ctx = WeightContext {
            sdf: &scene,
            body: &body,
        };
        assert!((clearance(&[0.0, -2.0, 5.0, 5.0], &ctx) - 1.5).abs() < 1e-12);
    }
}
