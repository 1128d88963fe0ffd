//! A prior far stiffer than its events, end to end: six demos that differ only by a
//! constant offset and a constant speed are fitted exactly by every transition, so the
//! batch learner's process noise is its variance floor. `gauss-newton` weighs start and
//! goal (σ = 1 mm) against that prior, and before the hold's penalty grew it missed the
//! start by 11.5 σ even on the demos' own task. Now, on that task and on one the demos
//! never covered, it ends valid with start and goal within the hold's 0.1 σ, on the
//! trajectory `clarabel-sqp` finds with them as equalities.

use std::path::Path;

use clamp::api::io;
mod common;
use common::{clamp, write};

const SCENE: &str = "[[obstacle]]\nshape = \"box\"\nsize = [0.1, 0.1, 0.1]\n\
                     position = [0.25, -0.3, 0.1]\n\n[[obstacle]]\nshape = \"sphere\"\n\
                     radius = 0.05\nposition = [0.12, -0.45, 0.35]\n";

/// Demo `k = 0..6`: `(0.5 − 0.25 t, −0.3 t + 0.01 k, 0.2 + 0.02 k t)`, `t = 0.02 i`,
/// `i = 0..=100`; their paths.
fn demos(dir: &Path) -> Vec<String> {
    (0..6)
        .map(|k| {
            let k = k as f64;
            let mut s = String::from("t,x,y,z\n");
            for i in 0..=100 {
                let t = 0.02 * i as f64;
                let p = [0.5 - 0.25 * t, -0.3 * t + 0.01 * k, 0.2 + 0.02 * k * t];
                s.push_str(&format!("{t},{},{},{}\n", p[0], p[1], p[2]));
            }
            write(dir, &format!("demo{k}.csv"), &s)
        })
        .collect()
}

/// The positions of a trajectory CSV.
fn positions(path: &Path) -> Vec<Vec<f64>> {
    let t = io::read_trajectory(path).unwrap();
    (0..t.len()).map(|i| t.position(i).to_vec()).collect()
}

/// `clamp reproduce` of `prior` from `start` to `goal` with `solver`: its exit code,
/// stderr and positions.
fn reproduce(
    dir: &Path,
    prior: &str,
    scene: &str,
    (start, goal): (&str, &str),
    solver: &str,
) -> (Option<i32>, String, Vec<Vec<f64>>) {
    let traj = dir.join(format!("{solver}.csv"));
    let out = clamp(&[
        "reproduce",
        "--prior",
        prior,
        "--scene",
        scene,
        "--start",
        start,
        "--goal",
        goal,
        "--solver",
        solver,
        "-o",
        traj.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    (out.status.code(), err, positions(&traj))
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn a_prior_at_the_variance_floor_is_reproduced_valid_on_the_sqp_trajectory() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let demos = demos(d);
    let prior = d.join("prior.json").display().to_string();
    let mut args = vec!["learn"];
    args.extend(demos.iter().map(String::as_str));
    args.extend(["--steps", "100", "-o", &prior]);
    let out = clamp(&args);
    let said =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{said}");
    assert!(
        said.contains("variance floor"),
        "the learner says so: {said}"
    );
    let scene = write(d, "room.toml", SCENE);
    let tasks = [
        (
            "0.5,0,0.2",
            [0.5, 0.0, 0.2],
            "0,-0.6,0.25",
            [0.0, -0.6, 0.25],
        ),
        (
            "0.3,0.2,0.4",
            [0.3, 0.2, 0.4],
            "-0.2,-0.5,0.1",
            [-0.2, -0.5, 0.1],
        ),
    ];
    for (start, s, goal, g) in tasks {
        let (code, err, gn) = reproduce(d, &prior, &scene, (start, goal), "gauss-newton");
        assert_eq!(code, Some(0), "{start} → {goal}: {err}");
        let (code, err, sqp) = reproduce(d, &prior, &scene, (start, goal), "clarabel-sqp");
        assert_eq!(code, Some(0), "{start} → {goal}: {err}");
        // Within the hold's tolerance, 0.1 σ of the events' 1 mm.
        let (first, last) = (&gn[0], &gn[gn.len() - 1]);
        assert!(distance(first, &s) <= 1e-4, "{start}: {first:?}");
        assert!(distance(last, &g) <= 1e-4, "{goal}: {last:?}");
        let gap = gn
            .iter()
            .zip(&sqp)
            .map(|(a, b)| distance(a, b))
            .fold(0.0, f64::max);
        assert!(gap <= 1e-3, "{start} → {goal}: {gap} m from clarabel-sqp's");
    }
}
