//! `clamp reproduce` end to end: outputs, report contents, exit codes on bad input and
//! on non-convergence.

use std::path::Path;
use std::process::Output;

use clamp::api::io;
mod common;
use common::clamp;

/// A constant-velocity prior in 3-D from the origin along +x, 1 s, `n` steps.
fn write_prior(dir: &Path, n: usize) -> String {
    common::write_line_prior(dir, n, 1.0)
}

fn write_scene(dir: &Path) -> String {
    let p = dir.join("room.toml");
    std::fs::write(
        &p,
        "[[obstacle]]\nname = \"crate\"\nshape = \"box\"\nsize = [0.2, 0.2, 0.2]\n\
         position = [0.5, 0.03, 0.02]\n",
    )
    .unwrap();
    p.display().to_string()
}

fn report(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

struct Files {
    _dir: tempfile::TempDir,
    prior: String,
    scene: String,
    traj: std::path::PathBuf,
    report: std::path::PathBuf,
}

fn files() -> Files {
    let dir = tempfile::tempdir().unwrap();
    let prior = write_prior(dir.path(), 30);
    let scene = write_scene(dir.path());
    Files {
        traj: dir.path().join("traj.csv"),
        report: dir.path().join("report.json"),
        prior,
        scene,
        _dir: dir,
    }
}

fn run(f: &Files, extra: &[&str]) -> Output {
    let mut args = vec![
        "reproduce",
        "--prior",
        &f.prior,
        "--scene",
        &f.scene,
        "-o",
        f.traj.to_str().unwrap(),
        "--report",
        f.report.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    clamp(&args)
}

const HINGE: &str = "collision-hinge:epsilon=0.05,sigma=0.005,checks_between=2";

#[test]
fn reproduces_around_an_obstacle_and_reports() {
    for solver in ["gauss-newton", "clarabel-sqp:epsilon=0.05"] {
        let f = files();
        let out = run(
            &f,
            &[
                "--start", "0,0,0", "--goal", "1,0,0", "--event", HINGE, "--solver", solver,
                "--repeat", "3",
            ],
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{solver}: {err}");
        let traj = io::read_trajectory(&f.traj).unwrap();
        assert_eq!(traj.times().len(), 31);
        let r = report(&f.report);
        assert_eq!(r["format"], "clamp-reproduce-report");
        assert_eq!(r["converged"], true);
        assert_eq!(r["repeat"], 3);
        assert_eq!(r["seconds"].as_array().unwrap().len(), 3);
        assert!(r["median_seconds"].as_f64().unwrap() > 0.0);
        for kind in ["prior", "start", "goal", "collision-hinge"] {
            assert!(r["cost"]["by_kind"][kind].is_number(), "{kind}: {r}");
        }
        let obstacles = r["clearance"]["obstacles"].as_array().unwrap();
        assert_eq!(obstacles.len(), 1);
        assert_eq!(obstacles[0]["obstacle"], "crate");
        assert!(r["clearance"]["min"].as_f64().unwrap() > 0.0, "{r}");
        assert!(r["solve"]["cost"].as_array().unwrap().len() >= 2);
    }
}

#[test]
fn a_coarse_stage_is_reported_when_asked_for() {
    // N = 30 is below `auto`'s threshold: no stage; stride 10 keeps 4 states.
    for (coarse, states) in [("auto", None), ("off", None), ("10", Some(4))] {
        let f = files();
        let out = run(
            &f,
            &[
                "--start", "0,0,0", "--goal", "1,0,0", "--event", HINGE, "--coarse", coarse,
            ],
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{coarse}: {err}");
        let r = report(&f.report);
        let stage = &r["solve"]["coarse"];
        match states {
            None => assert!(stage.is_null(), "{coarse}: {r}"),
            Some(n) => {
                assert_eq!(stage["stride"], 10, "{r}");
                assert_eq!(stage["states"], n, "{r}");
                assert_eq!(stage["report"]["converged"], true, "{r}");
                assert!(err.contains("coarse stage"), "{err}");
            }
        }
        assert!(
            r["clearance"]["min"].as_f64().unwrap() > 0.0,
            "{coarse}: {r}"
        );
    }
}

#[test]
fn events_from_a_toml_file() {
    let f = files();
    let ev = f.traj.with_file_name("events.toml");
    std::fs::write(
        &ev,
        "[[event]]\nname = \"via-point\"\nt = 0.5\nposition = [0.5, 0.3, 0.0]\nsigma = 0.001\n",
    )
    .unwrap();
    let out = run(&f, &["--start", "0,0,0", "--events", ev.to_str().unwrap()]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let traj = io::read_trajectory(&f.traj).unwrap();
    let mid = traj.state(15);
    assert!((mid[1] - 0.3).abs() < 1e-2, "{mid:?}");
}

#[test]
fn non_convergence_still_writes_marked_outputs_and_exits_1() {
    let f = files();
    let out = run(
        &f,
        &[
            "--start",
            "0,0,0",
            "--goal",
            "1,0,0",
            "--event",
            HINGE,
            "--solver",
            "gauss-newton:max_iterations=1",
        ],
    );
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("NOT converged"));
    assert!(io::read_trajectory(&f.traj).is_ok());
    let r = report(&f.report);
    assert_eq!(r["converged"], false);
    assert_eq!(r["solve"]["termination"], "max-iterations");
}

#[test]
fn bad_input_exits_2_naming_the_flag_and_writes_nothing() {
    let cases: &[(&[&str], &str)] = &[
        (&["--start", "0.5,0.03,0.02"], "inside an obstacle"),
        (&["--goal", "1,0"], "--goal"),
        (&["--start", "NaN,0,0"], "--start"),
        (&["--start", "0,zero,0"], "--start"),
        (
            &["--event", "via-point:t=3,position=0;0;0"],
            "within the prior's grid",
        ),
        (&["--event", "collision-hinge:sigma=-1"], "--event"),
        (&["--solver", "newton"], "no solver named `newton`"),
        (&["--repeat", "0"], "--repeat"),
        (&["--repeat", "1000000000000"], "expected 1 to 10000"),
        (&["--radius", "-0.1"], "--radius"),
        (&["--radius", "1e300"], "--radius"),
        (&["--start", "1e300,0,0"], "overflow"),
        (
            &["--event", "via-point:t=0.5,position=0;1e200;0"],
            "overflow",
        ),
        (&["--coarse", "0"], "--coarse"),
        (&["--coarse", "fine"], "expected `off`, `auto` or a stride"),
    ];
    for (extra, needle) in cases {
        let f = files();
        let out = run(&f, extra);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: {err}");
        assert!(
            !f.traj.exists() && !f.report.exists(),
            "{extra:?} wrote output"
        );
    }
}

#[test]
fn a_prior_with_nan_is_refused() {
    let f = files();
    let text = std::fs::read_to_string(&f.prior).unwrap();
    let bad = text.replacen("0.0001", "NaN", 1);
    assert_ne!(bad, text);
    std::fs::write(&f.prior, bad).unwrap();
    let out = run(&f, &["--start", "0,0,0"]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!f.traj.exists());
}
