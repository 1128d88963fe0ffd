//! The exact signed distance of a [`Scene`]: minimum over its obstacles.

use nalgebra::Vector3;

use super::Scene;
use crate::sdf::SignedDistance;

/// Distance reported where there is no obstacle at all (an empty scene): far enough to
/// be "no influence" for every hinge, and finite so it can be written to a file.
pub const FAR: f64 = 1.0e6;

/// Step of the central differences used where the projection gives no direction.
const FD_STEP: f64 = 1e-7;

impl Scene {
    /// Index of the nearest obstacle and the signed distance to it.
    pub fn nearest(&self, p: &Vector3<f64>) -> Option<(usize, f64)> {
        self.obstacles()
            .iter()
            .enumerate()
            .map(|(k, o)| (k, o.signed_distance(p)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }

    fn gradient_fallback(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let mut g = Vector3::zeros();
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = FD_STEP;
            g[k] = (self.distance(&(p + e)) - self.distance(&(p - e))) / (2.0 * FD_STEP);
        }
        let n = g.norm();
        if n > 1e-6 && n.is_finite() {
            g / n
        } else {
            Vector3::z()
        }
    }
}

impl SignedDistance for Scene {
    fn distance(&self, p: &Vector3<f64>) -> f64 {
        self.nearest(p).map_or(FAR, |(_, d)| d)
    }

    fn distance_gradient(&self, p: &Vector3<f64>) -> (f64, Vector3<f64>) {
        let mut best = (FAR, Some(Vector3::z()));
        for o in self.obstacles() {
            let (d, g) = o.distance_gradient(p);
            if d < best.0 {
                best = (d, g);
            }
        }
        // On a surface or a medial point the projection gives no direction: fall back to
        // a normalised central difference, and to +z where even that vanishes.
        match best {
            (d, Some(g)) => (d, g),
            (d, None) => (d, self.gradient_fallback(p)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{Obstacle, Shape};

    fn ball_at_origin(r: f64) -> Scene {
        Scene::new(vec![Obstacle::new(
            None,
            Shape::Sphere { radius: r },
            Vector3::zeros(),
            Vector3::zeros(),
        )
        .unwrap()])
    }

    #[test]
    fn sphere_distance_and_gradient_are_closed_form() {
        let s = ball_at_origin(0.5);
        let p = Vector3::new(1.0, 2.0, 2.0);
        let (d, g) = s.distance_gradient(&p);
        assert!((d - 2.5).abs() < 1e-12);
        assert!((g - p / 3.0).norm() < 1e-12);
        let p = Vector3::new(0.1, 0.0, 0.0);
        let (d, g) = s.distance_gradient(&p);
        assert!((d + 0.4).abs() < 1e-12);
        assert!((g - Vector3::x()).norm() < 1e-12, "{g}");
    }

    #[test]
    fn centre_of_a_sphere_gives_a_unit_gradient() {
        let (d, g) = ball_at_origin(0.5).distance_gradient(&Vector3::zeros());
        assert!((d + 0.5).abs() < 1e-12);
        assert!((g.norm() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn empty_scene_is_far() {
        let (d, g) = Scene::empty().distance_gradient(&Vector3::zeros());
        assert_eq!(d, FAR);
        assert!(g.iter().all(|v| v.is_finite()));
    }
}
