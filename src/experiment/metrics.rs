//! Metrics of a path: deviation from the intended straight path, length ratio, clearance
//! to every obstacle, goal error, jerk; and of a solve: time, iterations, convergence.

use serde::Serialize;

use crate::api::certificate::Assessment;
use crate::api::nalgebra::{DMatrix, Vector3};
use crate::api::PointBody;
use crate::reproduction::ObstacleClearance;

/// How a path compares with the straight line from its start to its goal.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PathMetrics {
    /// Mean distance of the path's states from the straight segment start → goal (m).
    pub deviation_mean: f64,
    /// Largest such distance (m).
    pub deviation_max: f64,
    /// Largest height of the path above the straight segment (m; `z` coordinate).
    pub height_max: f64,
    /// Path length over the straight-line length.
    pub length_ratio: f64,
    /// Smallest clearance to each obstacle (signed distance minus body radius, m), in
    /// scene order: certified along the continuous path, the cubic Hermite curve through
    /// the states' positions and velocities that clamp plans, to
    /// [`DEFAULT_TOLERANCE`](crate::api::certificate::DEFAULT_TOLERANCE).
    pub clearance: Vec<f64>,
    /// Smallest clearance to any obstacle (m); `null` in a room without obstacles.
    pub min_clearance: Option<f64>,
    /// Whether the certificate finds the path inside an obstacle (its certified lower
    /// bound below the verdict's `min_clearance`).
    pub collision: bool,
    /// Distance of the last state from the goal (m).
    pub goal_error: f64,
    /// Mean squared jerk `‖d³p/dt³‖²` (m²/s⁶), from second differences of the velocities.
    pub mean_squared_jerk: f64,
}

fn point(states: &DMatrix<f64>, d: usize, i: usize) -> Vector3<f64> {
    PointBody::point(&states.column(i).as_slice()[..d])
}

