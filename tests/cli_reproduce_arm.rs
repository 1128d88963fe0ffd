//! `clamp reproduce --robot jaco2` end to end, in the elbow-sweep scene: joint-space and
//! end-effector CSVs, report contents (every sphere's clearance per obstacle), both
//! solvers, exit codes on bad input (nothing written) and on non-convergence (outputs
//! written and marked).

#[path = "../crates/jaco2/tests/support/arm.rs"]
mod sweep;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use clamp::api::nalgebra::Vector3;
use clamp::api::{io, Scene};
use clamp::jaco2::JACO2_HOME;
use sweep::{Sweep, GOAL_Q};

fn clamp(args: &[String]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_clamp"))
        .args(args)
        .output()
        .expect("the clamp binary runs")
}

fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(",")
}

struct Files {
    dir: tempfile::TempDir,
    sweep: Sweep,
    prior: PathBuf,
    scene: PathBuf,
    traj: PathBuf,
    report: PathBuf,
}

impl Files {
    /// The sweep of `states` states with its three boxes.
    fn new(states: usize) -> Self {
        Files::with(states, 0)
    }

    /// The sweep with its boxes from the `first` on (1: without the box in the elbow's
    /// way).
    fn with(states: usize, first: usize) -> Self {
        let dir = tempfile::tempdir().unwrap();
        let sweep = Sweep::new(states, true);
        let prior = dir.path().join("prior.json");
        io::write_prior(&prior, &sweep.prior).unwrap();
        let scene = dir.path().join("room.toml");
        let boxes = Scene::new(sweep.scene.obstacles()[first..].to_vec());
        io::write_scene(&scene, &boxes).unwrap();
        Files {
            traj: dir.path().join("arm.csv"),
            report: dir.path().join("report.json"),
            dir,
            sweep,
            prior,
            scene,
        }
    }

    fn ee(&self) -> PathBuf {
        self.dir.path().join("arm_ee.csv")
    }

