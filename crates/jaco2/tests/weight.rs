//! The `body-hinge` weight: the elbow near a box lowers the weight of a state whose end
//! effector is far from it; an empty room weighs 1; the plugin builds from the registry.

use clamp_api::registry::{PluginSpec, Registry};
use clamp_api::{io, PointBody, Scene, SignedDistance, WeightContext, WeightFunction};
use clamp_jaco2::{jaco2, BodyHinge, Pose, JACO2_HOME};

/// A 0.1 m box 0.13 m beside the elbow (joint 4) of the home pose, on the side away
/// from the rest of the arm.
fn elbow_box() -> Scene {
    let arm = jaco2();
    let mut f = vec![Pose::identity(); arm.frame_count()];
    arm.fk(&JACO2_HOME, &mut f);
    let e = f[4].translation.vector;
    io::parse_scene(
        &format!(
            "[[obstacle]]\nshape = \"box\"\nsize = [0.1, 0.1, 0.1]\nposition = [{}, {}, {}]\n",
            e.x,
            e.y + 0.13,
            e.z
        ),
        "elbow.toml",
    )
    .unwrap()
}

fn state() -> Vec<f64> {
    let mut s = JACO2_HOME.to_vec();
    s.extend([0.1; 7]);
    s
}

#[test]
fn the_elbow_near_a_box_gives_a_small_weight_though_the_hand_is_far() {
    let scene = elbow_box();
    let arm = jaco2();
    let mut f = vec![Pose::identity(); arm.frame_count()];
    let tip = arm.tip_pose(&JACO2_HOME, &mut f).translation.vector;
    // The end effector alone is beyond the safety distance ε = 0.3 m.
    assert!(scene.distance(&tip) > 0.4);
    let body = PointBody::new(7, 0.0);
    let ctx = WeightContext {
        sdf: &scene,
        body: &body,
    };
    let w = BodyHinge::new(0.3, 0.01).unwrap().weight(&state(), &ctx);
    // Elbow sphere (r = 0.045) centre 0.08 m from the box face.
    assert!((w.clearance - 0.035).abs() < 1e-9, "{w:?}");
    assert!(w.weight < 1e-100, "{w:?}");
    // A wide σ softens it but it stays below 1, and ε below the clearance gives 1.
    let soft = BodyHinge::new(0.3, 1.0).unwrap().weight(&state(), &ctx);
    let expected = (-(0.3f64 - 0.035).powi(2) / 2.0).exp();
    assert!((soft.weight - expected).abs() < 1e-9);
    assert_eq!(
        BodyHinge::new(0.03, 0.01)
            .unwrap()
            .weight(&state(), &ctx)
            .weight,
        1.0
    );
}

#[test]
fn an_empty_room_weighs_one_and_the_plugin_builds_with_defaults() {
    let scene = Scene::empty();
    let body = PointBody::new(7, 0.0);
    let ctx = WeightContext {
        sdf: &scene,
        body: &body,
    };
    let reg = Registry::global().unwrap();
    let w = reg
        .weight(&PluginSpec::parse_word("body-hinge", "--weight").unwrap())
        .unwrap();
    let out = w.weight(&state(), &ctx);
    assert_eq!(out.weight, 1.0);
    assert!(out.clearance > 1e5);
    let scene = elbow_box();
    let ctx = WeightContext {
        sdf: &scene,
        body: &body,
    };
    assert!(w.weight(&state(), &ctx).weight < 1e-100);
    let e = reg
        .weight(&PluginSpec::parse_word("body-hinge:sigma=0", "--weight").unwrap())
        .err()
        .unwrap();
    assert!(e.to_string().contains("sigma"), "{e}");
    // A state too short for the arm, or a context whose body is not the arm's 7 joints
    // (task-space demos), has no arm pose: NaN, which the weighing helpers refuse.
    assert!(w.weight(&[0.1, 0.2], &ctx).weight.is_nan());
    let point = PointBody::new(3, 0.0);
    let task = WeightContext {
        sdf: &scene,
        body: &point,
    };
    assert!(w.weight(&state()[..6], &task).weight.is_nan());
    for word in ["body-hinge:sigma=1e-200", "body-hinge:epsilon=1e200"] {
        let e = reg
            .weight(&PluginSpec::parse_word(word, "--weight").unwrap())
            .err()
            .unwrap();
        assert!(e.to_string().starts_with("--weight: field `"), "{e}");
        assert!(e.to_string().contains("square"), "{e}");
    }
}
