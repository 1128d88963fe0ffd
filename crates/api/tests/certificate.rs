//! The certified clearance against brute force: 10⁴ points per interval on random Hermite
//! paths through random scenes of every shape, for a point body and for a two-sphere
//! rotating rod. The certificate never reports more clearance than brute force finds by
//! more than its tolerance, its lower bound is never above what brute force finds, and
//! where it says the path comes closest the path really is that close.

use clamp_api::certificate::{certify_clearance, certify_clearance_per_obstacle, clearance_below};
use clamp_api::hermite::{hermite_position, hermite_weights};
use clamp_api::{Body, Obstacle, PointBody, Scene, Shape};
use nalgebra::{DMatrix, Vector3};
use proptest::prelude::*;

const BRUTE: usize = 10_000;

/// A rod of length `l` pivoting in the `xy` plane at `(p0, p1)` by angle `p2`: one sphere
/// at the pivot and one at the tip.
struct Rod {
    length: f64,
}

impl Body for Rod {
    fn position_dim(&self) -> usize {
        3
    }
    fn sphere_count(&self) -> usize {
        2
    }
    fn radius(&self, k: usize) -> f64 {
        [0.03, 0.01][k]
    }
    fn centres(
        &self,
        p: &[f64],
        centres: &mut [Vector3<f64>],
        _jacobians: Option<&mut [DMatrix<f64>]>,
    ) {
        centres[0] = Vector3::new(p[0], p[1], 0.0);
        centres[1] = centres[0] + self.length * Vector3::new(p[2].cos(), p[2].sin(), 0.0);
    }
    fn centre_speed_bound(&self, k: usize, rates: &[f64]) -> f64 {
        let base = rates[0].hypot(rates[1]);
        base + if k == 1 { self.length * rates[2] } else { 0.0 }
    }
}

fn shape(kind: usize, a: f64, b: f64) -> Shape {
    match kind % 4 {
        0 => Shape::Sphere { radius: a },
        1 => Shape::Box {
            size: [a, b, 0.5 * (a + b)],
        },
        2 => Shape::Cylinder {
            radius: a,
            length: b,
        },
        _ => Shape::Capsule {
            radius: 0.5 * a,
            length: b,
        },
    }
}

/// The brute-force minimum of `body`'s clearance along the Hermite path.
fn brute(scene: &Scene, body: &dyn Body, states: &DMatrix<f64>, times: &[f64]) -> f64 {
    let d = body.position_dim();
    let mut p = vec![0.0; d];
    let mut c = vec![Vector3::zeros(); body.sphere_count()];
    let mut best = f64::INFINITY;
    for i in 0..states.ncols() - 1 {
        for j in 0..=BRUTE {
            let w = hermite_weights(j as f64 / BRUTE as f64, times[i + 1] - times[i]);
            hermite_position(
                states.column(i).as_slice(),
                states.column(i + 1).as_slice(),
                &w,
                &mut p,
            );
            body.centres(&p, &mut c, None);
            for (k, ck) in c.iter().enumerate() {
                best = best.min(scene.nearest(ck).unwrap().1 - body.radius(k));
            }
        }
    }
    best
}

fn scene_strategy() -> impl Strategy<Value = Scene> {
    prop::collection::vec(
        (
            0usize..4,
            0.02f64..0.3,
            0.02f64..0.5,
            prop::array::uniform3(-0.6f64..0.6),
            prop::array::uniform3(-3.2f64..3.2),
        ),
        1..5,
    )
    .prop_map(|obs| {
        Scene::new(
            obs.into_iter()
                .map(|(k, a, b, at, rpy)| {
                    Obstacle::new(None, shape(k, a, b), Vector3::from(at), Vector3::from(rpy))
                        .unwrap()
                })
                .collect(),
        )
    })
}

/// `n` states of a 3-D path (positions and velocities) at times `0, dt, 2dt, ...`.
fn path_strategy(n: usize) -> impl Strategy<Value = (DMatrix<f64>, Vec<f64>)> {
    (
        prop::collection::vec(-0.8f64..0.8, 3 * n),
        prop::collection::vec(-3.0f64..3.0, 3 * n),
        0.05f64..0.4,
    )
        .prop_map(move |(p, v, dt)| {
            let mut s = DMatrix::zeros(6, n);
            for i in 0..n {
                for k in 0..3 {
                    s[(k, i)] = p[3 * i + k];
                    s[(3 + k, i)] = v[3 * i + k];
                }
            }
            (s, (0..n).map(|i| i as f64 * dt).collect())
        })
}

