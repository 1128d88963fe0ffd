//! `clamp run` and `clamp synth` against careless or hostile experiments (issue 14): output
//! names that collide or cannot be file names, reruns into folders with earlier outputs
//! or foreign files, cases that can only fail after other work, DTW on overflowing demos,
//! and demo counts a run would refuse. Every refusal is exit code 2 before any work.

use std::path::Path;
mod common;
use common::{clamp, write};

/// Two quick cases in the reaching scenario's rooms, two variants.
const SMALL: &str = r#"
name = "small"
learner = "batch"
weight = "obstacle-hinge"
solver = "gauss-newton"
[data]
scenario = "reaching"
seed = 4
demos = 6
[preprocess]
steps = 20
[[case]]
name = "first"
scene = "room_empty"
start = [-0.4, -0.08, 0.2]
[[case]]
name = "second"
scene = "room_empty"
start = [0.1, -0.05, 0.15]
[[variant]]
name = "weighted"
[[variant]]
name = "plain"
weight = "uniform"
"#;

/// Run `clamp run` on `text` (written beside the output folder); its exit code, stderr,
/// the experiment's path and the output folder.
fn run_text(dir: &Path, text: &str) -> (Option<i32>, String, String, std::path::PathBuf) {
    let exp = write(dir, "exp.toml", text);
    let out = dir.join("out");
    let o = clamp(&["run", &exp, "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    (o.status.code(), err, exp, out)
}

/// `text` is refused with exit code 2 before any work: the message names the file and
/// holds every `expect`; nothing is learned and nothing is written.
fn refused(text: &str, expect: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let (code, err, exp, out) = run_text(dir.path(), text);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains(&exp), "names the file: {err}");
    for e in expect {
        assert!(err.contains(e), "expected `{e}` in: {err}");
    }
    assert!(
        !err.contains(": learned ("),
        "refused before learning: {err}"
    );
    assert!(!out.exists(), "nothing is written");
    err
}

fn rename_case(text: &str, from: &str, to: &str) -> String {
    text.replace(&format!("name = \"{from}\""), &format!("name = \"{to}\""))
}

#[test]
fn a_case_named_like_a_file_of_the_run_is_refused() {
    refused(
        &rename_case(SMALL, "second", "weights"),
        &["case[2].name", "weights.csv", "its weights"],
    );
    // Any case: the name is compared as a file name, ignoring case.
    refused(
        &rename_case(SMALL, "second", "Weights"),
        &["case[2].name", "Weights.csv"],
    );
}

#[test]
fn names_that_sanitise_alike_are_refused() {
    let text = rename_case(&rename_case(SMALL, "first", "a/b"), "second", "a_b");
    refused(
        &text,
        &["case[2].name", "case[1] `a/b`", "reproduction_a_b.svg"],
    );
    let text = rename_case(&rename_case(SMALL, "weighted", "w/1"), "plain", "w_1");
    refused(&text, &["variant[2].name", "variant[1] `w/1`", "w_1"]);
    let text = rename_case(&rename_case(SMALL, "first", "Room"), "second", "room");
    refused(&text, &["case[2].name", "ignoring case"]);
    // A variant folder named like the plots folder.
    refused(
        &rename_case(SMALL, "plain", "plots"),
        &["variant[2].name", "plots"],
    );
}

#[test]
fn an_empty_name_is_refused() {
    refused(
        &rename_case(SMALL, "weighted", ""),
        &["variant[1].name", "empty name"],
    );
    refused(
        &rename_case(SMALL, "second", ""),
        &["case[2].name", "empty name"],
    );
}

#[test]
fn a_name_too_long_for_a_file_name_is_refused_up_front() {
    // 250 bytes is a legal file name, but `plots/reproduction_<name>.png` is not.
    let long = "c".repeat(250);
    let err = refused(
        &rename_case(SMALL, "second", &long),
        &["case[2].name", "bytes", "255"],
    );
    assert!(err.contains("shorten the name by at least"), "{err}");
}

#[test]
fn with_the_arm_a_case_and_its_end_effector_file_collide() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/jaco2_reaching.toml"
    ))
    .unwrap();
    let text = rename_case(
        &rename_case(&text, "displaced-open", "c1"),
        "empty-room-open",
        "c1_ee",
    );
    refused(&text, &["case[2].name", "c1_ee.csv", "end-effector path"]);
}

