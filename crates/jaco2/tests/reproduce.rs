//! Whole-arm reproduction of the JACO2: the straight joint-space path sweeps the elbow
//! through a box; the MAP trajectory (both solvers) is collision-free for every body
//! sphere at every state and on the Hermite checks between states, measured with the
//! exact scene distance, and meets the start configuration and the end-effector goal.

#[path = "support/arm.rs"]
mod arm;

use arm::{min_sphere_clearance, Sweep};
use clamp_api::registry::{PluginSpec, Registry};
use clamp_api::{Likelihood, TaskMap};
use clamp_jaco2::{mean_path_ik, Endpoint, IkOptions, JACO2_HOME};
use nalgebra::{DMatrix, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

const CHECKS: usize = 4;

fn event(word: &str) -> Box<dyn Likelihood> {
    Registry::global()
        .unwrap()
        .likelihood(&PluginSpec::parse_word(word, "--event").unwrap())
        .unwrap()
}

fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(";")
}

fn events(sweep: &Sweep) -> Vec<Box<dyn Likelihood>> {
    vec![
        event(&format!("start:position={}", list(&JACO2_HOME))),
        event(&format!(
            "goal:position={}",
            list(sweep.goal_tip.as_slice())
        )),
        event(&format!(
            "collision-hinge:epsilon=0.03,sigma=0.005,checks_between={CHECKS}"
        )),
    ]
}

fn tip(sweep: &Sweep, x: &DMatrix<f64>, i: usize) -> Vector3<f64> {
    let mut y = [0.0; 6];
    sweep.robot.map(x.column(i).as_slice(), &mut y, None);
    Vector3::new(y[0], y[1], y[2])
}

fn solve_and_check(solver: &str, initial: &str, states: usize) {
    let sweep = Sweep::new(states, true);
    let graph = sweep.graph(&events(&sweep));
    let x0 = match initial {
        "straight" => sweep.straight.clone(),
        _ => mean_path_ik(
            &sweep.robot,
            &sweep.prior,
            Some(&Endpoint::Configuration(JACO2_HOME.to_vec())),
            Some(&Endpoint::Position(sweep.goal_tip)),
            &JACO2_HOME,
            IkOptions::default(),
        )
        .unwrap(),
    };
    let (before, _) = min_sphere_clearance(
        sweep.body.as_ref(),
        sweep.scene.as_ref(),
        &x0,
        &sweep.times,
        CHECKS,
    );
    if initial == "straight" {
        assert!(before < -0.02, "the straight path should collide: {before}");
    }
    let s = Registry::global()
        .unwrap()
        .solver(&PluginSpec::parse_word(solver, "--solver").unwrap())
        .unwrap()
        .solve(&graph, &x0)
        .unwrap();
    assert!(s.report.converged, "{:?}", s.report);
    let (after, at) = min_sphere_clearance(
        sweep.body.as_ref(),
        sweep.scene.as_ref(),
        &s.states,
        &sweep.times,
        CHECKS,
    );
    assert!(
        after >= 0.0,
        "{solver} from {initial}: clearance {after} at state {at}"
    );
    for (k, home) in JACO2_HOME.iter().enumerate() {
        assert!((s.states[(k, 0)] - home).abs() < 1e-2, "start joint {k}");
    }
    let last = sweep.times.len() - 1;
    assert!((tip(&sweep, &s.states, last) - sweep.goal_tip).norm() < 1e-2);
    // Joint limits hold up to the hinge's σ at every state.
    for i in 0..=last {
        for (k, j) in sweep.robot.joints().iter().enumerate() {
            let q = s.states[(k, i)];
            assert!(
                q >= j.lower - 1e-2 && q <= j.upper + 1e-2,
                "state {i} joint {k}: {q}"
            );
        }
    }
    eprintln!(
        "{solver} from {initial}, {states} states: {} iterations, clearance {after:.4} at {at}",
        s.report.iterations
    );
}

#[test]
fn gauss_newton_from_the_straight_path_avoids_the_box_with_every_sphere() {
    solve_and_check("gauss-newton:relative_tolerance=1e-2", "straight", 11);
}

#[test]
fn gauss_newton_from_the_mean_path_ik_avoids_the_box() {
    solve_and_check("gauss-newton:relative_tolerance=1e-2", "mean-ik", 11);
}

#[test]
fn clarabel_sqp_from_the_straight_path_avoids_the_box() {
    // Five states (the box sits at the middle one) and a loose merit tolerance keep the
    // debug run short; spheres more than 5 cm beyond ε_hard stay out of the subproblems.
    solve_and_check(
        "clarabel-sqp:epsilon=0.01,relative_tolerance=5e-2,activation=0.05,max_iterations=40",
        "straight",
        5,
    );
}

#[test]
fn every_factor_of_the_arm_graph_matches_central_differences() {
    let sweep = Sweep::new(6, true);
    let graph = sweep.graph(&events(&sweep));
    let mut rng = StdRng::seed_from_u64(5);
    let h = 1e-6;
    for _ in 0..2 {
        let x = DMatrix::from_fn(14, 6, |r, c| {
            sweep.straight[(r, c)] + rng.random_range(-0.3..0.3)
        });
        for f in &graph.factors {
            let m = f.dim();
            let mut r = vec![0.0; m];
            let mut jac = vec![DMatrix::zeros(m, 14); f.keys().len()];
            f.evaluate(&x, &mut r, Some(&mut jac));
            for (p, &key) in f.keys().iter().enumerate() {
                let mut num = DMatrix::zeros(m, 14);
                let (mut rp, mut rm) = (vec![0.0; m], vec![0.0; m]);
                for c in 0..14 {
                    let (mut xp, mut xm) = (x.clone(), x.clone());
                    xp[(c, key)] += h;
                    xm[(c, key)] -= h;
                    f.evaluate(&xp, &mut rp, None);
                    f.evaluate(&xm, &mut rm, None);
                    for i in 0..m {
                        num[(i, c)] = (rp[i] - rm[i]) / (2.0 * h);
                    }
                }
                let err = (&num - &jac[p]).amax();
                assert!(
                    err <= 1e-5 * (1.0 + jac[p].amax()),
                    "{} key {key}: {err:e}",
                    f.kind()
                );
            }
        }
    }
    let kinds: Vec<&str> = graph.factors.iter().map(|f| f.kind()).collect();
    for k in [
        "prior",
        "gp-prior",
        "joint-limit",
        "start",
        "goal",
        "collision-hinge",
    ] {
        assert!(kinds.contains(&k), "{k}");
    }
}
