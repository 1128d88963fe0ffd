//! Forward kinematics at hand-checkable JACO2 poses, and URDF loading from a file.

use std::f64::consts::PI;

use clamp_jaco2::{jaco2, Pose, Robot, JACO2_BASE, JACO2_TIP, JACO2_URDF};
use nalgebra::{Matrix3, Vector3};

fn frames(robot: &Robot, q: &[f64]) -> Vec<Pose> {
    let mut f = vec![Pose::identity(); robot.frame_count()];
    robot.fk(q, &mut f);
    f
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) {
    assert!((a - b).norm() < tol, "{a:?} vs {b:?}");
}

#[test]
fn the_model_has_seven_joints_with_the_published_limits() {
    let arm = jaco2();
    assert_eq!(arm.dof(), 7);
    assert_eq!(arm.name(), "j2s7s300");
    let deg = |d: f64| d.to_radians();
    for (k, j) in arm.joints().iter().enumerate() {
        assert_eq!(j.name, format!("j2s7s300_joint_{}", k + 1));
        assert_eq!(j.link, format!("j2s7s300_link_{}", k + 1));
        assert_eq!(j.axis.into_inner(), Vector3::z());
        let v = if k < 4 { 0.628319 } else { 0.837758 };
        assert_eq!(j.velocity, v);
        if k % 2 == 0 {
            assert!(!j.is_limited(), "joint {} is continuous", k + 1);
        }
    }
    let limits = [(47.0, 313.0), (30.0, 330.0), (65.0, 295.0)];
    for (k, (lo, hi)) in [1, 3, 5].into_iter().zip(limits) {
        let j = &arm.joints()[k];
        assert!((j.lower - deg(lo)).abs() < 1e-9 && (j.upper - deg(hi)).abs() < 1e-9);
    }
    // q = 0 is outside the limits of joints 2, 4, 6.
    assert!(!arm.within_limits(&[0.0; 7]));
    assert!(arm.within_limits(&[PI; 7]));
}

/// Every joint at π: the arm stands straight up. Heights add up the vertical offsets
/// 0.15675 (base) + 0.11875 (link 1) + 0.41 (links 2, 3) + 0.31105 (link 4 + 5:
/// 0.2073 + 0.10375) + 0.26375 (link 6 + hand: 0.10375 + 0.16) = 1.2603 m. The lateral
/// offsets of joint 2 (0.0016 m) and joint 5 (0.0114 m) both point along world −y in
/// this pose, so the upper arm stands at y = −0.0016 and the wrist and hand at
/// y = −0.013; x stays 0.
#[test]
fn straight_up_pose_stacks_the_links() {
    let arm = jaco2();
    let f = frames(&arm, &[PI; 7]);
    let expected = [
        (0.0, 0.0),
        (0.0, 0.15675),
        (-0.0016, 0.2755),
        (-0.0016, 0.4805),
        (-0.0016, 0.6855),
        (-0.013, 0.8928),
        (-0.013, 0.99655),
        (-0.013, 1.1003),
        (-0.013, 1.2603),
    ];
    for (k, (y, z)) in expected.into_iter().enumerate() {
        close(&f[k].translation.vector, &Vector3::new(0.0, y, z), 1e-12);
    }
    let top = 0.15675 + 0.11875 + 0.41 + 0.31105 + 0.26375;
    assert!((f[arm.tip_frame()].translation.vector.z - top).abs() < 1e-12);
    // The end effector points up (its z is world z), its x along world y.
    let r = f[arm.tip_frame()].rotation.into_inner();
    let want = Matrix3::new(0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0);
    assert!((r - want).norm() < 1e-12, "{r}");
}

#[test]
fn joint_one_turns_the_upright_arm_about_the_vertical() {
    // Joint 1's axis points down (origin rpy 0 π 0): q1 = π + θ turns the arm by −θ.
    let arm = jaco2();
    for theta in [0.3, -1.2, 2.5] {
        let mut q = [PI; 7];
        q[0] += theta;
        let tip = frames(&arm, &q)[arm.tip_frame()].translation.vector;
        let (s, c) = (-theta).sin_cos();
        let y0 = -0.013;
        close(&tip, &Vector3::new(-s * y0, c * y0, 1.2603), 1e-12);
    }
}

#[test]
fn bending_the_elbow_keeps_the_forearm_length() {
    let arm = jaco2();
    let straight = frames(&arm, &[PI; 7]);
    let len = (straight[8].translation.vector - straight[4].translation.vector).norm();
    for theta in [0.4, -0.9, 1.5] {
        let mut q = [PI; 7];
        q[3] += theta;
        let f = frames(&arm, &q);
        let d = f[8].translation.vector - f[4].translation.vector;
        assert!((d.norm() - len).abs() < 1e-12);
        // Links below the elbow do not move.
        for k in 0..=4 {
            assert!((f[k].translation.vector - straight[k].translation.vector).norm() < 1e-12);
        }
        // The forearm turns by θ about joint 4's axis, which is horizontal here.
        let axis = nalgebra::Unit::new_normalize(f[4].rotation * Vector3::z());
        assert!(axis.z.abs() < 1e-12);
        let d0 = straight[8].translation.vector - straight[4].translation.vector;
        close(
            &d,
            &(nalgebra::Rotation3::from_axis_angle(&axis, theta) * d0),
            1e-12,
        );
        assert!(d.z < d0.z);
    }
}

#[test]
fn the_urdf_file_and_the_embedded_text_give_the_same_chain() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/urdf/j2s7s300.urdf");
    let from_file = Robot::from_urdf(path, JACO2_BASE, JACO2_TIP).unwrap();
    assert_eq!(from_file, jaco2());
    assert_eq!(std::fs::read_to_string(path).unwrap(), JACO2_URDF);
    // A sub-chain: link 2 to link 5 has joints 3, 4, 5.
    let sub = Robot::from_urdf(JACO2_URDF, "j2s7s300_link_2", "j2s7s300_link_5").unwrap();
    assert_eq!(sub.dof(), 3);
    assert_eq!(sub.joints()[0].name, "j2s7s300_joint_3");
    assert_eq!(*sub.tip_offset(), Pose::identity());
}