fn check(scene: &Scene, body: &dyn Body, states: &DMatrix<f64>, times: &[f64]) {
    let tol = 1e-4;
    let cert = certify_clearance(scene, body, states, times, tol)
        .unwrap()
        .unwrap();
    let b = brute(scene, body, states, times);
    let got = cert.closest.clearance;
    assert!(
        got <= b + tol,
        "certified {got} above brute force {b} by more than {tol}"
    );
    assert!(
        cert.lower_bound <= b,
        "lower bound {} above {b}",
        cert.lower_bound
    );
    assert!(cert.lower_bound >= got - tol - 1e-15);
    // The closest point is a point of the path with that clearance.
    let c = Vector3::from(cert.closest.centre);
    let at = scene.obstacles()[cert.closest.obstacle].signed_distance(&c)
        - body.radius(cert.closest.sphere);
    assert!((at - got).abs() < 1e-12, "{at} vs {got}");
    let i = cert.closest.interval;
    let mut p = vec![0.0; body.position_dim()];
    let w = hermite_weights(cert.closest.fraction, times[i + 1] - times[i]);
    hermite_position(
        states.column(i).as_slice(),
        states.column(i + 1).as_slice(),
        &w,
        &mut p,
    );
    let mut cs = vec![Vector3::zeros(); body.sphere_count()];
    body.centres(&p, &mut cs, None);
    assert!((cs[cert.closest.sphere] - c).norm() < 1e-12);
    // The smallest of the per-obstacle certificates is the whole scene's, to the tolerance.
    let per = certify_clearance_per_obstacle(scene, body, states, times, tol).unwrap();
    let m = per
        .iter()
        .map(|c| c.closest.clearance)
        .fold(f64::INFINITY, f64::min);
    assert!((m - got).abs() <= tol + 1e-12, "{m} vs {got}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn a_point_body_is_never_reported_clearer_than_brute_force(
        scene in scene_strategy(),
        (states, times) in path_strategy(4),
        radius in 0.0f64..0.05,
    ) {
        check(&scene, &PointBody::new(3, radius), &states, &times);
    }

    #[test]
    fn a_rotating_rod_is_never_reported_clearer_than_brute_force(
        scene in scene_strategy(),
        (states, times) in path_strategy(3),
        length in 0.05f64..0.4,
    ) {
        check(&scene, &Rod { length }, &states, &times);
    }
}

#[test]
fn a_thin_wall_between_two_states_is_found() {
    // Two states 0.5 m apart along x at constant velocity; a 1 cm wall between them that
    // neither state is near.
    let wall = Scene::new(vec![Obstacle::new(
        Some("wall".into()),
        Shape::Box {
            size: [0.01, 1.0, 1.0],
        },
        Vector3::new(0.25, 0.0, 0.0),
        Vector3::zeros(),
    )
    .unwrap()]);
    let mut s = DMatrix::zeros(6, 2);
    s[(1, 0)] = 0.0;
    s[(0, 1)] = 0.5;
    s[(3, 0)] = 1.0;
    s[(3, 1)] = 1.0;
    let times = [0.0, 0.5];
    let body = PointBody::new(3, 0.0);
    let cert = certify_clearance(&wall, &body, &s, &times, 1e-4)
        .unwrap()
        .unwrap();
    assert!((cert.closest.clearance + 0.005).abs() < 1e-4, "{:?}", cert);
    assert!((cert.closest.fraction - 0.5).abs() < 0.01);
    assert_eq!(cert.closest.obstacle_label, "wall");
    assert!(cert.lower_bound < 0.0);
    // Below a 5 cm margin: the one interval, its closest point inside the wall.
    let below = clearance_below(&wall, &body, &s, &times, 0.05, 1e-4).unwrap();
    assert_eq!(below.len(), 1);
    assert!(below[0].clearance < 0.0 && below[0].fraction > 0.4 && below[0].fraction < 0.6);
    // A path that stays 10 cm short of the wall has nothing below the margin.
    let mut short = s.clone();
    short[(0, 1)] = 0.14;
    short[(3, 0)] = 0.28;
    short[(3, 1)] = 0.28;
    assert!(clearance_below(&wall, &body, &short, &times, 0.05, 1e-4)
        .unwrap()
        .is_empty());
}