#[test]
fn a_long_but_legal_name_runs() {
    let dir = tempfile::tempdir().unwrap();
    let long = "l".repeat(200);
    let text = rename_case(SMALL, "second", &long)
        .replace("[[variant]]\nname = \"plain\"\nweight = \"uniform\"\n", "");
    let (code, err, _, out) = run_text(dir.path(), &text);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.join("weighted").join(format!("{long}.csv")).is_file());
    assert!(out
        .join("plots")
        .join(format!("reproduction_{long}.png"))
        .is_file());
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn a_rerun_replaces_the_earlier_outputs_and_keeps_foreign_files() {
    let dir = tempfile::tempdir().unwrap();
    let (code, err, _, out) = run_text(dir.path(), SMALL);
    assert_eq!(code, Some(0), "{err}");
    assert!(out.join("weighted/second.csv").is_file());
    assert!(out.join(".clamp-run.json").is_file());
    // Files clamp did not write stay, wherever they are.
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    std::fs::write(out.join("weighted/notes.txt"), "mine").unwrap();
    // The rerun drops the second case and the second variant.
    let text = SMALL
        .replace(
            "[[case]]\nname = \"second\"\nscene = \"room_empty\"\nstart = [0.1, -0.05, 0.15]\n",
            "",
        )
        .replace("[[variant]]\nname = \"plain\"\nweight = \"uniform\"\n", "");
    let (code, err, _, out) = run_text(dir.path(), &text);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(
        names(&out),
        [
            ".clamp-run.json",
            ".clamp-work",
            "config.toml",
            "metrics.json",
            "notes.txt",
            "plots",
            "summary.md",
            "weighted"
        ]
    );
    assert_eq!(
        names(&out.join("weighted")),
        ["first.csv", "notes.txt", "prior.json", "weights.csv"]
    );
    let plots = names(&out.join("plots"));
    assert!(
        plots
            .iter()
            .all(|p| !p.contains("second") && !p.contains("plain")),
        "{plots:?}"
    );
    assert!(
        plots.contains(&"reproduction_first.svg".to_string()),
        "{plots:?}"
    );
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
    // The marker lists what this run wrote, and no temporary file is left.
    let marker = std::fs::read_to_string(out.join(".clamp-run.json")).unwrap();
    assert!(
        marker.contains("weighted/first.csv") && !marker.contains("second"),
        "{marker}"
    );
    assert!(!marker.contains("notes.txt"), "{marker}");
    for d in [out.clone(), out.join("weighted"), out.join("plots")] {
        assert!(
            names(&d).iter().all(|n| !n.ends_with(".tmp")),
            "{:?}",
            names(&d)
        );
    }
}

#[test]
fn a_folder_clamp_did_not_write_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("thesis.tex"), "mine").unwrap();
    let exp = write(dir.path(), "exp.toml", SMALL);
    let o = clamp(&["run", &exp, "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("thesis.tex") && err.contains(".clamp-run.json"),
        "{err}"
    );
    assert!(!err.contains(": learned ("), "{err}");
    assert_eq!(names(&out), ["thesis.tex"]);
    // A marker that points outside the folder is refused too.
    std::fs::write(
        out.join(".clamp-run.json"),
        r#"{"format": "clamp-run-outputs", "version": 1, "files": ["../exp.toml"], "folders": []}"#,
    )
    .unwrap();
    let o = clamp(&["run", &exp, "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("files[0]") && err.contains("inside the folder"),
        "{err}"
    );
    assert!(dir.path().join("exp.toml").is_file());
}

#[test]
fn every_case_of_every_variant_is_checked_before_any_work() {
    let last_case = "[[case]]\nname = \"last\"\nscene = \"room\"\n";
    // A 2-D start for a 3-D prior, in the last case.
    refused(
        &SMALL.replacen(
            "[[variant]]",
            &format!("{last_case}start = [0.1, 0.2]\n[[variant]]"),
            1,
        ),
        &["variant[1].case[3].start", "2 coordinates", "3"],
    );
    // A start inside an obstacle of its room (box1 of the reaching room).
    refused(
        &SMALL.replacen(
            "[[variant]]",
            &format!("{last_case}start = [0.28, -0.46, 0.075]\n[[variant]]"),
            1,
        ),
        &["case[3].start", "inside an obstacle"],
    );
    // A via-point time off the prior's grid.
    refused(
        &SMALL.replacen(
            "[[variant]]",
            &format!(
                "{last_case}via = [{{ t = 100.0, position = [0.1, -0.4, 0.2] }}]\n[[variant]]"
            ),
            1,
        ),
        &["case[3].via[0].t", "found 100", "grid"],
    );
    // No steps in the second variant: named with its file and variant.
    refused(
        &SMALL.replace(
            "weight = \"uniform\"",
            "weight = \"uniform\"\npreprocess = { steps = 0 }",
        ),
        &["variant[2].preprocess.steps", "found 0", "`plain`"],
    );
}

#[test]
fn a_case_that_fails_on_the_learned_prior_fails_before_any_solve() {
    // The goal is out of the arm's reach: only the prior's set-up finds it, after
    // learning and before the first case is solved.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/jaco2_reaching.toml"
    ))
    .unwrap()
    .replace("steps = 30", "steps = 8")
    .replace("demos = 16", "demos = 4")
    .replace(
        "name = \"empty-room-open\"\nscene = \"room_empty\"\nstart = [-0.4, -0.08, 0.2]",
        "name = \"empty-room-open\"\nscene = \"room_empty\"\nstart = [-0.4, -0.08, 0.2]\ngoal = [3.0, 3.0, 3.0]",
    );
    let dir = tempfile::tempdir().unwrap();
    let (code, err, exp, out) = run_text(dir.path(), &text);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains(&exp) && err.contains("case[2]"), "{err}");
    assert!(err.contains("out of reach"), "{err}");
    assert!(err.contains(": learned ("), "found after learning: {err}");
    assert!(
        !err.contains(": case displaced-open"),
        "before any solve: {err}"
    );
    assert!(!out.exists());
}