    /// `clamp reproduce --robot jaco2` from the home pose with `extra` flags.
    fn run(&self, extra: &[&str]) -> Output {
        let mut args: Vec<String> = [
            "reproduce",
            "--robot",
            "jaco2",
            "--prior",
            path(&self.prior),
            "--scene",
            path(&self.scene),
            "-o",
            path(&self.traj),
            "--report",
            path(&self.report),
            "--qc",
            "0.1",
        ]
        .map(String::from)
        .to_vec();
        args.extend(extra.iter().map(|s| s.to_string()));
        clamp(&args)
    }
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn report(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

const HINGE: &str = "collision-hinge:epsilon=0.03,sigma=0.005,checks_between=4";

#[test]
fn gauss_newton_from_the_straight_line_clears_the_box_and_writes_both_paths() {
    let f = Files::new(11);
    let start = list(&JACO2_HOME);
    let goal = list(&GOAL_Q);
    let out = f.run(&[
        "--start-q",
        &start,
        "--goal-q",
        &goal,
        "--initial",
        "straight",
        "--event",
        HINGE,
        "--solver",
        "gauss-newton:relative_tolerance=1e-2",
        "--repeat",
        "2",
        "--velocity-limits",
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let text = std::fs::read_to_string(&f.traj).unwrap();
    assert!(
        text.starts_with("t,q1,q2,q3,q4,q5,q6,q7,dq1,dq2,dq3,dq4,dq5,dq6,dq7\n"),
        "{text}"
    );
    let joints = io::read_trajectory(&f.traj).unwrap();
    assert_eq!(joints.len(), 11);
    let ee_text = std::fs::read_to_string(f.ee()).unwrap();
    assert!(ee_text.starts_with("t,x,y,z,dx,dy,dz\n"), "{ee_text}");
    let ee = io::read_trajectory(&f.ee()).unwrap();
    assert_eq!(ee.times(), joints.times());
    let last = ee.position(10);
    let error = (Vector3::from_column_slice(last) - f.sweep.goal_tip).norm();
    assert!(error < 1e-2, "goal error {error}");

    let r = report(&f.report);
    assert_eq!(r["format"], "clamp-reproduce-report");
    assert_eq!(r["robot"], "jaco2");
    assert_eq!(r["initial"], "straight");
    assert_eq!(r["qc"], 0.1);
    assert_eq!(r["converged"], true);
    assert_eq!(r["repeat"], 2);
    assert_eq!(r["seconds"].as_array().unwrap().len(), 2);
    for kind in [
        "prior",
        "gp-prior",
        "joint-limit",
        "start",
        "goal",
        "collision-hinge",
    ] {
        assert!(r["cost"]["by_kind"][kind].is_number(), "{kind}: {r}");
    }
    assert_eq!(r["valid"], true);
    assert!(
        r["clearance"]["lower_bound"].as_f64().unwrap() >= 0.0,
        "{r}"
    );
    assert_eq!(r["motion"]["coordinates"].as_array().unwrap().len(), 7);
    let obstacles = r["clearance"]["obstacles"].as_array().unwrap();
    assert_eq!(obstacles.len(), 3);
    for o in obstacles {
        assert!(o["clearance"].as_f64().unwrap() >= 0.0, "{o}");
    }
    assert!(r["clearance"]["min"].as_f64().unwrap() >= 0.0);
    assert_eq!(r["outputs"]["end_effector"], path(&f.ee()));
}

#[test]
fn joint_velocities_over_their_limits_are_invalid_and_exit_1() {
    // The same solve without the velocity hinge (and no retry): the joints outrun their
    // URDF limits.
    let f = Files::new(11);
    let (start, goal) = (list(&JACO2_HOME), list(&GOAL_Q));
    let args = [
        "--start-q",
        &start,
        "--goal-q",
        &goal,
        "--initial",
        "straight",
        "--event",
        HINGE,
        "--solver",
        "gauss-newton:relative_tolerance=1e-2",
        "--no-velocity-limits",
        "--no-retry",
    ];
    let out = f.run(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        f.traj.exists(),
        "an invalid result still writes its outputs"
    );
    let r = report(&f.report);
    assert_eq!(r["valid"], false);
    assert_eq!(
        (&r["initial"], &r["attempts"], &r["endpoints"]),
        (&"straight".into(), &1.into(), &0.into())
    );
    let reasons = r["verdict"]["reasons"].as_array().unwrap();
    assert!(
        reasons.iter().all(|x| x["reason"] == "velocity-limit"),
        "{reasons:?}"
    );
    assert!(err.contains("exceeds its velocity limit"), "{err}");
    // With the velocity limits scaled up 10×, the same path is valid.
    let mut scaled = args.to_vec();
    scaled.extend(["--verdict", "velocity_scale=10"]);
    let out = f.run(&scaled);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The flag and its negation together are refused.
    let mut both = args.to_vec();
    both.push("--velocity-limits");
    assert_eq!(f.run(&both).status.code(), Some(2));
}

/// Clarabel-sqp is slow in debug builds: here the table and the pillar only, which the
/// mean-path IK already clears (the sweep box itself is in crates/jaco2/tests). The
/// endpoints are soft costs: held as hard equalities, the nonlinear end-effector goal
/// makes clarabel-sqp creep (the merit falls a few per cent per iteration).
#[test]
fn clarabel_sqp_from_the_mean_path_ik_to_an_end_effector_goal() {
    let f = Files::with(5, 1);
    let start = list(&JACO2_HOME);
    let goal = list(f.sweep.goal_tip.as_slice());
    let ee = f.dir.path().join("tip.csv");
    let out = f.run(&[
        "--start-q",
        &start,
        "--goal",
        &goal,
        "--event",
        HINGE,
        "--solver",
        "clarabel-sqp:epsilon=0.01,endpoints=soft,relative_tolerance=1e-2,max_iterations=40",
        "--initial",
        "ik",
        "--ee-out",
        path(&ee),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{err}");
    let r = report(&f.report);
    assert_eq!(r["initial"], "ik");
    assert_eq!(r["solve"]["solver"], "clarabel-sqp");
    assert!(r["clearance"]["min"].as_f64().unwrap() >= 0.0, "{r}");
    assert_eq!(r["clearance"]["obstacles"].as_array().unwrap().len(), 2);
    let tip = io::read_trajectory(&ee).unwrap();
    let last = tip.position(4);
    let error = (Vector3::from_column_slice(last) - f.sweep.goal_tip).norm();
    assert!(error < 1e-2, "goal error {error}");
    assert!(!f.ee().exists());
}

#[test]
fn non_convergence_still_writes_marked_outputs_and_exits_1() {
    let f = Files::new(5);
    let start = list(&JACO2_HOME);
    let goal = list(f.sweep.goal_tip.as_slice());
    let out = f.run(&[
        "--start-q",
        &start,
        "--goal",
        &goal,
        "--event",
        HINGE,
        "--solver",
        "gauss-newton:max_iterations=1",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("NOT converged"));
    assert!(io::read_trajectory(&f.traj).is_ok());
    assert!(io::read_trajectory(&f.ee()).is_ok());
    let r = report(&f.report);
    assert_eq!(r["converged"], false);
    assert_eq!(r["solve"]["termination"], "max-iterations");
}

#[test]
fn bad_input_exits_2_naming_the_flag_and_writes_nothing() {
    let home = list(&JACO2_HOME);
    let goal = "0.3,0.2,0.5";
    let inside_box = {
        let f = Files::new(3);
        list(f.sweep.scene.obstacles()[0].position().as_slice())
    };
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--goal", goal], "--start"),
        (vec!["--start-q", &home], "--goal"),
        (vec!["--start-q", "4,3,2", "--goal", goal], "--start-q"),
        (vec!["--start-q", "0,0,0,0,0,0,0", "--goal", goal], "q2"),
        (vec!["--start-q", &home, "--goal", "0.3,0.2"], "--goal"),
        (vec!["--start-q", &home, "--goal", "0.3,nope,0.5"], "--goal"),
        (vec!["--start-q", &home, "--goal", "3,0,0.5"], "reach"),
        (
            vec!["--start-q", &home, "--goal", &inside_box],
            "inside an obstacle",
        ),
        (
            vec!["--start-q", &home, "--goal", goal, "--qc", "-1"],
            "--qc",
        ),
        (
            vec!["--start-q", &home, "--goal", goal, "--initial", "line"],
            "--initial",
        ),
        (
            vec!["--start-q", &home, "--goal", goal, "--repeat", "0"],
            "--repeat",
        ),
        (
            vec!["--start-q", &home, "--goal", goal, "--radius", "0.1"],
            "--radius",
        ),
        (
            vec!["--start-q", &home, "--start", goal, "--goal", goal],
            "--start",
        ),
        (
            vec!["--start-q", &home, "--goal", goal, "--solver", "newton"],
            "no solver named `newton`",
        ),
        (
            vec!["--start-q", &home, "--goal", goal, "--coarse", "fine"],
            "--coarse",
        ),
        (
            vec![
                "--start-q",
                &home,
                "--goal",
                goal,
                "--event",
                "collision-hinge:sigma=-1",
            ],
            "--event",
        ),
    ];
    for (extra, needle) in &cases {
        let f = Files::new(3);
        let out = f.run(extra);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra:?}: {err}");
        assert!(err.contains(needle), "{extra:?}: `{needle}` not in {err}");
        assert!(!f.traj.exists() && !f.ee().exists() && !f.report.exists());
    }
    // The end-effector output may not overwrite the trajectory.
    let f = Files::new(3);
    let out = f.run(&[
        "--start-q",
        &home,
        "--goal",
        goal,
        "--ee-out",
        path(&f.traj),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--ee-out"));
    // The arm flags need --robot.
    let out = clamp(
        &[
            "reproduce",
            "--prior",
            "p.json",
            "-o",
            "o.csv",
            "--start-q",
            &home,
        ]
        .map(String::from),
    );
    assert_eq!(out.status.code(), Some(2));
}
