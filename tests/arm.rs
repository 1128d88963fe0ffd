//! Whole-arm reproduction through `clamp::arm`: in the scene, where the straight
//! joint-space path sweeps the elbow through a box, the gauss-newton solution is
//! certified collision-free for every body sphere (along the joint-space Hermite curve),
//! starts at the start configuration and ends at the
//! end-effector goal; the end-effector path is the forward kinematics of the joint path;
//! bad input is refused naming its origin.

#[path = "../crates/jaco2/tests/support/arm.rs"]
mod sweep;

use std::sync::Arc;

use clamp::api::nalgebra::{DMatrix, DVector, Vector3};
use clamp::api::registry::{PluginSpec, Registry};
use clamp::api::{GaussMarkovPrior, Likelihood, Scene, TaskMap, Transition};
use clamp::arm::{ArmProblem, ArmSetup, InitialGuess, ALTERNATIVE_ENDPOINTS};
use clamp::jaco2::{Endpoint, JACO2_HOME};
use clamp::reproduction::obstacle_clearances;
use clamp::solvers::problem::ArmParams;
use sweep::{min_sphere_clearance, Sweep, GOAL_Q};

const CHECKS: usize = 4;

fn hinge() -> Box<dyn Likelihood> {
    let word = format!("collision-hinge:epsilon=0.03,sigma=0.005,checks_between={CHECKS}");
    Registry::global()
        .unwrap()
        .likelihood(&PluginSpec::parse_word(&word, "--event").unwrap())
        .unwrap()
}

fn problem(sweep: &Sweep, initial: InitialGuess) -> ArmProblem {
    let mut p = ArmProblem::new(
        Endpoint::Configuration(JACO2_HOME.to_vec()),
        Endpoint::Position(sweep.goal_tip),
    );
    p.events.push(hinge());
    p.params = ArmParams {
        qc: 0.1,
        ..ArmParams::default()
    };
    p.initial = initial;
    p
}

fn gauss_newton() -> Box<dyn clamp::api::MapSolver> {
    Registry::global()
        .unwrap()
        .solver(
            &PluginSpec::parse_word("gauss-newton:relative_tolerance=1e-2", "--solver").unwrap(),
        )
        .unwrap()
}

fn min_clearance(sweep: &Sweep, joints: &clamp::api::Trajectory) -> f64 {
    obstacle_clearances(
        &sweep.scene,
        sweep.body.as_ref(),
        joints.states(),
        joints.times(),
    )
    .unwrap()
    .iter()
    .map(|c| c.clearance)
    .fold(f64::INFINITY, f64::min)
}

/// Solve the sweep from `initial`; the straight guess runs to the goal configuration (its
/// line sweeps the elbow through the box), the IK guess to the end-effector goal.
fn solve_and_check(initial: InitialGuess, states: usize) {
    let sweep = Sweep::new(states, true);
    let mut p = problem(&sweep, initial);
    if initial == InitialGuess::Straight {
        p.goal = Endpoint::Configuration(GOAL_Q.to_vec());
    }
    let mut setup = ArmSetup::new(&sweep.prior, sweep.scene.clone(), p).unwrap();
    let before = min_clearance(&sweep, &setup.initial_trajectory().unwrap());
    if initial == InitialGuess::Straight {
        assert!(before < -0.02, "the straight path should collide: {before}");
    }
    let out = setup.solve(gauss_newton().as_ref()).unwrap();
    assert!(out.report.converged, "{:?}", out.report);
    let after = min_clearance(&sweep, &out.joints);
    assert!(after >= 0.0, "{initial:?}: clearance {after}");
    assert!(
        out.assessment.collision_free(),
        "{:?}",
        out.assessment.verdict
    );

    let joints = &out.joints;
    assert_eq!(joints.names()[0], "q1");
    assert_eq!(joints.velocity_names()[6], "dq7");
    assert_eq!(joints.len(), states);
    for (k, home) in JACO2_HOME.iter().enumerate() {
        assert!((joints.state(0)[k] - home).abs() < 1e-2, "start joint {k}");
    }
    // The end-effector path is the task map of every joint state, and ends at the goal.
    let ee = &out.end_effector;
    assert_eq!(ee.names(), ["x", "y", "z"]);
    assert_eq!(ee.times(), joints.times());
    let mut y = [0.0; 6];
    for i in 0..states {
        sweep.robot.map(joints.state(i), &mut y, None);
        assert_eq!(ee.state(i), y, "state {i}");
    }
    let last = ee.position(states - 1);
    assert!((Vector3::from_column_slice(last) - sweep.goal_tip).norm() < 1e-2);
    for kind in [
        "prior",
        "gp-prior",
        "joint-limit",
        "start",
        "goal",
        "collision-hinge",
    ] {
        assert!(out.cost_by_kind.iter().any(|(k, _)| k == kind), "{kind}");
    }
    let total: f64 = out.cost_by_kind.iter().map(|(_, c)| c).sum();
    assert_eq!(out.total_cost(), total);
}

