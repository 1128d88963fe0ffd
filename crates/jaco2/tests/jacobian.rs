//! Jacobians against central finite differences at seeded random configurations: the
//! tip's geometric Jacobian (linear and angular), points on every link, and the
//! derivative of a point's velocity `∂(J q̇)/∂q`; a prismatic chain too.

mod common;

use clamp_jaco2::{jaco2, Pose, Robot};
use nalgebra::{DMatrix, Matrix6xX, Vector3};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

const H: f64 = 1e-6;

fn frames(robot: &Robot, q: &[f64]) -> Vec<Pose> {
    let mut f = vec![Pose::identity(); robot.frame_count()];
    robot.fk(q, &mut f);
    f
}

/// World position of a point fixed at `local` on frame `k`.
fn point(robot: &Robot, q: &[f64], k: usize, local: &Vector3<f64>) -> Vector3<f64> {
    frames(robot, q)[k].transform_vector(local) + frames(robot, q)[k].translation.vector
}

/// Finite-difference 6 × n Jacobian of a point on frame `k` (angular from the frame's
/// rotation).
fn numeric(robot: &Robot, q: &[f64], k: usize, local: &Vector3<f64>) -> Matrix6xX<f64> {
    let n = robot.dof();
    let mut j = Matrix6xX::zeros(n);
    for c in 0..n {
        let (mut qp, mut qm) = (q.to_vec(), q.to_vec());
        qp[c] += H;
        qm[c] -= H;
        let dp = (point(robot, &qp, k, local) - point(robot, &qm, k, local)) / (2.0 * H);
        let rp = frames(robot, &qp)[k].rotation;
        let rm = frames(robot, &qm)[k].rotation;
        // vee of the skew part of Rp Rmᵀ ≈ I + 2h [ω]× (acos-free, so accurate).
        let m = (rp * rm.inverse()).into_inner();
        let w = Vector3::new(
            m[(2, 1)] - m[(1, 2)],
            m[(0, 2)] - m[(2, 0)],
            m[(1, 0)] - m[(0, 1)],
        ) / (4.0 * H);
        for r in 0..3 {
            j[(r, c)] = dp[r];
            j[(r + 3, c)] = w[r];
        }
    }
    j
}

fn check_points(robot: &Robot, seed: u64, configs: usize) {
    let mut rng = StdRng::seed_from_u64(seed);
    for _ in 0..configs {
        let q = common::random_q(robot, &mut rng);
        let f = frames(robot, &q);
        for k in 0..robot.frame_count() {
            let local = Vector3::new(
                rng.random_range(-0.1..0.1),
                rng.random_range(-0.1..0.1),
                rng.random_range(-0.1..0.1),
            );
            let p = point(robot, &q, k, &local);
            let mut j = Matrix6xX::zeros(robot.dof());
            robot.point_jacobian(&f, k, &p, &mut j);
            let num = numeric(robot, &q, k, &local);
            assert!((&j - &num).amax() < 1e-7, "frame {k} at {q:?}:\n{j}\n{num}");
            // The 3-row form is the linear part.
            let mut j3 = DMatrix::zeros(3, robot.dof());
            robot.point_jacobian(&f, k, &p, &mut j3);
            assert_eq!(j3, j.rows(0, 3));
        }
    }
}

#[test]
fn point_jacobians_match_central_differences() {
    check_points(&jaco2(), 7, 20);
}

#[test]
fn tip_jacobian_is_the_point_jacobian_of_the_tip() {
    let arm = jaco2();
    let mut rng = StdRng::seed_from_u64(3);
    for _ in 0..10 {
        let q = common::random_q(&arm, &mut rng);
        let f = frames(&arm, &q);
        let mut j = nalgebra::SMatrix::<f64, 6, 7>::zeros();
        arm.tip_jacobian(&f, &mut j);
        let num = numeric(&arm, &q, arm.tip_frame(), &Vector3::zeros());
        assert!(
            (DMatrix::from_iterator(6, 7, j.iter().copied())
                - DMatrix::from_iterator(6, 7, num.iter().copied()))
            .amax()
                < 1e-7
        );
    }
}

#[test]
fn velocity_jacobian_matches_central_differences_of_j_qdot() {
    let arm = jaco2();
    let mut rng = StdRng::seed_from_u64(11);
    let n = arm.dof();
    for _ in 0..10 {
        let q = common::random_q(&arm, &mut rng);
        let qdot: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        for k in [3, 6, arm.tip_frame()] {
            let local = Vector3::new(0.02, -0.03, 0.05);
            let v = |q: &[f64]| {
                let f = frames(&arm, q);
                let mut j = DMatrix::zeros(3, n);
                arm.point_jacobian(&f, k, &point(&arm, q, k, &local), &mut j);
                j * nalgebra::DVector::from_column_slice(&qdot)
            };
            let mut num = DMatrix::zeros(3, n);
            for c in 0..n {
                let (mut qp, mut qm) = (q.clone(), q.clone());
                qp[c] += H;
                qm[c] -= H;
                num.set_column(c, &((v(&qp) - v(&qm)) / (2.0 * H)));
            }
            let f = frames(&arm, &q);
            let mut d = DMatrix::zeros(3, n);
            arm.point_velocity_jacobian(&f, k, &point(&arm, &q, k, &local), &qdot, &mut d);
            assert!((&d - &num).amax() < 1e-7, "frame {k}:\n{d}\n{num}");
        }
    }
}

const PRISMATIC: &str = r#"<robot name="mixed">
  <link name="a"/><link name="b"/><link name="c"/><link name="d"/>
  <joint name="r1" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0 0 0.3" rpy="0.2 0 0"/><axis xyz="0 1 1"/>
    <limit lower="-2" upper="2" velocity="1"/></joint>
  <joint name="p1" type="prismatic"><parent link="b"/><child link="c"/>
    <origin xyz="0.2 0 0" rpy="0 0.4 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" velocity="1"/></joint>
  <joint name="r2" type="continuous"><parent link="c"/><child link="d"/>
    <origin xyz="0 0.1 0.1"/><axis xyz="0 0 1"/><limit velocity="1"/></joint>
</robot>"#;

#[test]
fn a_chain_with_a_prismatic_joint_differentiates_too() {
    let robot = Robot::from_urdf(PRISMATIC, "a", "d").unwrap();
    check_points(&robot, 5, 5);
    let mut rng = StdRng::seed_from_u64(2);
    let q = common::random_q(&robot, &mut rng);
    let qdot = [0.3, -0.7, 1.1];
    let local = Vector3::new(0.1, 0.0, -0.05);
    let k = robot.tip_frame();
    let v = |q: &[f64]| {
        let f = frames(&robot, q);
        let mut j = DMatrix::zeros(3, 3);
        robot.point_jacobian(&f, k, &point(&robot, q, k, &local), &mut j);
        j * nalgebra::DVector::from_column_slice(&qdot)
    };
    let mut num = DMatrix::zeros(3, 3);
    for c in 0..3 {
        let (mut qp, mut qm) = (q.clone(), q.clone());
        qp[c] += H;
        qm[c] -= H;
        num.set_column(c, &((v(&qp) - v(&qm)) / (2.0 * H)));
    }
    let f = frames(&robot, &q);
    let mut d = DMatrix::zeros(3, 3);
    robot.point_velocity_jacobian(&f, k, &point(&robot, &q, k, &local), &qdot, &mut d);
    assert!((&d - &num).amax() < 1e-7, "\n{d}\n{num}");
}
