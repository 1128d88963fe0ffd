//! Every factor's Jacobian against central finite differences at random (seeded) states.

mod common;

use std::sync::Arc;

use clamp_api::{ClearanceRows, Factor, Obstacle, PointBody, Scene, Shape};
use clamp_solvers::factors::{HingeFactor, JointLimitFactor};
use common::*;
use nalgebra::{DMatrix, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

const STEP: f64 = 1e-6;

/// A residual or clearance evaluation: states, output rows, optional Jacobians.
type Eval<'a> = &'a dyn Fn(&DMatrix<f64>, &mut [f64], Option<&mut [DMatrix<f64>]>);

fn random_states(rng: &mut StdRng, d: usize, n: usize, scale: f64) -> DMatrix<f64> {
    DMatrix::from_fn(d, n, |_, _| rng.random_range(-scale..scale))
}

/// Compare analytic and numeric Jacobians of `eval` (residual or clearance) at `x`.
fn check(f: &dyn Factor, x: &DMatrix<f64>, eval: Eval<'_>) {
    let m = f.dim();
    let d = x.nrows();
    let mut r = vec![0.0; m];
    let mut jac = vec![DMatrix::zeros(m, d); f.keys().len()];
    eval(x, &mut r, Some(&mut jac));
    for (p, &key) in f.keys().iter().enumerate() {
        let num = numeric_jacobian(&|xs, out| eval(xs, out, None), x, key, m, STEP);
        let err = (&num - &jac[p]).amax();
        assert!(
            err <= 1e-6 * (1.0 + jac[p].amax()),
            "{} key {key}: |J − J_fd| = {err:e}\nJ = {}\nJ_fd = {num}",
            f.kind(),
            jac[p]
        );
    }
}

fn check_residual(f: &dyn Factor, x: &DMatrix<f64>) {
    check(f, x, &|xs, r, j| f.evaluate(xs, r, j));
}

#[test]
fn prior_and_affine_event_factors() {
    let mut rng = StdRng::seed_from_u64(7);
    let d = 3;
    let prior = constant_velocity(d, 8, &[0.0; 3], &[1.0, 0.5, 0.0], 1.0);
    let events = vec![
        event("start:position=0;0;0,velocity=1;0;0,sigma=0.01"),
        event("goal:position=1;0.5;0,zero_velocity=true"),
        event("via-point:t=0.43,position=0.5;0.2;0.1"),
        event("via-point:t=0.5,position=0.5;0.2;0.1"),
    ];
    let g = graph(&prior, Scene::empty(), 0.0, &events);
    let kinds: Vec<&str> = g.factors.iter().map(|f| f.kind()).collect();
    for k in ["prior", "start", "goal", "via-point"] {
        assert!(kinds.contains(&k), "{kinds:?}");
    }
    for _ in 0..3 {
        let x = random_states(&mut rng, 2 * d, 9, 2.0);
        for f in &g.factors {
            assert!(f.structure().is_affine());
            check_residual(f.as_ref(), &x);
        }
    }
}

fn hinge_scene() -> Arc<Scene> {
    Arc::new(Scene::new(vec![
        Obstacle::new(
            None,
            Shape::Sphere { radius: 0.3 },
            Vector3::zeros(),
            Vector3::zeros(),
        )
        .unwrap(),
        Obstacle::new(
            None,
            Shape::Box {
                size: [0.4, 0.2, 0.6],
            },
            Vector3::new(1.2, 0.0, 0.0),
            Vector3::new(0.1, 0.2, 0.3),
        )
        .unwrap(),
    ]))
}

/// Whether every row of the hinge is away from its kink at `x`.
fn away_from_kinks(f: &HingeFactor, x: &DMatrix<f64>, epsilon: f64) -> bool {
    let mut g = vec![0.0; f.dim()];
    f.clearance(x, &mut g, None);
    g.iter().all(|v| (epsilon - v).abs() > 1e-3 && *v > -0.25)
}

#[test]
fn collision_hinge_at_states_and_between() {
    let mut rng = StdRng::seed_from_u64(11);
    let sdf = hinge_scene();
    let epsilon = 0.4;
    let mut checked = [0usize; 2];
    for d in [2usize, 3, 4] {
        let body = Arc::new(PointBody::new(d, 0.05));
        let at = HingeFactor::at_state(1, epsilon, 0.1, sdf.clone(), body.clone());
        let between = HingeFactor::between(1, 0.25, 3, epsilon, 0.1, sdf.clone(), body.clone());
        for _ in 0..40 {
            let x = random_states(&mut rng, 2 * d, 3, 1.0);
            for (k, f) in [&at, &between].into_iter().enumerate() {
                if !away_from_kinks(f, &x, epsilon) {
                    continue;
                }
                check_residual(f, &x);
                check(f, &x, &|xs, r, j| f.clearance(xs, r, j));
                check(f, &x, &|xs, r, j| {
                    let mut scratch = vec![DMatrix::zeros(f.dim(), xs.nrows()); f.keys().len()];
                    assert!(f
                        .structure()
                        .hinge_arguments(xs, r, j.unwrap_or(&mut scratch)));
                });
                // The hinge is the positive part of its argument.
                let (mut h, mut a) = (vec![0.0; f.dim()], vec![0.0; f.dim()]);
                let mut jac = vec![DMatrix::zeros(f.dim(), 2 * d); f.keys().len()];
                f.evaluate(&x, &mut h, None);
                f.structure().hinge_arguments(&x, &mut a, &mut jac);
                for (hi, ai) in h.iter().zip(&a) {
                    assert!((hi - ai.max(0.0)).abs() < 1e-12, "{h:?} {a:?}");
                }
                checked[k] += 1;
            }
        }
    }
    assert!(checked.iter().all(|&c| c > 20), "{checked:?}");
}

#[test]
fn hinge_is_zero_far_away_and_positive_inside_the_margin() {
    let sdf = hinge_scene();
    let body = Arc::new(PointBody::new(3, 0.0));
    let f = HingeFactor::at_state(0, 0.1, 0.1, sdf, body);
    let mut x = DMatrix::zeros(6, 1);
    x[(0, 0)] = -0.35; // 0.05 from the sphere
    let mut r = [0.0];
    f.evaluate(&x, &mut r, None);
    assert!((r[0] - 0.05).abs() < 1e-12, "{r:?}");
    x[(0, 0)] = -0.6;
    f.evaluate(&x, &mut r, None);
    assert_eq!(r[0], 0.0);
}

/// The joint-limit factor declares itself a hinge: its arguments' Jacobians match them,
/// its residual is their positive part, and rows without limits are never on.
#[test]
fn joint_limit_arguments_are_the_hinges_arguments() {
    let mut rng = StdRng::seed_from_u64(12);
    let inf = f64::INFINITY;
    let f = JointLimitFactor::new(1, vec![-0.5, -inf, -inf], vec![0.5, 0.3, inf], 0.05, 0.01)
        .with_velocity(vec![1.0, 2.0, 0.5], 0.1);
    assert!(f.structure().is_hinge() && f.structure().clearance().is_none());
    let mut checked = 0;
    for _ in 0..200 {
        let x = random_states(&mut rng, 6, 3, 1.0);
        let (mut h, mut a) = (vec![0.0; f.dim()], vec![0.0; f.dim()]);
        let mut jac = vec![DMatrix::zeros(f.dim(), 6); 1];
        f.evaluate(&x, &mut h, None);
        assert!(f.structure().hinge_arguments(&x, &mut a, &mut jac));
        for (hi, ai) in h.iter().zip(&a) {
            assert!((hi - ai.max(0.0)).abs() < 1e-12, "{h:?} {a:?}");
        }
        assert_eq!((a[2], jac[0][(2, 2)]), (-1.0, 0.0), "no limits: never on");
        // Away from the kinks: the arguments switch side midway between two finite
        // limits (here at 0: positions of joint 0, every velocity).
        let x1 = x.column(1);
        let near = [0, 3, 4, 5].iter().any(|&i| x1[i].abs() < 1e-3);
        if near {
            continue;
        }
        check(&f, &x, &|xs, r, j| {
            let mut scratch = vec![DMatrix::zeros(f.dim(), xs.nrows()); 1];
            assert!(f
                .structure()
                .hinge_arguments(xs, r, j.unwrap_or(&mut scratch)));
        });
        checked += 1;
    }
    assert!(checked > 100, "{checked}");
}