#[test]
fn an_empty_scene_has_no_certificate_and_bad_paths_are_refused() {
    let s = DMatrix::zeros(6, 3);
    let t = [0.0, 0.1, 0.2];
    let body = PointBody::new(3, 0.0);
    assert!(certify_clearance(&Scene::empty(), &body, &s, &t, 1e-4)
        .unwrap()
        .is_none());
    let ball = Scene::new(vec![Obstacle::new(
        None,
        Shape::Sphere { radius: 0.1 },
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::zeros(),
    )
    .unwrap()]);
    let mut nan = s.clone();
    nan[(0, 1)] = f64::NAN;
    assert!(certify_clearance(&ball, &body, &nan, &t, 1e-4).is_err());
    assert!(certify_clearance(&ball, &body, &s, &t[..2], 1e-4).is_err());
    assert!(certify_clearance(&ball, &body, &s, &t, 0.0).is_err());
    assert!(certify_clearance(&ball, &body, &s, &[0.0, 0.1, 0.1], 1e-4).is_err());
    // A path at rest 0.9 m from the ball's surface.
    let c = certify_clearance(&ball, &body, &s, &t, 1e-4)
        .unwrap()
        .unwrap();
    assert!((c.closest.clearance - 0.9).abs() < 1e-12);
}

#[test]
fn a_body_without_spheres_and_a_path_of_one_state_are_answered() {
    struct NoSpheres;
    impl Body for NoSpheres {
        fn position_dim(&self) -> usize {
            3
        }
        fn sphere_count(&self) -> usize {
            0
        }
        fn radius(&self, _: usize) -> f64 {
            0.0
        }
        fn centres(&self, _: &[f64], _: &mut [Vector3<f64>], _: Option<&mut [DMatrix<f64>]>) {}
        fn centre_speed_bound(&self, _: usize, _: &[f64]) -> f64 {
            0.0
        }
    }
    let ball = Scene::new(vec![Obstacle::new(
        None,
        Shape::Sphere { radius: 0.1 },
        Vector3::zeros(),
        Vector3::zeros(),
    )
    .unwrap()]);
    let s = DMatrix::zeros(6, 3);
    let t = [0.0, 0.1, 0.2];
    assert!(certify_clearance(&ball, &NoSpheres, &s, &t, 1e-4)
        .unwrap()
        .is_none());
    assert!(clearance_below(&ball, &NoSpheres, &s, &t, 1.0, 1e-4)
        .unwrap()
        .is_empty());
    assert!(
        certify_clearance_per_obstacle(&ball, &NoSpheres, &s, &t, 1e-4)
            .unwrap()
            .is_empty()
    );
    // One state inside the ball: its clearance, at fraction 0 of interval 0.
    let one = DMatrix::zeros(6, 1);
    let body = PointBody::new(3, 0.0);
    let c = certify_clearance(&ball, &body, &one, &[0.0], 1e-4)
        .unwrap()
        .unwrap();
    assert_eq!((c.closest.interval, c.closest.fraction), (0, 0.0));
    assert!((c.closest.clearance + 0.1).abs() < 1e-12);
    let below = clearance_below(&ball, &body, &one, &[0.0], 0.0, 1e-4).unwrap();
    assert_eq!(below.len(), 1);
}

#[test]
fn clearance_below_finds_each_sphere_of_a_rod() {
    // A rod along x sweeping past a ball: its tip dips below 5 cm, its base stays far.
    let ball = Scene::new(vec![Obstacle::new(
        Some("ball".into()),
        Shape::Sphere { radius: 0.05 },
        Vector3::new(0.5, 0.3, 0.0),
        Vector3::zeros(),
    )
    .unwrap()]);
    let rod = Rod { length: 0.3 };
    let mut s = DMatrix::zeros(6, 2);
    // Base from (0, 0) to (0.5, 0) at 1 m/s; the rod points along +y (angle π/2).
    s[(2, 0)] = std::f64::consts::FRAC_PI_2;
    s[(2, 1)] = std::f64::consts::FRAC_PI_2;
    s[(0, 1)] = 0.5;
    s[(3, 0)] = 1.0;
    s[(3, 1)] = 1.0;
    let t = [0.0, 0.5];
    let below = clearance_below(&ball, &rod, &s, &t, 0.05, 1e-4).unwrap();
    assert_eq!(below.len(), 1, "{below:?}");
    assert_eq!(below[0].sphere, 1);
    // The tip passes through (0.5, 0.3) at the end: 1 cm radius inside a 5 cm ball.
    assert!((below[0].clearance + 0.06).abs() < 1e-3, "{:?}", below[0]);
    let all = clearance_below(&ball, &rod, &s, &t, 1.0, 1e-4).unwrap();
    assert_eq!(all.len(), 2);
}
