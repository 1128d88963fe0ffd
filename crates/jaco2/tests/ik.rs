//! Inverse kinematics: round trips from random reachable targets, pose targets, limits,
//! continuity with the seed, and clear errors for unreachable targets.

mod common;

use std::f64::consts::{PI, TAU};

use clamp_api::InputKind;
use clamp_jaco2::{jaco2, Ik, IkOptions, IkTarget, Pose, JACO2_HOME};
use nalgebra::Vector3;
use rand::rngs::StdRng;
use rand::SeedableRng;

fn tip(q: &[f64]) -> Pose {
    let arm = jaco2();
    let mut f = vec![Pose::identity(); arm.frame_count()];
    arm.tip_pose(q, &mut f)
}

#[test]
fn position_round_trips_from_random_configurations() {
    let arm = jaco2();
    let mut ik = Ik::new(&arm, IkOptions::default()).unwrap();
    let mut rng = StdRng::seed_from_u64(42);
    for _ in 0..40 {
        let q = common::random_q(&arm, &mut rng);
        let target = tip(&q).translation.vector;
        let sol = ik.solve(&IkTarget::Position(target), &JACO2_HOME).unwrap();
        assert!(arm.within_limits(&sol.q), "{:?}", sol.q);
        let reached = tip(&sol.q).translation.vector;
        assert!((reached - target).norm() < 1e-6, "{target:?}: {reached:?}");
        assert!(sol.position_error < 1e-6);
    }
}

#[test]
fn pose_round_trips_from_random_configurations() {
    let arm = jaco2();
    let mut ik = Ik::new(&arm, IkOptions::default()).unwrap();
    let mut rng = StdRng::seed_from_u64(9);
    for _ in 0..15 {
        let q = common::random_q(&arm, &mut rng);
        let target = tip(&q);
        let sol = ik.solve(&IkTarget::Pose(target), &JACO2_HOME).unwrap();
        let reached = tip(&sol.q);
        assert!((reached.translation.vector - target.translation.vector).norm() < 1e-6);
        let d = (reached.rotation.inverse() * target.rotation).into_inner();
        assert!((d - nalgebra::Matrix3::identity()).amax() < 1e-6, "{d}");
    }
}

#[test]
fn a_near_seed_gives_a_near_solution_and_continuous_joints_do_not_wrap() {
    let arm = jaco2();
    let mut ik = Ik::new(&arm, IkOptions::default()).unwrap();
    // Seed far off in turns of the continuous joints: the solution stays on its branch.
    let mut seed = JACO2_HOME;
    for k in [0, 2, 4, 6] {
        seed[k] += 2.0 * TAU;
    }
    let target = tip(&seed).translation.vector + Vector3::new(0.01, -0.005, 0.008);
    let sol = ik.solve(&IkTarget::Position(target), &seed).unwrap();
    assert_eq!(sol.attempts, 1);
    for (a, b) in sol.q.iter().zip(&seed) {
        assert!((a - b).abs() < 0.2, "{:?} vs {seed:?}", sol.q);
    }
}

#[test]
fn solutions_are_deterministic() {
    let arm = jaco2();
    let target = IkTarget::Position(Vector3::new(-0.2, 0.35, 0.3));
    let a = Ik::new(&arm, IkOptions::default())
        .unwrap()
        .solve(&target, &[PI; 7])
        .unwrap();
    let b = Ik::new(&arm, IkOptions::default())
        .unwrap()
        .solve(&target, &[PI; 7])
        .unwrap();
    assert_eq!(a, b);
}

#[test]
fn a_target_two_metres_away_is_a_clear_error() {
    let arm = jaco2();
    let mut ik = Ik::new(&arm, IkOptions::default()).unwrap();
    let e = ik
        .solve(
            &IkTarget::Position(Vector3::new(2.0, 0.0, 0.2)),
            &JACO2_HOME,
        )
        .unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::InvalidValue));
    let msg = e.to_string();
    assert!(
        msg.contains("out of reach") && msg.contains("at most"),
        "{msg}"
    );
}

#[test]
fn an_unreachable_target_within_the_reach_bound_is_an_error_too() {
    // Straight below the base, inside the table: the joint limits forbid it.
    let arm = jaco2();
    let options = IkOptions {
        restarts: 5,
        ..IkOptions::default()
    };
    let mut ik = Ik::new(&arm, options).unwrap();
    let e = ik
        .solve(
            &IkTarget::Position(Vector3::new(0.0, 0.0, -0.9)),
            &JACO2_HOME,
        )
        .unwrap_err();
    assert!(e.to_string().contains("not reachable"), "{e}");
}

#[test]
fn bad_seeds_and_options_are_refused() {
    let arm = jaco2();
    let mut ik = Ik::new(&arm, IkOptions::default()).unwrap();
    let t = IkTarget::Position(Vector3::new(0.3, 0.0, 0.4));
    let e = ik.solve(&t, &[PI; 6]).unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::DimensionMismatch));
    let nan = IkTarget::Position(Vector3::new(f64::NAN, 0.0, 0.4));
    assert_eq!(
        ik.solve(&nan, &JACO2_HOME).unwrap_err().input_kind(),
        Some(InputKind::NonFinite)
    );
    let bad = IkOptions {
        tolerance: 0.0,
        ..IkOptions::default()
    };
    let e = Ik::new(&arm, bad).unwrap_err();
    assert!(e.to_string().contains("tolerance"), "{e}");
}

/// `ik --initial nan,...` said "found 7 values, expected 7": a NaN seed or configuration
/// is named as not finite, with its joint; a wrong count is a dimension mismatch.
#[test]
fn a_nan_seed_or_configuration_is_named_as_not_finite() {
    let arm = jaco2();
    let mut ik = Ik::new(&arm, IkOptions::default()).unwrap();
    let mut seed = JACO2_HOME.to_vec();
    seed[2] = f64::NAN;
    let target = IkTarget::Position(tip(&JACO2_HOME).translation.vector);
    let e = ik.solve(&target, &seed).unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::NonFinite), "{e}");
    let s = e.to_string();
    assert!(
        s.starts_with("IK seed: field `q3`") && s.contains("NaN"),
        "{s}"
    );
    let e = ik.solve(&target, &seed[..6]).unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::DimensionMismatch), "{e}");
    assert!(e.to_string().contains("found 6 values, expected 7"), "{e}");
    let times = [0.0, 0.5, 1.0];
    let e = clamp_jaco2::straight_joint_path(&arm, &seed, &JACO2_HOME, &times).unwrap_err();
    assert!(
        e.to_string().starts_with("configuration: field `q3`"),
        "{e}"
    );
}
