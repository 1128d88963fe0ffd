//! Whole-arm factors on a toy two-joint arm (a planar two-link arm lifted by `0.3 q2`):
//! the prior through a task map, the joint-space GP prior, the joint-limit hinge and
//! task-space start/goal events — Jacobians against central differences at random
//! (seeded) states, assembly checks, and a small solve.

mod common;

use std::sync::Arc;

use clamp_api::jacobian_check::{check_jacobians, JacobianCheck};
use clamp_api::{Body, Factor, InputKind, Likelihood, MapSolver, Scene, TaskMap};
use clamp_solvers::events::{GoalEvent, StartEvent, Target};
use clamp_solvers::factors::{GP_PRIOR_KIND, JOINT_LIMIT_KIND};
use clamp_solvers::problem::{assemble_arm, ArmParams, Joints};
use clamp_solvers::{Acceleration, GaussNewton, GaussNewtonParams};
use common::*;
use nalgebra::{DMatrix, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

const L1: f64 = 0.6;
const L2: f64 = 0.4;

/// The toy arm: tip `[L1 c1 + L2 c12, L1 s1 + L2 s12, 0.3 q2]`, one sphere at the tip.
struct ToyArm;

impl ToyArm {
    fn tip(q: &[f64]) -> (Vector3<f64>, DMatrix<f64>) {
        let (c1, s1) = (q[0].cos(), q[0].sin());
        let (c12, s12) = ((q[0] + q[1]).cos(), (q[0] + q[1]).sin());
        let p = Vector3::new(L1 * c1 + L2 * c12, L1 * s1 + L2 * s12, 0.3 * q[1]);
        let j = DMatrix::from_row_slice(
            3,
            2,
            &[
                -L1 * s1 - L2 * s12,
                -L2 * s12,
                L1 * c1 + L2 * c12,
                L2 * c12,
                0.0,
                0.3,
            ],
        );
        (p, j)
    }
}

impl TaskMap for ToyArm {
    fn joint_position_dim(&self) -> usize {
        2
    }

    fn task_position_dim(&self) -> usize {
        3
    }

    fn map(&self, x: &[f64], y: &mut [f64], jacobian: Option<&mut DMatrix<f64>>) {
        let (p, j) = Self::tip(&x[..2]);
        let v = &j * nalgebra::DVector::from_row_slice(&x[2..4]);
        y[..3].copy_from_slice(p.as_slice());
        y[3..6].copy_from_slice(v.as_slice());
        if let Some(out) = jacobian {
            let (c1, s1) = (x[0].cos(), x[0].sin());
            let (c12, s12) = ((x[0] + x[1]).cos(), (x[0] + x[1]).sin());
            let w = x[2] + x[3];
            out.fill(0.0);
            out.view_mut((0, 0), (3, 2)).copy_from(&j);
            out.view_mut((3, 2), (3, 2)).copy_from(&j);
            // ∂(J q̇)/∂q.
            out[(3, 0)] = -L1 * c1 * x[2] - L2 * c12 * w;
            out[(3, 1)] = -L2 * c12 * w;
            out[(4, 0)] = -L1 * s1 * x[2] - L2 * s12 * w;
            out[(4, 1)] = -L2 * s12 * w;
        }
    }
}

impl Body for ToyArm {
    fn position_dim(&self) -> usize {
        2
    }

    fn sphere_count(&self) -> usize {
        1
    }

    fn radius(&self, _k: usize) -> f64 {
        0.05
    }

    fn centre_speed_bound(&self, _k: usize, rates: &[f64]) -> f64 {
        (L1 + L2) * rates[0] + L2.hypot(0.3) * rates[1]
    }

    fn centres(&self, q: &[f64], c: &mut [Vector3<f64>], jac: Option<&mut [DMatrix<f64>]>) {
        let (p, j) = Self::tip(q);
        c[0] = p;
        if let Some(out) = jac {
            out[0].copy_from(&j);
        }
    }

    fn task_map(&self) -> Option<Arc<dyn TaskMap>> {
        Some(Arc::new(ToyArm))
    }
}

fn joints() -> Joints {
    Joints {
        names: vec!["q1".into(), "q2".into()],
        lower: vec![f64::NEG_INFINITY, -2.0],
        upper: vec![f64::INFINITY, 2.0],
        velocity: vec![1.0, 1.0],
    }
}

/// The factor's residual is finite and its Jacobians pass the public check
/// ([`clamp_api::jacobian_check`]) at `x`.
fn check(f: &dyn Factor, x: &DMatrix<f64>) {
    let mut r = vec![0.0; f.dim()];
    f.evaluate(x, &mut r, None);
    assert!(r.iter().all(|v| v.is_finite()));
    let tight = JacobianCheck {
        step: 1e-6,
        tolerance: 1e-6,
    };
    if let Err(e) = check_jacobians(f, x, &tight) {
        panic!("{e}");
    }
}

#[test]
fn the_toy_task_map_is_differentiated_right() {
    let mut rng = StdRng::seed_from_u64(3);
    for _ in 0..5 {
        let x: Vec<f64> = (0..4).map(|_| rng.random_range(-2.0..2.0)).collect();
        let states = DMatrix::from_column_slice(4, 1, &x);
        let eval = |xs: &DMatrix<f64>, out: &mut [f64]| ToyArm.map(xs.as_slice(), out, None);
        let num = numeric_jacobian(&eval, &states, 0, 6, 1e-6);
        let mut j = DMatrix::zeros(6, 4);
        ToyArm.map(&x, &mut [0.0; 6], Some(&mut j));
        assert!((num - j).amax() < 1e-8);
    }
}

#[test]
fn every_arm_factor_matches_central_differences() {
    let mut rng = StdRng::seed_from_u64(17);
    let prior = constant_velocity(3, 6, &[0.5, 0.5, 0.0], &[0.0, 0.3, 0.1], 1.0);
    let scene = boxes(&[([0.3, 0.6, 0.2], [0.2, 0.2, 0.2])]);
    let events = vec![
        event("start:position=0.6;0.5;0.1,velocity=0;0.1;0,sigma=0.01"),
        event("goal:position=0.2;1.1"),
        event("goal:position=-0.5;0.4;0.0,zero_velocity=true"),
        event("collision-hinge:epsilon=2,sigma=0.1,checks_between=2"),
    ];
    let params = ArmParams {
        velocity_limits: true,
        ..ArmParams::default()
    };
    let g = assemble_arm(
        &prior,
        Arc::new(scene),
        Arc::new(ToyArm),
        &joints(),
        &events,
        &params,
    )
    .unwrap();
    assert_eq!(g.state_dim, 4);
    let kinds: Vec<&str> = g.factors.iter().map(|f| f.kind()).collect();
    for k in [
        "prior",
        GP_PRIOR_KIND,
        JOINT_LIMIT_KIND,
        "start",
        "goal",
        "collision-hinge",
    ] {
        assert!(kinds.contains(&k), "{k} missing in {kinds:?}");
    }
    assert_eq!(kinds.iter().filter(|k| **k == "goal").count(), 2);
    for _ in 0..3 {
        // Positions beyond the q2 limits and velocities beyond theirs, so hinges are active.
        let x = DMatrix::from_fn(4, 7, |_, _| rng.random_range(-2.5..2.5));
        for f in &g.factors {
            check(f.as_ref(), &x);
        }
    }
}

#[test]
fn assembly_refuses_bodies_without_a_task_map_and_bad_settings() {
    let prior = constant_velocity(3, 4, &[0.5, 0.5, 0.0], &[0.0; 3], 1.0);
    let point = Arc::new(clamp_api::PointBody::new(2, 0.0));
    let sdf = Arc::new(Scene::empty());
    let e = assemble_arm(
        &prior,
        sdf.clone(),
        point,
        &joints(),
        &[],
        &ArmParams::default(),
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("no task map"), "{e}");
    let flat = constant_velocity(2, 4, &[0.5, 0.5], &[0.0; 2], 1.0);
    let e = assemble_arm(
        &flat,
        sdf.clone(),
        Arc::new(ToyArm),
        &joints(),
        &[],
        &ArmParams::default(),
    )
    .err()
    .unwrap();
    assert!(
        e.is_bad_input() && e.to_string().contains("3 coordinates"),
        "{e}"
    );
    let bad = ArmParams {
        qc: -1.0,
        ..ArmParams::default()
    };
    let e = assemble_arm(&prior, sdf.clone(), Arc::new(ToyArm), &joints(), &[], &bad)
        .err()
        .unwrap();
    assert!(e.to_string().contains("qc"), "{e}");
    let wide = ArmParams {
        limit_epsilon: 2.5,
        ..ArmParams::default()
    };
    assert!(assemble_arm(&prior, sdf.clone(), Arc::new(ToyArm), &joints(), &[], &wide).is_err());
    // A task-space goal inside an obstacle.
    let inside = boxes(&[([0.5, 0.5, 0.0], [0.2, 0.2, 0.2])]);
    let e = assemble_arm(
        &prior,
        Arc::new(inside),
        Arc::new(ToyArm),
        &joints(),
        &[event("goal:position=0.5;0.5;0.0")],
        &ArmParams::default(),
    )
    .err()
    .unwrap();
    assert!(
        e.is_bad_input() && e.to_string().contains("inside an obstacle"),
        "{e}"
    );
}

#[test]
fn the_toy_arm_reaches_a_task_space_goal() {
    // The prior's mean stands still at the start's tip; the goal (the tip at q = (1, 0.5))
    // pulls the tip elsewhere.
    let prior = constant_velocity(3, 10, &[0.8519, 0.4643, 0.15], &[0.0; 3], 1.0);
    let events = vec![
        event("start:position=0.3;0.5"),
        event("goal:position=0.35248;0.90388;0.15"),
    ];
    let g = assemble_arm(
        &prior,
        Arc::new(Scene::empty()),
        Arc::new(ToyArm),
        &joints(),
        &events,
        &ArmParams::default(),
    )
    .unwrap();
    let mut x0 = DMatrix::zeros(4, 11);
    for i in 0..11 {
        x0[(0, i)] = 0.3;
        x0[(1, i)] = 0.5;
    }
    // The mapped factors curve: `auto` bends the steps; plain steps get there too.
    assert!(Acceleration::Auto.applies_to(&g));
    let mut costs = Vec::new();
    for acceleration in [Acceleration::Auto, Acceleration::Off] {
        let solver = GaussNewton {
            params: GaussNewtonParams {
                acceleration,
                ..GaussNewtonParams::default()
            },
        };
        let s = solver.solve(&g, &x0).unwrap();
        assert!(s.report.converged, "{acceleration:?}: {:?}", s.report);
        assert!(
            s.report.cost.windows(2).all(|w| w[1] <= w[0]),
            "{:?}",
            s.report.cost
        );
        let mut y = [0.0; 6];
        ToyArm.map(s.states.column(10).as_slice(), &mut y, None);
        assert!(
            (Vector3::new(y[0], y[1], y[2]) - Vector3::new(0.35248, 0.90388, 0.15)).norm() < 1e-3,
            "{acceleration:?}: {y:?} {:?} {:?}",
            s.report,
            clamp_solvers::linearize::cost_by_kind(&g, &s.states)
        );
        assert!((s.states[(0, 0)] - 0.3).abs() < 1e-2 && (s.states[(1, 0)] - 0.5).abs() < 1e-2);
        costs.push(*s.report.cost.last().unwrap());
    }
    assert!((costs[0] - costs[1]).abs() <= 1e-4 * costs[1], "{costs:?}");
}

/// The start and goal factors' residuals of `events` assembled on the toy arm, at `x`.
fn endpoint_residuals(
    events: &[Box<dyn Likelihood>],
    x: &DMatrix<f64>,
) -> clamp_api::Result<Vec<Vec<f64>>> {
    let prior = constant_velocity(3, 4, &[0.5, 0.5, 0.0], &[0.0; 3], 1.0);
    let g = assemble_arm(
        &prior,
        Arc::new(Scene::empty()),
        Arc::new(ToyArm),
        &joints(),
        events,
        &ArmParams::default(),
    )?;
    Ok(g.factors
        .iter()
        .filter(|f| matches!(f.kind(), "start" | "goal"))
        .map(|f| {
            let mut r = vec![0.0; f.dim()];
            f.evaluate(x, &mut r, None);
            r
        })
        .collect())
}

#[test]
fn typed_targets_build_the_factors_their_words_do() {
    let mut rng = StdRng::seed_from_u64(5);
    let x = DMatrix::from_fn(4, 5, |_, _| rng.random_range(-2.0..2.0));
    let tip = Target::Task(vec![0.6, 0.5, 0.1]);
    let rest = Target::State(vec![0.3, 0.5]);
    let typed: Vec<Box<dyn Likelihood>> = vec![
        Box::new(StartEvent::at(&tip, "code", "start").unwrap()),
        Box::new(GoalEvent::at(&rest, "code", "goal").unwrap()),
    ];
    let typed = endpoint_residuals(&typed, &x).unwrap();
    for words in [
        ["start:position=0.6;0.5;0.1", "goal:position=0.3;0.5"],
        [
            "start:position=0.6;0.5;0.1,space=task",
            "goal:position=0.3;0.5,space=state",
        ],
    ] {
        let from_words = endpoint_residuals(&[event(words[0]), event(words[1])], &x).unwrap();
        assert_eq!(typed, from_words, "{words:?}");
    }
    // The task start measures the tip (3 rows), the state goal the joints (2 rows).
    assert_eq!(typed[0].len(), 3);
    assert_eq!(typed[1].len(), 2);
    let (p, _) = ToyArm::tip(&[x[(0, 0)], x[(1, 0)]]);
    assert!(
        (typed[0][0] - (p[0] - 0.6)).abs() < 1e-12,
        "{typed:?} {p:?}"
    );
    assert!((typed[1][1] - (x[(1, 4)] - 0.5)).abs() < 1e-12, "{typed:?}");
    // With velocity and sigma given in code.
    let moving = StartEvent::new(&tip, Some(&[0.0, 0.1, 0.0]), 0.01, "code", "start").unwrap();
    let word = event("start:position=0.6;0.5;0.1,velocity=0;0.1;0,sigma=0.01");
    assert_eq!(
        endpoint_residuals(&[Box::new(moving)], &x).unwrap(),
        endpoint_residuals(&[word], &x).unwrap()
    );
}

#[test]
fn a_target_is_never_reinterpreted_by_its_length() {
    let x = DMatrix::zeros(4, 5);
    let bad = |target: Target| {
        let e: Vec<Box<dyn Likelihood>> = vec![Box::new(
            StartEvent::at(&target, "case.toml", "case[0].start").unwrap(),
        )];
        endpoint_residuals(&e, &x).expect_err("refused")
    };
    // Three values in the state space of a two-joint arm: not silently the tip.
    let e = bad(Target::State(vec![0.6, 0.5, 0.1]));
    assert_eq!(e.input_kind(), Some(InputKind::DimensionMismatch), "{e}");
    assert!(e.to_string().contains("case[0].start.position"), "{e}");
    // Two values as a task position: the tip has three coordinates.
    let e = bad(Target::Task(vec![0.3, 0.5]));
    assert_eq!(e.input_kind(), Some(InputKind::DimensionMismatch), "{e}");
    assert!(e.to_string().contains("3 task coordinates"), "{e}");
    // A task target on a body without a task map names `space`.
    let prior = constant_velocity(3, 4, &[0.5, 0.5, 0.0], &[0.0; 3], 1.0);
    let start = StartEvent::at(&Target::Task(vec![0.1, 0.2, 0.3]), "case.toml", "s").unwrap();
    let e = clamp_solvers::problem::assemble(
        &prior,
        Arc::new(Scene::empty()),
        Arc::new(clamp_api::PointBody::new(3, 0.0)),
        &[Box::new(start) as Box<dyn Likelihood>],
    )
    .err()
    .unwrap();
    assert!(e.is_bad_input() && e.to_string().contains("s.space"), "{e}");
    // Values a file could not hold are refused in code too, naming the field.
    for (target, kind) in [
        (Target::State(vec![f64::NAN, 0.5]), InputKind::NonFinite),
        (
            Target::Task(vec![0.1, f64::INFINITY, 0.0]),
            InputKind::NonFinite,
        ),
    ] {
        let e = GoalEvent::at(&target, "case.toml", "case[0].goal")
            .err()
            .unwrap();
        assert_eq!(e.input_kind(), Some(kind), "{e}");
        assert!(e.to_string().contains("case[0].goal.position"), "{e}");
    }
    let e = GoalEvent::new(&Target::State(vec![0.0, 0.0]), false, -1.0, "code", "")
        .err()
        .unwrap();
    assert!(e.is_bad_input() && e.to_string().contains("sigma"), "{e}");
}
