//! The exact signed distance of a [`Scene`]: minimum over its obstacles.

use nalgebra::Vector3;

use super::{Obstacle, Scene};
use crate::sdf::SignedDistance;

/// Distance reported where there is no obstacle at all (an empty scene): far enough to
/// be "no influence" for every hinge, and finite so it can be written to a file.
pub const FAR: f64 = 1.0e6;

impl Scene {
    /// Index of the nearest obstacle and the signed distance to it (`None` for an empty
    /// scene). Obstacles whose bounding ball is farther than the best distance so far are
    /// skipped without evaluating their shape.
    #[inline]
    pub fn nearest(&self, p: &Vector3<f64>) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for (k, o) in self.obstacles().iter().enumerate() {
            if let Some((_, d)) = best {
                if o.beyond(p, d) {
                    continue;
                }
            }
            let d = o.signed_distance(p);
            if best.is_none_or(|(_, b)| d < b) {
                best = Some((k, d));
            }
        }
        best
    }

    /// [`Self::nearest`] among the obstacles closer than `limit`: `None` when no obstacle
    /// is (or the scene is empty). Obstacles whose bounding ball is at least `limit` (or
    /// the best distance so far) away are skipped without evaluating their shape.
    #[inline]
    pub fn nearest_below(&self, p: &Vector3<f64>, limit: f64) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for (k, o) in self.obstacles().iter().enumerate() {
            let bound = best.map_or(limit, |(_, d)| d.min(limit));
            if o.beyond(p, bound) {
                continue;
            }
            let d = o.signed_distance(p);
            if d < bound {
                best = Some((k, d));
            }
        }
        best
    }
}

impl Obstacle {
    /// Whether the bounding ball shows the obstacle's distance at `p` is at least `bound`
    /// (`d ≥ |p − c| − r ≥ bound`), so its shape need not be evaluated.
    #[inline(always)]
    fn beyond(&self, p: &Vector3<f64>, bound: f64) -> bool {
        let reach = bound + self.bounding_radius();
        reach <= 0.0 || (p - self.position()).norm_squared() >= reach * reach
    }
}

impl SignedDistance for Scene {
    #[inline]
    fn distance(&self, p: &Vector3<f64>) -> f64 {
        self.nearest(p).map_or(FAR, |(_, d)| d)
    }

    #[inline]
    fn distance_below(&self, p: &Vector3<f64>, limit: f64) -> Option<f64> {
        match self.nearest_below(p, limit) {
            Some((_, d)) => Some(d),
            None => (self.obstacles().is_empty() && FAR < limit).then_some(FAR),
        }
    }

    /// The distance and gradient of the nearest obstacle (`+z` in an empty scene); the
    /// gradient is a unit vector everywhere, see [`Obstacle::signed_distance_gradient`].
    ///
    /// [`Obstacle::signed_distance_gradient`]: super::Obstacle::signed_distance_gradient
    #[inline]
    fn distance_gradient(&self, p: &Vector3<f64>) -> (f64, Vector3<f64>) {
        match self.nearest(p) {
            Some((k, _)) => self.obstacles()[k].signed_distance_gradient(p),
            None => (FAR, Vector3::z()),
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

    /// A scene of many obstacles of every shape at deterministic pseudo-random poses.
    fn clutter(n: usize) -> Scene {
        let r = |k: usize, s: f64| ((k as f64 + 1.0) * s).sin();
        Scene::new(
            (0..n)
                .map(|k| {
                    let shape = match k % 4 {
                        0 => Shape::Sphere {
                            radius: 0.05 + 0.03 * r(k, 1.7).abs(),
                        },
                        1 => Shape::Box {
                            size: [0.1, 0.2 + 0.1 * r(k, 2.3).abs(), 0.05],
                        },
                        2 => Shape::Cylinder {
                            radius: 0.04,
                            length: 0.3,
                        },
                        _ => Shape::Capsule {
                            radius: 0.03,
                            length: 0.2,
                        },
                    };
                    let at = Vector3::new(r(k, 3.1), r(k, 4.7), r(k, 5.3));
                    let rpy = Vector3::new(r(k, 6.1), r(k, 7.9), r(k, 8.3)) * 3.0;
                    Obstacle::new(None, shape, at, rpy).unwrap()
                })
                .collect(),
        )
    }

    #[test]
    fn skipping_far_obstacles_keeps_the_brute_force_minimum() {
        let scene = clutter(30);
        for k in 0..500 {
            let t = k as f64;
            let p = Vector3::new((t * 0.37).sin(), (t * 0.53).cos(), (t * 0.71).sin()) * 1.2;
            let brute = scene
                .obstacles()
                .iter()
                .map(|o| o.signed_distance(&p))
                .fold(f64::INFINITY, f64::min);
            let (d, g) = scene.distance_gradient(&p);
            assert_eq!(scene.distance(&p), brute);
            assert_eq!(d, brute);
            assert!((g.norm() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn distance_below_a_limit_is_the_distance_when_it_is_below() {
        let scene = clutter(30);
        for k in 0..2000 {
            let t = k as f64;
            let p = Vector3::new((t * 0.37).sin(), (t * 0.53).cos(), (t * 0.71).sin()) * 1.2;
            let limit = 0.4 * (t * 0.29).sin();
            let d = scene.distance(&p);
            assert_eq!(
                scene.distance_below(&p, limit),
                (d < limit).then_some(d),
                "{p} {limit}"
            );
        }
        let empty = Scene::empty();
        assert_eq!(empty.distance_below(&Vector3::zeros(), 1.0), None);
        assert_eq!(
            empty.distance_below(&Vector3::zeros(), f64::INFINITY),
            Some(FAR)
        );
    }
}