#[test]
fn gauss_newton_from_the_straight_joint_line_clears_the_box_with_every_sphere() {
    solve_and_check(InitialGuess::Straight, 11);
}

#[test]
fn gauss_newton_from_the_mean_path_ik_clears_the_box_with_every_sphere() {
    solve_and_check(InitialGuess::Ik, 11);
}

#[test]
fn certified_sphere_clearances_are_never_above_the_sampled_minimum() {
    let sweep = Sweep::new(7, true);
    let setup = ArmSetup::new(
        &sweep.prior,
        sweep.scene.clone(),
        problem(&sweep, InitialGuess::Straight),
    )
    .unwrap();
    let traj = setup.initial_trajectory().unwrap();
    let per = obstacle_clearances(
        &sweep.scene,
        sweep.body.as_ref(),
        traj.states(),
        traj.times(),
    )
    .unwrap();
    assert_eq!(per.len(), sweep.scene.obstacles().len());
    let certified = per
        .iter()
        .map(|c| c.clearance)
        .fold(f64::INFINITY, f64::min);
    for checks in [0, 1, 4, 50] {
        let (min, _) = min_sphere_clearance(
            sweep.body.as_ref(),
            sweep.scene.as_ref(),
            traj.states(),
            traj.times(),
            checks,
        );
        assert!(certified <= min + 1e-4, "{checks}: {certified} vs {min}");
    }
    assert!(per.iter().all(|c| c.lower_bound <= c.clearance));
}

#[test]
fn the_straight_guess_meets_both_configurations() {
    let sweep = Sweep::new(5, false);
    let mut p = problem(&sweep, InitialGuess::Straight);
    p.goal = Endpoint::Configuration(GOAL_Q.to_vec());
    let setup = ArmSetup::new(&sweep.prior, Arc::new(Scene::empty()), p).unwrap();
    let x = setup.initial();
    assert!((x - &sweep.straight).amax() < 1e-12);
}

fn message(sweep: &Sweep, p: ArmProblem) -> String {
    match ArmSetup::new(&sweep.prior, sweep.scene.clone(), p) {
        Ok(_) => panic!("accepted bad input"),
        Err(e) => {
            assert!(e.is_bad_input(), "{e}");
            e.to_string()
        }
    }
}

