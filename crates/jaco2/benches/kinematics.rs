//! Kinematics benches: FK of all frames + the end-effector Jacobian (target ≤ 1 µs), all
//! sphere centres with their Jacobians (target ≤ 5 µs), and one IK solve.

use std::hint::black_box;

use clamp_api::Body;
use clamp_jaco2::{jaco2, ArmBody, Ik, IkOptions, IkTarget, Pose, JACO2_HOME};
use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{DMatrix, SMatrix, Vector3};

fn kinematics(c: &mut Criterion) {
    let arm = jaco2();
    let q = [4.9, 2.8, 0.3, 1.1, 4.2, 4.1, 5.2];
    let mut frames = vec![Pose::identity(); arm.frame_count()];
    let mut jac = SMatrix::<f64, 6, 7>::zeros();
    c.bench_function("fk_all_frames_plus_tip_jacobian", |b| {
        b.iter(|| {
            arm.fk(black_box(&q), &mut frames);
            arm.tip_jacobian(&frames, &mut jac);
            black_box(&jac);
        })
    });

    let body = ArmBody::jaco2();
    let n = body.sphere_count();
    let mut centres = vec![Vector3::zeros(); n];
    let mut jacs = vec![DMatrix::zeros(3, 7); n];
    c.bench_function("sphere_centres_with_jacobians_35", |b| {
        b.iter(|| {
            body.centres(black_box(&q), &mut centres, Some(&mut jacs));
            black_box(&jacs);
        })
    });
    c.bench_function("sphere_centres_only_35", |b| {
        b.iter(|| {
            body.centres(black_box(&q), &mut centres, None);
            black_box(&centres);
        })
    });

    let mut ik = Ik::new(&arm, IkOptions::default()).unwrap();
    let target = IkTarget::Position(Vector3::new(0.35, 0.1, 0.45));
    c.bench_function("ik_position_from_home", |b| {
        b.iter(|| black_box(ik.solve(black_box(&target), &JACO2_HOME).unwrap()))
    });
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