/// Distance of `p` from the segment `a → b`, and the point on it.
fn to_segment(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> (f64, Vector3<f64>) {
    let ab = b - a;
    let l2 = ab.norm_squared();
    let s = if l2 > 0.0 {
        ((p - a).dot(&ab) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let q = a + ab * s;
    ((p - q).norm(), q)
}

/// Metrics of the path in `states` (`2d × (N+1)`, positions first) at `times`, against the
/// straight segment from `start` to `goal`, with the certified `clearance` to each
/// obstacle; the smallest clearance and the collision flag are the `assessment`'s
/// (none: no obstacles were checked).
pub fn path_metrics(
    states: &DMatrix<f64>,
    times: &[f64],
    start: &Vector3<f64>,
    goal: &Vector3<f64>,
    clearance: &[ObstacleClearance],
    assessment: Option<&Assessment>,
) -> PathMetrics {
    let d = states.nrows() / 2;
    let n = states.ncols();
    let pts: Vec<Vector3<f64>> = (0..n).map(|i| point(states, d, i)).collect();
    let mut dev_sum = 0.0;
    let mut dev_max: f64 = 0.0;
    let mut height: f64 = 0.0;
    for p in &pts {
        let (dist, q) = to_segment(p, start, goal);
        dev_sum += dist;
        dev_max = dev_max.max(dist);
        height = height.max(p.z - q.z);
    }
    let length: f64 = pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let straight = (goal - start).norm();
    let clearance: Vec<f64> = clearance.iter().map(|c| c.clearance).collect();
    let min_clearance = assessment
        .and_then(|a| a.clearance.as_ref())
        .map(|c| c.closest.clearance);
    let collision = assessment.is_some_and(|a| !a.collision_free());
    let mut jerk = 0.0;
    let mut count = 0;
    for i in 1..n.saturating_sub(1) {
        let (h0, h1) = (times[i] - times[i - 1], times[i + 1] - times[i]);
        let mut j2 = 0.0;
        for k in 0..d {
            let v = |m: usize| states[(d + k, m)];
            // Second derivative of the velocity on a non-uniform grid.
            let a =
                2.0 * (h0 * v(i + 1) - (h0 + h1) * v(i) + h1 * v(i - 1)) / (h0 * h1 * (h0 + h1));
            j2 += a * a;
        }
        jerk += j2;
        count += 1;
    }
    PathMetrics {
        deviation_mean: dev_sum / n as f64,
        deviation_max: dev_max,
        height_max: height,
        length_ratio: if straight > 0.0 {
            length / straight
        } else {
            1.0
        },
        collision,
        min_clearance,
        clearance,
        goal_error: (pts[n - 1] - goal).norm(),
        mean_squared_jerk: if count > 0 { jerk / count as f64 } else { 0.0 },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::certificate::{certify_clearance, check_motion};
    use crate::api::Termination;
    use crate::api::{Obstacle, Scene, Shape};
    use crate::reproduction::obstacle_clearances;

    fn line(n: usize, bump: f64) -> (DMatrix<f64>, Vec<f64>) {
        let times: Vec<f64> = (0..n).map(|i| i as f64 * 0.1).collect();
        let mut s = DMatrix::zeros(6, n);
        for i in 0..n {
            let u = i as f64 / (n - 1) as f64;
            s[(0, i)] = u;
            s[(2, i)] = bump * (std::f64::consts::PI * u).sin();
            s[(3, i)] = 1.0 / ((n - 1) as f64 * 0.1);
        }
        (s, times)
    }

    fn metrics(s: &DMatrix<f64>, t: &[f64], scene: &Scene) -> PathMetrics {
        let body = PointBody::new(3, 0.0);
        let c = obstacle_clearances(scene, &body, s, t).unwrap();
        let cert = certify_clearance(scene, &body, s, t, 1e-4).unwrap();
        let motion = check_motion(&["x".into(), "y".into(), "z".into()], s, t, None, 1.0);
        let a = Assessment::new(
            cert,
            motion,
            vec![],
            &Termination::RelativeDecrease,
            Default::default(),
        );
        path_metrics(s, t, &Vector3::zeros(), &Vector3::x(), &c, Some(&a))
    }

    #[test]
    fn straight_path_has_no_deviation_and_unit_ratio() {
        let (s, t) = line(11, 0.0);
        let m = metrics(&s, &t, &Scene::empty());
        assert!(m.deviation_max < 1e-12 && m.height_max < 1e-12);
        assert!((m.length_ratio - 1.0).abs() < 1e-12);
        assert!(m.goal_error < 1e-12);
        assert!(m.mean_squared_jerk < 1e-12, "constant velocity has no jerk");
        assert_eq!(m.min_clearance, None);
        assert!(!m.collision);
    }

    #[test]
    fn a_bump_is_measured_and_a_box_is_hit() {
        let (s, t) = line(101, 0.2);
        let scene = Scene::new(vec![Obstacle::new(
            None,
            Shape::Box {
                size: [0.1, 0.1, 0.1],
            },
            Vector3::new(0.5, 0.0, 0.2),
            Vector3::zeros(),
        )
        .unwrap()]);
        let m = metrics(&s, &t, &scene);
        assert!((m.height_max - 0.2).abs() < 1e-9);
        assert!((m.deviation_max - 0.2).abs() < 1e-9);
        assert!(m.length_ratio > 1.05);
        assert!(m.collision && m.min_clearance.unwrap() < 0.0);
        assert_eq!(m.clearance.len(), 1);
    }

    #[test]
    fn a_thin_wall_between_two_states_is_a_collision() {
        // Three states 0.5 m apart along x; a 2 cm wall at x = 0.3 lies between the first
        // two, 0.2 m from the nearer state.
        let (s, t) = line(3, 0.0);
        let wall = Scene::new(vec![Obstacle::new(
            None,
            Shape::Box {
                size: [0.02, 1.0, 1.0],
            },
            Vector3::new(0.3, 0.0, 0.0),
            Vector3::zeros(),
        )
        .unwrap()]);
        let m = metrics(&s, &t, &wall);
        assert!(m.collision, "{:?}", m.clearance);
        assert!((m.clearance[0] + 0.01).abs() < 2e-4, "{:?}", m.clearance);
    }
}
