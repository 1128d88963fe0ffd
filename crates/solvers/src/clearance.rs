//! Clearance of a solved trajectory to every obstacle of a scene, for reports.

use clamp_api::{Body, Scene};
use nalgebra::{DMatrix, Vector3};
use serde::Serialize;

/// The smallest clearance (signed distance minus sphere radius, m) of a trajectory's
/// body spheres to one obstacle, over the trajectory's states.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ObstacleClearance {
    /// The obstacle's label (its name, or `obstacle[k]`).
    pub obstacle: String,
    /// Its shape name.
    pub shape: String,
    /// The smallest clearance (m); negative: the body penetrates it.
    pub clearance: f64,
    /// Index of the state where it is smallest.
    pub state: usize,
}

/// The clearance of `states` (`D × (N+1)`, positions first) to each obstacle of `scene`
/// for `body`, in the order of the scene.
pub fn obstacle_clearances(
    scene: &Scene,
    body: &dyn Body,
    states: &DMatrix<f64>,
) -> Vec<ObstacleClearance> {
    let d = body.position_dim();
    let mut centres = vec![Vector3::zeros(); body.sphere_count()];
    let mut out: Vec<ObstacleClearance> = scene
        .obstacles()
        .iter()
        .map(|o| ObstacleClearance {
            obstacle: o.label().to_string(),
            shape: o.shape().name().to_string(),
            clearance: f64::INFINITY,
            state: 0,
        })
        .collect();
    for i in 0..states.ncols() {
        body.centres(&states.column(i).as_slice()[..d], &mut centres, None);
        for (k, c) in centres.iter().enumerate() {
            for (o, rec) in scene.obstacles().iter().zip(out.iter_mut()) {
                let g = o.signed_distance(c) - body.radius(k);
                if g < rec.clearance {
                    rec.clearance = g;
                    rec.state = i;
                }
            }
        }
    }
    out
}
