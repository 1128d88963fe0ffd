//! The JACO2's sphere speed bound holds at every configuration, and the certified
//! clearance of joint-space paths (every sphere's centre along the Hermite curve) is
//! never above brute force (10⁴ points per interval) by more than its tolerance.

use clamp_api::certificate::certify_clearance;
use clamp_api::hermite::{hermite_position, hermite_weights};
use clamp_api::{Body, Obstacle, Scene, Shape};
use clamp_jaco2::{ArmBody, JACO2_HOME};
use nalgebra::{DMatrix, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

#[test]
fn sphere_speeds_never_exceed_the_bound() {
    let body = ArmBody::jaco2();
    let n = body.position_dim();
    let mut rng = StdRng::seed_from_u64(7);
    let mut centres = vec![Vector3::zeros(); body.sphere_count()];
    let mut jac = vec![DMatrix::zeros(3, n); body.sphere_count()];
    let mut tightest: f64 = 0.0;
    for _ in 0..2000 {
        let q: Vec<f64> = (0..n).map(|_| rng.random_range(-3.0..3.0)).collect();
        let dq: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let rates: Vec<f64> = dq.iter().map(|v| v.abs()).collect();
        body.centres(&q, &mut centres, Some(&mut jac));
        for (k, j) in jac.iter().enumerate() {
            let speed = (j * nalgebra::DVector::from_column_slice(&dq)).norm();
            let bound = body.centre_speed_bound(k, &rates);
            assert!(
                speed <= bound * (1.0 + 1e-12),
                "sphere {k}: {speed} > {bound}"
            );
            if bound > 0.0 {
                tightest = tightest.max(speed / bound);
            }
        }
    }
    // The bound is not vacuous: some motion comes within a factor of two of it.
    assert!(tightest > 0.5, "{tightest}");
}

fn brute(scene: &Scene, body: &dyn Body, x: &DMatrix<f64>, times: &[f64]) -> f64 {
    let n = body.position_dim();
    let mut q = vec![0.0; n];
    let mut c = vec![Vector3::zeros(); body.sphere_count()];
    let mut best = f64::INFINITY;
    for i in 0..x.ncols() - 1 {
        for j in 0..=10_000 {
            let w = hermite_weights(j as f64 / 1e4, times[i + 1] - times[i]);
            hermite_position(
                x.column(i).as_slice(),
                x.column(i + 1).as_slice(),
                &w,
                &mut q,
            );
            body.centres(&q, &mut c, None);
            for (k, ck) in c.iter().enumerate() {
                best = best.min(scene.distance_to(ck) - body.radius(k));
            }
        }
    }
    best
}

trait DistanceTo {
    fn distance_to(&self, p: &Vector3<f64>) -> f64;
}

impl DistanceTo for Scene {
    fn distance_to(&self, p: &Vector3<f64>) -> f64 {
        self.nearest(p).map_or(f64::INFINITY, |(_, d)| d)
    }
}

#[test]
fn arm_paths_are_never_reported_clearer_than_brute_force() {
    let body = ArmBody::jaco2();
    let n = body.position_dim();
    let mut rng = StdRng::seed_from_u64(11);
    for case in 0..6 {
        let scene = Scene::new(
            (0..3)
                .map(|k| {
                    let shape = match (case + k) % 4 {
                        0 => Shape::Box {
                            size: [0.2, 0.1, 0.3],
                        },
                        1 => Shape::Sphere { radius: 0.1 },
                        2 => Shape::Cylinder {
                            radius: 0.05,
                            length: 0.4,
                        },
                        _ => Shape::Capsule {
                            radius: 0.04,
                            length: 0.3,
                        },
                    };
                    let at = Vector3::new(
                        rng.random_range(-0.6..0.6),
                        rng.random_range(-0.6..0.6),
                        rng.random_range(0.0..0.9),
                    );
                    let rpy = Vector3::new(rng.random_range(-3.0..3.0), 0.3, 0.0);
                    Obstacle::new(None, shape, at, rpy).unwrap()
                })
                .collect(),
        );
        let states = 4;
        let times: Vec<f64> = (0..states).map(|i| i as f64 * 0.3).collect();
        let mut x = DMatrix::zeros(2 * n, states);
        for i in 0..states {
            for j in 0..n {
                x[(j, i)] = JACO2_HOME[j] + rng.random_range(-0.8..0.8);
                x[(n + j, i)] = rng.random_range(-1.5..1.5);
            }
        }
        let cert = certify_clearance(&scene, &body, &x, &times, 1e-4)
            .unwrap()
            .unwrap();
        let b = brute(&scene, &body, &x, &times);
        assert!(
            cert.closest.clearance <= b + 1e-4,
            "case {case}: certified {} above brute force {b}",
            cert.closest.clearance
        );
        assert!(cert.lower_bound <= b);
    }
}