#[test]
fn dtw_on_overflowing_demos_is_bad_input_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    write(dir.path(), "a.csv", "t,x\n0,0\n1,1\n2,2\n3,3\n");
    write(
        dir.path(),
        "b.csv",
        "t,x\n0,1e200\n1,2e200\n2,3e200\n3,4e200\n4,5e200\n",
    );
    let text = "name = \"dtw\"\n[data]\nfiles = [\"a.csv\", \"b.csv\"]\n\
                [preprocess]\nalign = \"dtw\"\n[[case]]\nname = \"c\"\n";
    let (code, err, _, out) = run_text(dir.path(), text);
    assert_eq!(code, Some(2), "exit 2 with a message, no panic: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(err.contains("b.csv") || err.contains("a.csv"), "{err}");
    assert!(!out.exists());
}

#[test]
fn a_manifest_with_unknown_keys_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let synth = dir.path().join("demos");
    let o = clamp(&[
        "synth",
        "reaching",
        "--out",
        synth.to_str().unwrap(),
        "--demos",
        "2",
    ]);
    assert_eq!(o.status.code(), Some(0));
    let manifest = synth.join("scenario.toml");
    let text = std::fs::read_to_string(&manifest).unwrap();
    let exp = "name = \"m\"\n[data]\nmanifest = \"demos/scenario.toml\"\n[[case]]\nname = \"c\"\n";
    for (bad, key) in [
        (text.replace("scenario = ", "senario = "), "senario"),
        (text.replacen("scene = ", "room = ", 1), "demo[1].room"),
    ] {
        std::fs::write(&manifest, bad).unwrap();
        let (code, err, _, _) = run_text(dir.path(), exp);
        assert_eq!(code, Some(2), "{err}");
        assert!(err.contains("scenario.toml") && err.contains(key), "{err}");
    }
}

#[test]
fn synth_refuses_demo_counts_that_run_would_refuse() {
    let dir = tempfile::tempdir().unwrap();
    for which in ["reaching", "placing"] {
        for k in ["0", "100000000000"] {
            let out = dir.path().join(format!("{which}{k}"));
            let o = clamp(&["synth", which, "--out", out.to_str().unwrap(), "--demos", k]);
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{which} {k}: {err}");
            assert!(err.contains("--demos"), "{err}");
            assert!(!out.exists(), "nothing written for {which} {k}");
        }
    }
    // The same count in an experiment is refused with the same words.
    let (code, err, _, _) = run_text(dir.path(), &SMALL.replace("demos = 6", "demos = 0"));
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("data.demos") && err.contains("at least 1"),
        "{err}"
    );
}

#[test]
fn shards_without_out_get_a_folder_each_and_an_empty_name_none() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write(
        dir.path(),
        "exp.toml",
        &SMALL.replace("[[variant]]\nname = \"plain\"\nweight = \"uniform\"\n", ""),
    );
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_clamp"))
            .args(args)
            .current_dir(dir.path())
            .output()
            .unwrap()
    };
    for k in ["1/2", "2/2"] {
        let o = run(&["run", &exp, "--shard", k]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    for d in ["small-shard-1-of-2", "small-shard-2-of-2"] {
        assert!(dir
            .path()
            .join("runs")
            .join(d)
            .join("metrics.json")
            .is_file());
    }
    let unnamed = write(
        dir.path(),
        "unnamed.toml",
        &SMALL.replace("name = \"small\"", "name = \"\""),
    );
    let o = run(&["run", &unnamed]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("field `name`") && err.contains("--out"),
        "{err}"
    );
}

#[test]
fn the_point_body_is_checked_as_any_plugin_is() {
    let with_body = |body: &str| {
        SMALL.replace(
            "weight = \"uniform\"",
            &format!("weight = \"uniform\"\nbody = {body}"),
        )
    };
    refused(
        &with_body("{ name = \"point\", radius = -0.1 }"),
        &["variant[2].body.radius", "found -0.1, expected ≥ 0"],
    );
    refused(
        &with_body("{ name = \"point\", size = 1 }"),
        &[
            "variant[2].body.size",
            "no parameter `size`",
            "radius (float)",
        ],
    );
    refused(
        &with_body("{ name = \"point\", radius = \"wide\" }"),
        &["variant[2].body.radius", "expected float"],
    );
}
