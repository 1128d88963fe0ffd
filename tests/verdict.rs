//! The verdict of `clamp reproduce`: one test per reason, each with its exit code (0 only
//! for valid, 1 for invalid with the outputs written and marked), the default collision
//! hinge of a scene with obstacles, and a thin wall across a straight prior path with
//! 5 cm steps that no solver may end on the other side of while reporting valid.

use std::path::Path;

use clamp::api::io;
mod common;
use common::{clamp, dense_clearance, write, write_line_prior};

fn report(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

const CRATE: &str = "[[obstacle]]\nname = \"crate\"\nshape = \"box\"\nsize = [0.2, 0.2, 0.2]\n\
                     position = [0.5, 0.03, 0.02]\n";

/// Run `clamp reproduce` on the 1 m prior (30 steps) in `scene` with `extra` flags;
/// the exit code, stderr and the report.
fn reproduce(scene: Option<&str>, extra: &[&str]) -> (Option<i32>, String, serde_json::Value) {
    let dir = tempfile::tempdir().unwrap();
    let prior = write_line_prior(dir.path(), 30, 1.0);
    let traj = dir.path().join("traj.csv");
    let rep = dir.path().join("report.json");
    let mut args = vec![
        "reproduce",
        "--prior",
        &prior,
        "--start",
        "0,0,0",
        "--goal",
        "1,0,0",
        "-o",
        traj.to_str().unwrap(),
        "--report",
        rep.to_str().unwrap(),
    ];
    let scene_path;
    if let Some(s) = scene {
        scene_path = write(dir.path(), "room.toml", s);
        args.extend(["--scene", &scene_path]);
    }
    args.extend(extra);
    let out = clamp(&args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    if out.status.code() != Some(2) {
        assert!(
            traj.exists(),
            "the trajectory is written whatever the verdict: {err}"
        );
    }
    (out.status.code(), err, report(&rep))
}

/// [`reproduce`] with flags that are bad input: no report is written.
fn reproduce_bad(extra: &[&str]) -> (Option<i32>, String, ()) {
    let dir = tempfile::tempdir().unwrap();
    let prior = write_line_prior(dir.path(), 30, 1.0);
    let traj = dir.path().join("traj.csv");
    let mut args = vec!["reproduce", "--prior", &prior, "-o", traj.to_str().unwrap()];
    args.extend(extra);
    let out = clamp(&args);
    assert!(!traj.exists());
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).to_string(),
        (),
    )
}

