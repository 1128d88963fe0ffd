//! Experiments with a URDF body (issue 17): `body = { name = "urdf", path = ... }` with
//! paths relative to the experiment file, the arm's joint count for configurations, and
//! errors that name the experiment file and the field (a missing URDF, a missing mesh, a
//! start of the wrong length), each exit 2 with nothing written.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use clamp::api::io::read_trajectory;
use common::write;

/// The example and the URDF beside it.
fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

/// `clamp` with `args`, run from `cwd` (so relative paths can only work from the file).
fn clamp_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_clamp"))
        .current_dir(cwd)
        .args(args)
        .output()
        .expect("the clamp binary runs")
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn the_ur5_example_reproduces_every_case_valid_with_six_joints() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let exp = example("ur5_reaching.toml");
    let o = clamp_in(
        dir.path(),
        &["run", exp.to_str().unwrap(), "--out", out.to_str().unwrap()],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let m = json(&out.join("metrics.json"));
    let goal = [0.0, -0.69, 0.07];
    for v in m["variants"].as_array().unwrap() {
        for c in v["cases"].as_array().unwrap() {
            let at = format!("{} / {}", v["name"], c["case"]);
            assert_eq!(c["assessment"]["verdict"]["valid"], true, "{at}: {c}");
            assert_eq!(c["metrics"]["collision"], false, "{at}");
            assert!(c["metrics"]["goal_error"].as_f64().unwrap() < 1e-3, "{at}");
            assert!(c["metrics"]["length_ratio"].as_f64().unwrap() < 1.1, "{at}");
            // What ran, as `clamp reproduce --robot`'s report says it.
            assert!(c["attempts"].as_u64().unwrap() >= 1, "{at}");
            assert!(
                ["straight", "ik"].contains(&c["initial"].as_str().unwrap()),
                "{at}"
            );
            assert!(c["endpoints"].as_u64().is_some(), "{at}");
        }
        let displaced = &v["cases"][0];
        assert!(displaced["metrics"]["min_clearance"].as_f64().unwrap() > 0.0);
        // Every end-effector path from the case's start to the scenario's goal, to 1 mm.
        for case in ["displaced-open", "empty-room-open"] {
            let name = v["name"].as_str().unwrap();
            let ee = read_trajectory(&out.join(format!("{name}/{case}_ee.csv"))).unwrap();
            assert!(distance(ee.position(0), &[-0.3, -0.05, 0.17]) < 1e-3);
            assert!(distance(ee.position(ee.len() - 1), &goal) < 1e-3);
        }
    }
    let q = read_trajectory(&out.join("weighted/displaced-open.csv")).unwrap();
    assert_eq!(q.names(), ["q1", "q2", "q3", "q4", "q5", "q6"]);
    let ee = read_trajectory(&out.join("weighted/displaced-open_ee.csv")).unwrap();
    assert_eq!(ee.names(), ["x", "y", "z"]);
    assert!(distance(ee.position(0), &[-0.3, -0.05, 0.17]) < 1e-3);
    assert!(distance(ee.position(ee.len() - 1), &goal) < 1e-3);
    assert!(out.join("plots/arm_weighted_displaced-open.png").is_file());
    assert!(out
        .join("plots/joints_weighted_displaced-open.svg")
        .is_file());
    // The resolved configuration names the URDF by its absolute path: it reruns anywhere.
    let resolved = std::fs::read_to_string(out.join("config.toml")).unwrap();
    let urdf = std::path::absolute(example("ur5.urdf")).unwrap();
    assert!(
        resolved.contains(&format!("path = \"{}\"", urdf.display())),
        "{resolved}"
    );
}