#[test]
fn bad_input_is_refused_naming_its_origin() {
    let sweep = Sweep::new(5, true);
    let mut p = problem(&sweep, InitialGuess::Ik);
    p.start = Endpoint::Configuration(vec![0.0; 7]);
    p.start_origin = "--start-q".into();
    let e = message(&sweep, p);
    assert!(e.contains("--start-q") && e.contains("q2"), "{e}");

    let mut p = problem(&sweep, InitialGuess::Ik);
    p.start = Endpoint::Configuration(vec![4.0; 6]);
    assert!(message(&sweep, p).contains("6 values"));

    let mut p = problem(&sweep, InitialGuess::Straight);
    p.goal = Endpoint::Position(Vector3::new(3.0, 0.0, 0.5));
    p.goal_origin = "--goal".into();
    let e = message(&sweep, p);
    assert!(e.contains("--goal") && e.contains("reach"), "{e}");

    let mut p = problem(&sweep, InitialGuess::Ik);
    p.goal = Endpoint::Position(Vector3::new(f64::NAN, 0.0, 0.5));
    assert!(message(&sweep, p).contains("finite"));

    // The goal inside the sweep box.
    let inside = sweep.scene.obstacles()[0].position();
    let mut p = problem(&sweep, InitialGuess::Ik);
    p.goal = Endpoint::Position(*inside);
    assert!(message(&sweep, p).contains("inside an obstacle"));

    // A prior over two coordinates is not an end-effector prior.
    let tr = Transition {
        phi: DMatrix::identity(4, 4),
        u: DVector::zeros(4),
        q: DMatrix::identity(4, 4),
    };
    let flat = GaussMarkovPrior::new(
        "flat",
        vec!["x".into(), "y".into()],
        vec![0.0, 1.0],
        DVector::zeros(4),
        DMatrix::identity(4, 4),
        vec![tr],
    )
    .unwrap();
    let e = ArmSetup::new(
        &flat,
        sweep.scene.clone(),
        problem(&sweep, InitialGuess::Ik),
    )
    .err()
    .unwrap();
    assert!(e.is_bad_input() && e.to_string().contains("3"), "{e}");
}

/// An invalid first solution (here: one iteration, not converged) is solved again from the
/// other initial guess and between the alternative configurations, and the reproduction
/// says so; `retry = false` keeps the first.
#[test]
fn an_invalid_solution_is_retried_from_the_other_guess() {
    let sweep = Sweep::new(11, true);
    let one_step = Registry::global()
        .unwrap()
        .solver(&PluginSpec::parse_word("gauss-newton:max_iterations=1", "--solver").unwrap())
        .unwrap();
    let mut setup = ArmSetup::new(
        &sweep.prior,
        sweep.scene.clone(),
        problem(&sweep, InitialGuess::Ik),
    )
    .unwrap();
    let r = setup.solve(one_step.as_ref()).unwrap();
    assert!(!r.assessment.verdict.valid);
    // Both guesses between the quickest configurations, then straight lines between
    // each alternative pair.
    assert!(
        (2..=2 + ALTERNATIVE_ENDPOINTS).contains(&r.attempts),
        "{}",
        r.attempts
    );
    assert!(r.endpoints < r.attempts - 1);
    let mut p = problem(&sweep, InitialGuess::Ik);
    p.retry = false;
    let mut setup = ArmSetup::new(&sweep.prior, sweep.scene.clone(), p).unwrap();
    let first = setup.solve(one_step.as_ref()).unwrap();
    assert_eq!((first.attempts, first.initial), (1, InitialGuess::Ik));
    // The kept one of two invalid solutions is the cheaper.
    let mut p = problem(&sweep, InitialGuess::Straight);
    p.retry = false;
    let mut setup = ArmSetup::new(&sweep.prior, sweep.scene.clone(), p).unwrap();
    let other = setup.solve(one_step.as_ref()).unwrap();
    let cheaper = if other.total_cost() < first.total_cost() {
        InitialGuess::Straight
    } else {
        InitialGuess::Ik
    };
    // The kept one of the invalid solutions is the cheapest.
    let cheapest = first.total_cost().min(other.total_cost());
    assert!(r.total_cost() <= cheapest + 1e-9);
    if r.endpoints == 0 {
        assert_eq!(r.initial, cheaper);
        assert!((r.total_cost() - cheapest).abs() < 1e-9);
    }
    // A valid first solution is kept without a second solve.
    let mut setup = ArmSetup::new(
        &sweep.prior,
        sweep.scene.clone(),
        problem(&sweep, InitialGuess::Ik),
    )
    .unwrap();
    let good = setup.solve(gauss_newton().as_ref()).unwrap();
    assert!(
        good.assessment.verdict.valid,
        "{:?}",
        good.assessment.verdict.why
    );
    assert_eq!((good.attempts, good.initial), (1, InitialGuess::Ik));
    // The same set-up solved again still retries an invalid solution.
    let again = setup.solve(one_step.as_ref()).unwrap();
    assert!(again.attempts >= 2, "{}", again.attempts);
}