fn reasons(r: &serde_json::Value) -> Vec<String> {
    r["verdict"]["reasons"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["reason"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn a_clear_reproduction_is_valid_and_exits_0() {
    let (code, err, r) = reproduce(None, &[]);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(r["valid"], true);
    assert!(reasons(&r).is_empty());
    assert!(err.contains("verdict: valid"), "{err}");
    assert!(err.contains("no obstacles"), "{err}");
}

#[test]
fn a_scene_with_obstacles_gets_the_collision_hinge_unless_told() {
    let (code, err, r) = reproduce(Some(CRATE), &[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("collision-hinge added"), "{err}");
    // The line names every plugin with its resolved parameters, as words the flags take.
    assert!(
        err.contains("solver gauss-newton:max_iterations=300,"),
        "{err}"
    );
    assert!(err.contains("start:position=0;0;0,sigma=0.001"), "{err}");
    assert!(
        err.contains("collision-hinge:epsilon=0.05,sigma=0.01,checks_between=0"),
        "{err}"
    );
    assert!(r["cost"]["by_kind"]["collision-hinge"].is_number(), "{r}");
    let lower = r["clearance"]["lower_bound"].as_f64().unwrap();
    assert!(lower >= 0.0, "{lower}");
    // Without it the path goes straight through the crate: certified collision, exit 1.
    let (code, err, r) = reproduce(Some(CRATE), &["--no-collision"]);
    assert_eq!(code, Some(1), "{err}");
    assert!(!err.contains("collision-hinge added"), "{err}");
    assert_eq!(r["valid"], false);
    assert_eq!(reasons(&r), ["collision"]);
    let c = &r["verdict"]["reasons"][0];
    assert!(c["lower_bound"].as_f64().unwrap() < -0.05, "{c}");
    assert_eq!(c["closest"]["obstacle_label"], "crate");
    assert!(err.contains("verdict: invalid: collision"), "{err}");
}

#[test]
fn a_missed_event_is_invalid_and_exits_1() {
    // A via-point 0.3 m off the prior's path with σ = 0.5 m is met loosely: a 0.1 σ
    // threshold calls it missed.
    let (code, err, r) = reproduce(
        None,
        &[
            "--event",
            "via-point:t=0.5,position=0.5;0.3;0,sigma=0.5",
            "--verdict",
            "max_event_sigmas=0.1",
        ],
    );
    assert_eq!(code, Some(1), "{err}");
    assert_eq!(reasons(&r), ["event-missed"]);
    assert_eq!(r["verdict"]["reasons"][0]["event"]["kind"], "via-point");
    assert!(err.contains("via-point at state"), "{err}");
}

#[test]
fn not_converging_is_invalid_and_exits_1() {
    let (code, err, r) = reproduce(
        Some(CRATE),
        &[
            "--solver",
            "gauss-newton:max_iterations=1",
            "--refine-passes",
            "0",
        ],
    );
    assert_eq!(code, Some(1), "{err}");
    assert!(reasons(&r).contains(&"not-converged".to_string()), "{r}");
    assert_eq!(r["converged"], false);
}

#[test]
fn speed_and_acceleration_limits_are_reasons() {
    // The straight 1 m/s path is faster than 0.5 m/s.
    let (code, err, r) = reproduce(None, &["--verdict", "max_speed=0.5"]);
    assert_eq!(code, Some(1), "{err}");
    assert_eq!(reasons(&r), ["speed"]);
    assert!(r["motion"]["max_speed"].as_f64().unwrap() > 0.9);
    // Bent through a via-point 0.2 m off the line, it accelerates by more than 1 m/s².
    let bend = ["--event", "via-point:t=0.5,position=0.5;0.2;0"];
    let (code, err, r) = reproduce(None, &bend);
    assert_eq!(code, Some(0), "{err}");
    let a = r["motion"]["max_acceleration"].as_f64().unwrap();
    assert!(a > 1.0, "{a}");
    let (code, err, r) = reproduce(None, &[bend[0], bend[1], "--verdict", "max_acceleration=1"]);
    assert_eq!(code, Some(1), "{err}");
    assert_eq!(reasons(&r), ["acceleration"]);
    assert!(err.contains("acceleration"), "{err}");
    // Thresholds that cannot be met, or are not thresholds, are bad input.
    let (code, err, _) = reproduce_bad(&["--verdict", "max_speed=0"]);
    assert_eq!(
        code,
        Some(2),
        "a threshold that cannot be met is bad input: {err}"
    );
    assert!(err.contains("max_speed"), "{err}");
    let (code, err, _) = reproduce_bad(&["--verdict", "max_sped=1"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("max_sped"), "{err}");
}

/// The dense minimum clearance of a trajectory CSV's Hermite path to `scene`, and
/// where it ends along x.
fn dense_end(traj: &Path, scene: &clamp::api::Scene) -> (f64, f64) {
    let t = io::read_trajectory(traj).unwrap();
    (dense_clearance(&t, scene), t.position(t.len() - 1)[0])
}

#[test]
fn no_solver_ends_past_a_thin_wall_while_reporting_valid() {
    let dir = tempfile::tempdir().unwrap();
    // 20 steps over 1 m: 5 cm apart; a 1 cm wall across the path at x = 0.5.
    let prior = write_line_prior(dir.path(), 20, 1.0);
    for (label, wall) in [
        ("finite", "size = [0.01, 0.3, 0.3]"),
        ("endless", "size = [0.01, 20.0, 20.0]"),
    ] {
        let scene_text = format!(
            "[[obstacle]]\nname = \"wall\"\nshape = \"box\"\n{wall}\nposition = [0.5, 0.0, 0.0]\n"
        );
        let scene_path = write(dir.path(), "wall.toml", &scene_text);
        let scene = io::read_scene(Path::new(&scene_path)).unwrap();
        for solver in ["gauss-newton", "clarabel-sqp"] {
            let traj = dir.path().join(format!("{label}-{solver}.csv"));
            let rep = dir.path().join(format!("{label}-{solver}.json"));
            let out = clamp(&[
                "reproduce",
                "--prior",
                &prior,
                "--scene",
                &scene_path,
                "--start",
                "0,0,0",
                "--goal",
                "1,0,0",
                "--solver",
                solver,
                "-o",
                traj.to_str().unwrap(),
                "--report",
                rep.to_str().unwrap(),
            ]);
            let err = String::from_utf8_lossy(&out.stderr);
            let r = report(&rep);
            let (dense, end_x) = dense_end(&traj, &scene);
            eprintln!(
                "{label} {solver}: exit {:?}, dense {dense:.4}, end x {end_x:.3}: {err}",
                out.status.code()
            );
            if out.status.code() == Some(0) {
                assert_eq!(r["valid"], true);
                assert!(
                    dense >= -1e-4,
                    "{label} {solver}: valid but the path enters the wall by {dense}: {err}"
                );
                assert_ne!(
                    label, "endless",
                    "{solver}: an endless wall cannot be passed"
                );
            } else {
                assert_eq!(out.status.code(), Some(1), "{label} {solver}: {err}");
                assert_eq!(r["valid"], false);
                if end_x > 0.5 && dense < 0.0 {
                    // Through the wall: the certificate says so, to its tolerance.
                    assert!(reasons(&r).contains(&"collision".to_string()), "{r}");
                    let cert = r["clearance"]["min"].as_f64().unwrap();
                    assert!((cert - dense).abs() < 2e-3, "{cert} vs {dense}");
                }
            }
        }
    }
}
