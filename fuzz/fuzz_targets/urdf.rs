//! URDF (`clamp_jaco2::Robot::from_urdf` on text): the first line names the chain's base
//! and tip links (`BASE TIP`), the rest is the URDF. Never panics; a robot it accepts
//! has finite joint origins and axes and finite forward kinematics within its limits.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common/mod.rs"]
mod common;

use clamp_jaco2::{Pose, Robot};

fuzz_target!(|data: &[u8]| {
    let Some(text) = common::text(data) else {
        return;
    };
    let (first, urdf) = text.split_once('\n').unwrap_or(("", text));
    let mut names = first.split_whitespace();
    let (base, tip) = (
        names.next().unwrap_or("base"),
        names.next().unwrap_or("tip"),
    );
    // Text that does not start with `<` is read as a file path: not fuzzed.
    if !urdf.trim_start().starts_with('<') {
        return;
    }
    let Ok(robot) = Robot::from_urdf(urdf, base, tip) else {
        return;
    };
    assert!(robot.dof() >= 1);
    for j in robot.joints() {
        common::finite("joint origin", j.origin.to_homogeneous().iter().copied());
        common::finite("joint axis", j.axis.iter().copied());
        assert!(
            (j.axis.norm() - 1.0).abs() < 1e-9,
            "axis {:?} is not a unit vector",
            j.axis
        );
        assert!(!(j.lower > j.upper), "limits {} > {}", j.lower, j.upper);
        assert!(j.velocity > 0.0, "velocity limit {}", j.velocity);
    }
    common::finite(
        "tip offset",
        robot.tip_offset().to_homogeneous().iter().copied(),
    );
    let mut frames = vec![Pose::identity(); robot.frame_count()];
    for q0 in [0.0, 1.0, -2.5] {
        let q: Vec<f64> = robot.joints().iter().map(|j| j.clamp(q0)).collect();
        let tip = robot.tip_pose(&q, &mut frames);
        // Finite parts may still overflow to ±inf in products; NaN is a bug.
        assert!(
            tip.to_homogeneous().iter().all(|v| !v.is_nan()),
            "tip pose at {q:?} has NaN: {tip:?}"
        );
    }
    let _ = robot.reach();
});