/// The example's text with `steps = 8`, one variant and its first case only, changed by
/// `edit`, written beside a copy of the UR5's URDF in `dir`.
fn small(dir: &Path, edit: impl Fn(String) -> String) -> String {
    std::fs::copy(example("ur5.urdf"), dir.join("ur5.urdf")).unwrap();
    let text = std::fs::read_to_string(example("ur5_reaching.toml")).unwrap();
    let cut = text.find("[[case]]\nname = \"empty-room-open\"").unwrap();
    let text = text[..cut].replace("steps = 20", "steps = 8");
    write(dir, "exp.toml", &edit(text))
}

#[test]
fn a_start_configuration_has_as_many_values_as_the_arm_has_joints() {
    let dir = tempfile::tempdir().unwrap();
    // A configuration of the UR5 whose hand is near the example's start.
    let q0 = "[0.0136, -1.3584, 2.6420, 2.5296, -2.4515, 0.0]";
    let exp = small(dir.path(), |t| {
        t.replace("start = [-0.3, -0.05, 0.17]", &format!("start = {q0}"))
    });
    let out = dir.path().join("out");
    let o = clamp_in(dir.path(), &["run", &exp, "--out", out.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let q = read_trajectory(&out.join("base/displaced-open.csv")).unwrap();
    let first: Vec<f64> = serde_json::from_str(q0).unwrap();
    assert!(
        distance(q.position(0), &first) < 1e-3,
        "{:?}",
        q.position(0)
    );
    let ee = read_trajectory(&out.join("base/displaced-open_ee.csv")).unwrap();
    assert!(distance(ee.position(0), &[-0.3, -0.05, 0.17]) < 0.01);
}

/// `exp` is refused by `clamp run` with exit 2, naming the file and every `needle`, and
/// writes nothing.
fn refused(dir: &Path, exp: &str, needles: &[&str]) {
    let out = dir.join("out");
    let o = clamp_in(dir, &["run", exp, "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{needles:?}: {err}");
    assert!(err.contains("exp.toml"), "names the experiment: {err}");
    for n in needles {
        assert!(err.contains(n), "expected `{n}` in: {err}");
    }
    assert!(!out.exists(), "{needles:?}: wrote {}", out.display());
}

#[test]
fn bad_robot_bodies_are_refused_naming_the_experiment_and_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // A URDF that is not there.
    let exp = small(d, |t| {
        t.replace("path = \"ur5.urdf\"", "path = \"ur6.urdf\"")
    });
    refused(d, &exp, &["field `body.path`", "ur6.urdf"]);
    // A mesh that is not there.
    let ghost = std::fs::read_to_string(example("ur5.urdf"))
        .unwrap()
        .replacen(
            "<collision>",
            "<collision><geometry><mesh filename=\"package://ghost/meshes/hand.stl\"/></geometry></collision><collision>",
            1,
        );
    write(d, "ghost.urdf", &ghost);
    let exp = small(d, |t| {
        t.replace("path = \"ur5.urdf\"", "path = \"ghost.urdf\"")
    });
    refused(
        d,
        &exp,
        &["field `body.path`", "package://ghost/meshes/hand.stl"],
    );
    // A start of neither 3 nor 6 values.
    let exp = small(d, |t| {
        t.replace(
            "start = [-0.3, -0.05, 0.17]",
            "start = [0.1, 0.2, 0.3, 0.4]",
        )
    });
    refused(d, &exp, &["case[1].start", "4 values", "6 joints"]);
    // A velocity factor that is not > 0, in a variant.
    let exp = small(d, |t| {
        t + "\n[[variant]]\nname = \"slow\"\nbody = { velocity_scale = 0 }\n"
    });
    refused(d, &exp, &["variant[1].body.velocity_scale"]);
    // Via-points would be joint angles.
    let exp = small(d, |t| {
        t.replace(
            "start = [-0.3, -0.05, 0.17]",
            "start = [-0.3, -0.05, 0.17]\nvia = [{ t = 1.0, position = [0, -0.4, 0.2] }]",
        )
    });
    refused(d, &exp, &["case[1].via", "robot body"]);
}
