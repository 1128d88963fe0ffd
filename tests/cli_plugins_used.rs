//! `clamp learn`, `clamp update` and `clamp weights` say once, on stderr, which plugins and
//! parameters they used, every default resolved, in the word syntax their flags accept:
//! the words given back as flags choose the same thing.

use std::path::Path;
mod common;
use common::{clamp, write};

/// A demo along x at height y = offset (see [`common::write_demo`]).
fn demo(dir: &Path, name: &str, offset: f64) -> String {
    common::write_demo(dir, name, offset)
}

const ROOM: &str = common::SPHERE_ROOM;

const BATCH: &str = "batch:lambda=1e-6,structure=per-axis,ridge_on_bias=true,\
                     ridge_relative=true,variance_floor=1e-8,variance_floor_abs=0,min_weight=1e-6,\
                     prior=constant-velocity,kappa=0.5";
const INCREMENTAL: &str = "incremental:alpha=1e10,beta=1e10,structure=per-axis,\
                           variance_floor=1e-8,variance_floor_abs=0,min_weight=1e-6,\
                           prior=constant-velocity,kappa=0.5";

/// Run `clamp` and return its stderr; it must succeed.
fn stderr_of(args: &[&str]) -> String {
    let o = clamp(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
    err
}

/// The one line of `stderr` that starts with `command: `.
fn used_line(stderr: &str, command: &str) -> String {
    let prefix = format!("{command}: ");
    let lines: Vec<&str> = stderr.lines().filter(|l| l.starts_with(&prefix)).collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    lines[0].to_string()
}

/// The word of the part `what WORD (why)` of a line.
fn word_of<'a>(line: &'a str, what: &str) -> &'a str {
    let (_, parts) = line.split_once(": ").expect("`command: ` starts the line");
    let part = parts
        .split("; ")
        .find_map(|p| p.strip_prefix(&format!("{what} ")))
        .unwrap_or_else(|| panic!("no `{what}` in {line}"));
    part.split(" (").next().unwrap()
}

#[test]
fn learn_says_every_plugin_and_parameter_and_the_words_choose_them_again() {
    let dir = tempfile::tempdir().unwrap();
    let d: Vec<String> = (0..3)
        .map(|k| demo(dir.path(), &format!("d{k}.csv"), 0.15 + 0.05 * k as f64))
        .collect();
    let room = write(dir.path(), "room.toml", ROOM);
    let (a, b) = (
        dir.path().join("a.json").display().to_string(),
        dir.path().join("b.json").display().to_string(),
    );
    let prep = ["--align", "dtw", "--band", "3", "--velocity", "spline"];
    let mut args = vec!["learn", &d[0], &d[1], &d[2], "--scene", &room];
    args.extend(prep);
    args.extend(["-o", &a]);
    let line = used_line(&stderr_of(&args), "learn");
    assert_eq!(
        line,
        format!(
            "learn: learner {BATCH} (default); weight obstacle-hinge:epsilon=0.3,sigma=0.01 \
             (default with a scene); align dtw (band 3); velocity spline; steps 11 (the first \
             demo's samples); duration mean"
        )
    );
    let (learner, weight) = (word_of(&line, "learner"), word_of(&line, "weight"));
    let mut again = vec!["learn", &d[0], &d[1], &d[2], "--scene", &room];
    again.extend(prep);
    again.extend(["--learner", learner, "--weight", weight]);
    again.extend(["-o", &b]);
    let line = used_line(&stderr_of(&again), "learn");
    assert_eq!(
        line,
        format!(
            "learn: learner {BATCH}; weight obstacle-hinge:epsilon=0.3,sigma=0.01; align dtw \
             (band 3); velocity spline; steps 11 (the first demo's samples); duration mean"
        )
    );
    assert_eq!(
        std::fs::read_to_string(&a).unwrap(),
        std::fs::read_to_string(&b).unwrap()
    );
}

#[test]
fn update_says_what_the_state_holds() {
    let dir = tempfile::tempdir().unwrap();
    let d: Vec<String> = (0..3)
        .map(|k| demo(dir.path(), &format!("d{k}.csv"), 0.15 + 0.05 * k as f64))
        .collect();
    let room = write(dir.path(), "room.toml", ROOM);
    let p = |n: &str| dir.path().join(n).display().to_string();
    let (prior, state) = (p("prior.json"), p("state.json"));
    let err = stderr_of(&[
        "learn",
        &d[0],
        &d[1],
        "--scene",
        &room,
        "--learner",
        "incremental",
        "--weight",
        "obstacle-hinge:sigma=0.02",
        "-o",
        &prior,
        "--state",
        &state,
    ]);
    assert_eq!(
        used_line(&err, "learn"),
        format!(
            "learn: learner {INCREMENTAL}; weight obstacle-hinge:epsilon=0.3,sigma=0.02; align \
             none; velocity auto; steps 11 (the first demo's samples); duration mean"
        )
    );
    let err = stderr_of(&[
        "update", "--state", &state, &d[2], "--scene", &room, "-o", &prior,
    ]);
    assert_eq!(
        used_line(&err, "update"),
        format!(
            "update: learner {INCREMENTAL} (from the state); weight \
             obstacle-hinge:epsilon=0.3,sigma=0.02 (from the state); align none; velocity \
             auto; steps 11 (the state's grid); duration mean"
        )
    );
}

#[test]
fn weights_says_its_weight_and_body() {
    let dir = tempfile::tempdir().unwrap();
    let d = demo(dir.path(), "d.csv", 0.15);
    let room = write(dir.path(), "room.toml", ROOM);
    let out = dir.path().join("w.csv").display().to_string();
    let err = stderr_of(&["weights", &d, "--scene", &room, "-o", &out]);
    assert_eq!(
        used_line(&err, "weights"),
        "weights: weight obstacle-hinge:epsilon=0.3,sigma=0.01 (default); body point (radius \
         0 m)"
    );
    let err = stderr_of(&[
        "weights", &d, "--scene", &room, "--weight", "uniform", "--radius", "0.02", "-o", &out,
    ]);
    assert_eq!(
        used_line(&err, "weights"),
        "weights: weight uniform; body point (radius 0.02 m)"
    );
}
