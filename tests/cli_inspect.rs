//! `clamp inspect` and `clamp plugins` end to end: what they print and their exit codes.
//! Every kind of file clamp writes is made by the command that writes it, inspected, and
//! the numbers inspect prints checked against the file; a broken file of each kind exits
//! with 2 naming the file and where.

mod common;
use std::path::Path;

use common::{clamp, write, write_demo};

/// `clamp inspect FILES...`, which must succeed; its stdout.
fn inspect(files: &[&str]) -> String {
    let mut args = vec!["inspect"];
    args.extend_from_slice(files);
    let out = clamp(&args);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    String::from_utf8(out.stdout).unwrap()
}

/// `clamp inspect FILE`, which must fail with bad input (2) and one message; its stderr.
fn inspect_fails(file: &str) -> String {
    let out = clamp(&["inspect", file]);
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "one clear message: {err}");
    assert!(err.contains(file), "names the file: {err}");
    err
}

/// Run clamp with `args`, which must succeed; its stdout.
fn run_ok(args: &[&str]) -> String {
    let out = clamp(args);
    assert_eq!(out.status.code(), Some(0), "{args:?}: {out:?}");
    String::from_utf8(out.stdout).unwrap()
}

/// The text after the first `label` in `text`, up to the end of its line.
fn after<'a>(text: &'a str, label: &str) -> &'a str {
    let at = text
        .find(label)
        .unwrap_or_else(|| panic!("`{label}` in {text}"));
    let rest = &text[at + label.len()..];
    rest.lines().next().unwrap_or("")
}

/// The number right after `label`.
fn number_after(text: &str, label: &str) -> f64 {
    let rest = after(text, label).trim_start();
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || "+-.e".contains(c)))
        .unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|_| panic!("a number after `{label}`: {rest}"))
}

/// The vector `[a, b, c]` right after `label`.
fn vector_after(text: &str, label: &str) -> Vec<f64> {
    let rest = after(text, label);
    let open = rest.find('[').unwrap();
    let close = rest.find(']').unwrap();
    rest[open + 1..close]
        .split(',')
        .map(|x| x.trim().parse().unwrap())
        .collect()
}

/// The largest difference between two vectors.
fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len(), "{a:?} vs {b:?}");
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// A path as a string.
fn s(p: &Path) -> String {
    p.display().to_string()
}

/// Read a JSON file.
fn json(path: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Write `value` as JSON to `dir/name`; its path.
fn write_json(dir: &Path, name: &str, value: &serde_json::Value) -> String {
    write(dir, name, &serde_json::to_string_pretty(value).unwrap())
}

/// `clamp synth reaching` with `demos` demos into `dir/syn`; that folder.
fn synth(dir: &Path, demos: usize) -> std::path::PathBuf {
    let out = dir.join("syn");
    let k = demos.to_string();
    run_ok(&["synth", "reaching", "--out", &s(&out), "--demos", &k]);
    out
}

/// The first position of a demo CSV (as clamp wrote it: plain numbers).
fn first_position(path: &Path) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap();
    let row = text.lines().find(|l| !l.starts_with(['t', '#'])).unwrap();
    row.split(',').skip(1).map(|x| x.parse().unwrap()).collect()
}

/// A small experiment on `demos` synthetic reaching demos of 20 steps: two variants,
/// two cases, no plots.
const TINY: &str = r#"name = "tiny"
[data]
scenario = "reaching"
demos = 4
[preprocess]
steps = 20
[outputs]
plots = false
[[case]]
name = "open"
scene = "room_empty"
[[case]]
name = "displaced"
scene = "room_displaced"
[[variant]]
name = "weighted"
[[variant]]
name = "unweighted"
weight = "uniform"
"#;

#[test]
fn nan_on_line_7_exits_2_naming_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let f = write(
        dir.path(),
        "demo.csv",
        "t,x,y\n0,0,0\n0.1,1,1\n0.2,2,2\n0.3,3,3\n0.4,4,4\n0.5,NaN,5\n0.6,6,6\n",
    );
    let err = inspect_fails(&f);
    assert!(err.contains(&format!("{f}:7:")), "{err}");
    assert!(err.contains("NaN"), "{err}");
}

#[test]
fn inspect_summarises_hand_written_files() {
    let dir = tempfile::tempdir().unwrap();
    let demo = write(
        dir.path(),
        "d.csv",
        "t,x,y\n0,0,0\n0.5,1,1\n1,2,2\n1.5,3,3\n",
    );
    let traj = write(
        dir.path(),
        "tr.csv",
        "t,x,dx\n0,0,1\n0.5,0.5,1\n1,1,1\n1.5,1.5,1\n",
    );
    let scene = write(
        dir.path(),
        "room.toml",
        "[[obstacle]]\nname = \"drawer\"\nshape = \"box\"\nsize = [0.1, 0.1, 0.1]\nposition = [0, 0, 0]\n",
    );
    let prior = dir.path().join("p.json");
    let p = clamp::api::GaussMarkovPrior::new(
        "t",
        vec!["x".into()],
        vec![0.0, 1.0],
        clamp::api::nalgebra::DVector::zeros(2),
        clamp::api::nalgebra::DMatrix::identity(2, 2),
        vec![clamp::api::Transition {
            phi: clamp::api::nalgebra::DMatrix::identity(2, 2),
            u: clamp::api::nalgebra::DVector::from_vec(vec![0.5, 0.0]),
            q: clamp::api::nalgebra::DMatrix::identity(2, 2),
        }],
    )
    .unwrap();
    clamp::api::io::write_prior(&prior, &p).unwrap();
    let prior = prior.display().to_string();
    let text = inspect(&[&demo, &traj, &scene, &prior]);
    assert!(
        text.contains("demonstration") && text.contains("2 position coordinates [x, y], 4 rows"),
        "{text}"
    );
    assert!(text.contains("sampled every 0.5 s (2 Hz)"), "{text}");
    assert_eq!(vector_after(&text, "start "), [0.0, 0.0]);
    assert_eq!(vector_after(&text, ", end "), [3.0, 3.0]);
    assert!(text.contains("trajectory"), "{text}");
    assert!(
        text.contains("scene: 1 obstacle,") && text.contains("drawer"),
        "{text}"
    );
    assert!(
        text.contains("prior: 1 position coordinate [x] (state dimension 2), 1 step, 2 states"),
        "{text}"
    );
    // The mean rolls out as x_1 = x_0 + u: from 0 to 0.5.
    assert_eq!(vector_after(&text, "mean start"), [0.0]);
    assert_eq!(vector_after(&text, "mean end"), [0.5]);
}

#[test]
fn synth_outputs_the_manifest_its_demos_and_scenes() {
    let dir = tempfile::tempdir().unwrap();
    let syn = synth(dir.path(), 3);
    let manifest = s(&syn.join("scenario.toml"));
    let text = inspect(&[&manifest]);
    assert!(text.contains("scenario manifest `reaching`"), "{text}");
    assert!(
        text.contains("3 demos of 3 coordinates [x, y, z]"),
        "{text}"
    );
    assert!(text.contains("room (3 obstacles, 3 demos)"), "{text}");
    assert!(text.contains("room_empty (0 obstacles, 0 demos)"), "{text}");
    let demo = syn.join("demo_01.csv");
    let text = inspect(&[&s(&demo), &s(&syn.join("room.toml"))]);
    let rows = std::fs::read_to_string(&demo).unwrap().lines().count() - 1;
    assert!(text.contains(&format!("{rows} rows")), "{text}");
    assert!(max_diff(&vector_after(&text, "start "), &first_position(&demo)) < 1e-4);
    // Every reaching demo ends at the common goal.
    assert!(max_diff(&vector_after(&text, ", end "), &[0.0, -0.69, 0.07]) < 1e-4);
    assert!(text.contains("scene: 3 obstacles"), "{text}");
}

#[test]
fn weights_of_clamp_weights_agree_with_its_own_summary() {
    let dir = tempfile::tempdir().unwrap();
    let syn = synth(dir.path(), 2);
    let (d1, d2) = (s(&syn.join("demo_01.csv")), s(&syn.join("demo_02.csv")));
    let w = s(&dir.path().join("w.csv"));
    let room = s(&syn.join("room.toml"));
    let summary = run_ok(&["weights", &d1, &d2, "--scene", &room, "-o", &w]);
    let text = inspect(&[&w]);
    assert!(
        text.contains("weights (`clamp weights`: demo,i,t,d,w): 2 demos"),
        "{text}"
    );
    for d in [&d1, &d2] {
        let theirs = number_after(&summary, &format!("{d}: 250 states, mean weight"));
        let ours = number_after(&text, &format!("{d}: 250 states, w min"));
        assert!(ours <= theirs + 1e-3, "min {ours} above mean {theirs}");
        let mean = number_after(after(&text, &format!("{d}:")), "mean");
        assert!((mean - theirs).abs() < 1e-3, "{mean} vs {theirs}");
        let c_theirs = number_after(after(&summary, &format!("{d}:")), "min clearance");
        let c_ours = number_after(after(&text, &format!("{d}:")), "min clearance");
        assert!((c_theirs - c_ours).abs() < 1e-3, "{c_ours} vs {c_theirs}");
    }
}

#[test]
fn prior_and_learner_state_of_learn_and_update() {
    let dir = tempfile::tempdir().unwrap();
    let syn = synth(dir.path(), 4);
    let demos: Vec<String> = (1..=3)
        .map(|k| s(&syn.join(format!("demo_{k:02}.csv"))))
        .collect();
    let prior = s(&dir.path().join("p.json"));
    let state = s(&dir.path().join("s.json"));
    let mut args = vec!["learn"];
    args.extend(demos.iter().map(String::as_str));
    args.extend([
        "--learner",
        "incremental:prior=paper",
        "--weight",
        "uniform",
        "-o",
        &prior,
        "--state",
        &state,
    ]);
    run_ok(&args);
    let text = inspect(&[&prior, &state]);
    assert!(
        text.contains("prior: 3 position coordinates [x, y, z] (state dimension 6), 249 steps"),
        "{text}"
    );
    assert!(
        text.contains("learner state: incremental (per-axis), 3 demos assimilated, 3 position coordinates [x, y, z] (state dimension 6)"),
        "{text}"
    );
    // With uniform weights the prior's mean start is the mean of the demos' starts, and
    // every reaching demo ends at the common goal.
    let starts: Vec<Vec<f64>> = (1..=3)
        .map(|k| first_position(&syn.join(format!("demo_{k:02}.csv"))))
        .collect();
    let mean: Vec<f64> = (0..3)
        .map(|c| starts.iter().map(|p| p[c]).sum::<f64>() / 3.0)
        .collect();
    let prior_part = &text[..text.find("learner state").unwrap()];
    assert!(
        max_diff(&vector_after(prior_part, "mean start"), &mean) < 1e-3,
        "{text}"
    );
    assert!(max_diff(&vector_after(prior_part, "mean end"), &[0.0, -0.69, 0.07]) < 1e-3);
    let state_part = &text[text.find("learner state").unwrap()..];
    assert!(
        max_diff(&vector_after(state_part, "mean start"), &mean) < 1e-3,
        "{text}"
    );
    assert!(state_part.contains("weight uniform"), "{text}");

    let d4 = s(&syn.join("demo_04.csv"));
    let p2 = s(&dir.path().join("p2.json"));
    run_ok(&["update", "--state", &state, &d4, "-o", &p2]);
    let text = inspect(&[&state]);
    assert!(text.contains("4 demos assimilated"), "{text}");
}

#[test]
fn reproduction_report_and_trajectory() {
    let dir = tempfile::tempdir().unwrap();
    let syn = synth(dir.path(), 3);
    let room = s(&syn.join("room.toml"));
    let prior = s(&dir.path().join("p.json"));
    let demos: Vec<String> = (1..=3)
        .map(|k| s(&syn.join(format!("demo_{k:02}.csv"))))
        .collect();
    let mut args = vec!["learn"];
    args.extend(demos.iter().map(String::as_str));
    args.extend(["--scene", &room, "--steps", "40", "-o", &prior]);
    run_ok(&args);
    // Start where the prior says the demos start.
    let start = vector_after(&inspect(&[&prior]), "mean start");
    let start_word = start
        .iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(",");
    let traj = s(&dir.path().join("tr.csv"));
    let report = s(&dir.path().join("rep.json"));
    let out = clamp(&[
        "reproduce",
        "--prior",
        &prior,
        "--scene",
        &s(&syn.join("room_displaced.toml")),
        "--start",
        &start_word,
        "--goal",
        "0,-0.69,0.07",
        "-o",
        &traj,
        "--report",
        &report,
    ]);
    assert!(matches!(out.status.code(), Some(0 | 1)), "{out:?}");
    let r = json(&report);
    let text = inspect(&[&report, &traj]);
    let valid = r["valid"].as_bool().unwrap();
    let verdict = if valid { "valid, " } else { "invalid, " };
    assert!(
        text.contains(&format!("reproduction report: {verdict}")),
        "{text}"
    );
    let iterations = r["solve"]["iterations"].as_u64().unwrap();
    assert!(
        text.contains(&format!("(gauss-newton, {iterations} iteration")),
        "{text}"
    );
    let min = r["clearance"]["min"].as_f64().unwrap();
    assert!(
        (number_after(&text, "certified min") - min).abs() < 1e-4,
        "{text}"
    );
    let near = r["clearance"]["certificate"]["closest"]["obstacle_label"]
        .as_str()
        .unwrap();
    assert!(text.contains(&format!("near {near}")), "{text}");
    let goal = r["events"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["kind"] == "goal")
        .unwrap();
    let goal_sigmas = goal["sigmas"].as_f64().unwrap();
    let shown = number_after(&text, "goal at state 40:");
    assert!(
        (shown - goal_sigmas).abs() <= 1e-3 * goal_sigmas.max(1.0),
        "{text}"
    );
    let speed = r["motion"]["max_speed"].as_f64().unwrap();
    assert!(
        (number_after(&text, "max speed") - speed).abs() < 1e-3,
        "{text}"
    );
    // The trajectory: the prior's 41 states, from the start to the goal.
    assert!(
        text.contains("trajectory (demonstration with velocity columns): 3 position coordinates [x, y, z], 41 rows"),
        "{text}"
    );
    let tr = &text[text.find("tr.csv").unwrap()..];
    assert!(
        max_diff(&vector_after(tr, "start "), &start) < 1e-3,
        "{text}"
    );
    assert!(
        max_diff(&vector_after(tr, ", end "), &[0.0, -0.69, 0.07]) < 0.01,
        "{text}"
    );

    // The whole arm: its report names the robot and its files; the joints are a
    // joint-space trajectory, the end effector a task-space one.
    let joints = s(&dir.path().join("arm.csv"));
    let arm_report = s(&dir.path().join("arm.json"));
    let out = clamp(&[
        "reproduce",
        "--robot",
        "jaco2",
        "--prior",
        &prior,
        "--scene",
        &s(&syn.join("room_displaced.toml")),
        "--start",
        &start_word,
        "--goal",
        "0,-0.69,0.07",
        "-o",
        &joints,
        "--report",
        &arm_report,
    ]);
    assert!(matches!(out.status.code(), Some(0 | 1)), "{out:?}");
    let r = json(&arm_report);
    let ee = r["outputs"]["end_effector"].as_str().unwrap().to_string();
    let text = inspect(&[&arm_report, &joints, &ee]);
    assert!(
        text.contains(&format!(
            "robot jaco2 (whole arm), wrote {joints} (joints) and {ee}"
        )),
        "{text}"
    );
    let beyond = r["motion"]["coordinates"]
        .as_array()
        .unwrap()
        .iter()
        .any(|c| {
            c["position_excess"].as_f64() > Some(0.0) || c["velocity_excess"].as_f64() > Some(0.0)
        });
    assert_eq!(text.contains("beyond limits"), beyond, "{text}");
    assert!(
        text.contains("joint-space trajectory (joints with velocities;")
            && text.contains("7 position coordinates [q1, q2, q3, q4, q5, q6, q7], 41 rows"),
        "{text}"
    );
    let ee_part = &text[text.rfind(&format!("{ee}: ")).unwrap()..];
    assert!(
        max_diff(&vector_after(ee_part, "start "), &start) < 0.01,
        "{text}"
    );
}

#[test]
fn run_outputs_metrics_config_weights_priors_and_shards() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write(dir.path(), "tiny.toml", TINY);
    let out = s(&dir.path().join("run"));
    run_ok(&["run", &exp, "--out", &out]);
    let metrics = format!("{out}/metrics.json");
    let m = json(&metrics);
    let text = inspect(&[&metrics]);
    assert!(
        text.contains(
            "experiment metrics (`clamp run`): `tiny`, 2 variants × 2 cases (every case)"
        ),
        "{text}"
    );
    for v in m["variants"].as_array().unwrap() {
        let cases = v["cases"].as_array().unwrap();
        let valid = cases
            .iter()
            .filter(|c| c["assessment"]["verdict"]["valid"] == true)
            .count();
        let name = v["name"].as_str().unwrap();
        let line = after(&text, &format!("variant {name}: "));
        assert!(line.starts_with("4 demos (batch)"), "{line}");
        assert!(line.contains(&format!("{valid}/2 valid")), "{line}");
        let c = &cases[1];
        let clearance = c["metrics"]["min_clearance"].as_f64().unwrap();
        let section = &text[text.find(&format!("variant {name}:")).unwrap()..];
        let shown = number_after(after(section, "displaced:"), "clearance");
        assert!((shown - clearance).abs() < 1e-4, "{shown} vs {clearance}");
    }

    let config = format!("{out}/config.toml");
    let text = inspect(&[&config, &exp]);
    assert!(
        text.contains("resolved configuration of a run (its config.toml; read from"),
        "{text}"
    );
    assert!(text.contains("`tiny`, 2 variants × 2 cases"), "{text}");
    assert!(
        text.contains("4 demos of 3 coordinates [x, y, z]"),
        "{text}"
    );
    assert!(
        text.contains("variant unweighted: learner batch") && text.contains("weight uniform"),
        "{text}"
    );
    assert!(
        text.contains("case displaced: scene room_displaced"),
        "{text}"
    );
    assert!(text.contains("tiny.toml: experiment: `tiny`"), "{text}");
    assert!(
        text.contains("case open: scene room_empty, start the prior's mean start, goal the data's goal [0, -0.69, 0.07]"),
        "{text}"
    );

    let weights = format!("{out}/weighted/weights.csv");
    let prior = format!("{out}/weighted/prior.json");
    let traj = format!("{out}/weighted/open.csv");
    let text = inspect(&[&weights, &prior, &traj]);
    assert!(
        text.contains("weights (`clamp run`: demo,i,w): 4 demos, 84 states"),
        "{text}"
    );
    assert!(text.contains("\n  1: 21 states, w min"), "{text}");
    assert!(text.contains("20 steps, 21 states"), "{text}");
    assert!(text.contains("21 rows"), "{text}");

    // The marker of the files a run wrote, where this clamp writes one.
    let marker = format!("{out}/.clamp-run.json");
    if Path::new(&marker).exists() {
        let files = json(&marker)["files"].as_array().unwrap().len();
        let text = inspect(&[&marker]);
        assert!(
            text.contains(&format!(
                "run outputs marker (`clamp run`, `clamp merge`): {files} files"
            )),
            "{text}"
        );
        assert!(!text.contains("no longer there"), "{text}");
    }

    let shard = s(&dir.path().join("shard"));
    run_ok(&["run", &exp, "--out", &shard, "--shard", "2/2"]);
    let text = inspect(&[&format!("{shard}/metrics.json")]);
    assert!(
        text.contains("2 variants × 1 case (shard 2/2 of a run)"),
        "{text}"
    );
    assert!(
        text.contains("displaced: ") && !text.contains("open: "),
        "{text}"
    );
}

#[test]
fn fk_and_ik_outputs() {
    use clamp::jaco2::JACO2_HOME;
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("t,q1,q2,q3,q4,q5,q6,q7\n");
    for i in 0..5 {
        let q: Vec<String> = JACO2_HOME
            .iter()
            .enumerate()
            .map(|(k, v)| (v + if k == 0 { 0.02 * i as f64 } else { 0.0 }).to_string())
            .collect();
        csv.push_str(&format!("{},{}\n", 0.25 * i as f64, q.join(",")));
    }
    let joints = write(dir.path(), "joints.csv", &csv);
    let ee = s(&dir.path().join("ee.csv"));
    let all = s(&dir.path().join("all.csv"));
    let back = s(&dir.path().join("back.csv"));
    run_ok(&["fk", &joints, "-o", &ee]);
    run_ok(&["fk", &joints, "-o", &all, "--frames", "all"]);
    run_ok(&["ik", &ee, "-o", &back]);
    let text = inspect(&[&joints, &ee, &all, &back]);
    assert!(
        text.contains("joints.csv: joint-space recording (joint angles;"),
        "{text}"
    );
    assert!(
        text.contains("7 position coordinates [q1, q2, q3, q4, q5, q6, q7], 5 rows"),
        "{text}"
    );
    assert!(text.contains("ee.csv: demonstration"), "{text}");
    assert!(
        text.contains("all.csv: task-space path with 7 link origins (`clamp fk --frames all`)"),
        "{text}"
    );
    assert!(text.contains("back.csv: joint-space recording"), "{text}");
    // The tip's start of the link recording is the end effector's.
    let ee_part = &text[text.find("ee.csv:").unwrap()..];
    let all_part = &text[text.find("all.csv:").unwrap()..];
    assert!(
        max_diff(
            &vector_after(ee_part, "start "),
            &vector_after(all_part, "start (tip) ")
        ) < 1e-9,
        "{text}"
    );
    let home: Vec<f64> = JACO2_HOME.to_vec();
    let back_part = &text[text.find("back.csv:").unwrap()..];
    assert!(
        max_diff(&vector_after(back_part, "start "), &home) < 1e-2,
        "{text}"
    );
}

#[test]
fn the_kind_comes_from_the_content_not_the_name() {
    let dir = tempfile::tempdir().unwrap();
    let demo = write_demo(dir.path(), "demo.data", 0.0);
    let scene = write(dir.path(), "room.cfg", common::SPHERE_ROOM);
    let weights = write(dir.path(), "w.txt", "demo,i,w\n1,0,1\n1,1,0.5\n");
    let prior_path = common::write_line_prior(dir.path(), 4, 1.0);
    let prior = s(&dir.path().join("prior.txt"));
    std::fs::rename(&prior_path, &prior).unwrap();
    let text = inspect(&[&demo, &scene, &weights, &prior]);
    assert!(text.contains("demo.data: demonstration"), "{text}");
    assert!(text.contains("room.cfg: scene: 1 obstacle"), "{text}");
    assert!(
        text.contains("w.txt: weights (`clamp run`: demo,i,w): 1 demo, 2 states"),
        "{text}"
    );
    assert!(text.contains("w min 0.5 mean 0.75 max 1"), "{text}");
    assert!(
        text.contains("prior.txt: prior: 3 position coordinates"),
        "{text}"
    );
    let marker = write(
        dir.path(),
        ".marker",
        r#"{"format": "clamp-run-outputs", "version": 1, "files": ["demo.data", "gone.csv", "w.txt"], "folders": []}"#,
    );
    let text = inspect(&[&marker]);
    assert!(
        text.contains("3 files and 0 folders written by the run"),
        "{text}"
    );
    assert!(text.contains("files: 1 .csv, 1 .data, 1 .txt"), "{text}");
    assert!(
        text.contains("1 listed file no longer there: gone.csv"),
        "{text}"
    );
    let help = run_ok(&["inspect", "--help"]);
    assert!(help.contains("from the content"), "{help}");
}

#[test]
fn broken_files_of_every_kind_exit_2_naming_the_file_and_where() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let exp = write(d, "tiny.toml", TINY);
    let out = s(&d.join("run"));
    run_ok(&["run", &exp, "--out", &out]);

    // metrics.json: a case's convergence that is not a boolean.
    let mut m = json(&format!("{out}/metrics.json"));
    m["variants"][1]["cases"][0]["report"]["converged"] = serde_json::json!("yes");
    let f = write_json(d, "metrics.json", &m);
    let err = inspect_fails(&f);
    assert!(
        err.contains("field `variants[1].cases[0].report.converged`") && err.contains("\"yes\""),
        "{err}"
    );
    m["version"] = serde_json::json!(7);
    let err = inspect_fails(&write_json(d, "metrics7.json", &m));
    assert!(err.contains("field `version`"), "{err}");

    // The resolved config: an unknown key in a variant.
    let config = std::fs::read_to_string(format!("{out}/config.toml")).unwrap();
    let f = write(
        d,
        "config.toml",
        &config.replacen("coarse = ", "coarsest = ", 1),
    );
    let err = inspect_fails(&f);
    assert!(
        err.contains("variant[1]") && err.contains("coarsest"),
        "{err}"
    );

    // An experiment naming a missing data file.
    let f = write(d, "exp.toml", "[data]\nfiles = [\"nope.csv\"]\n");
    let err = inspect_fails(&f);
    assert!(err.contains("field `data.files[0]`"), "{err}");

    // The weights of `clamp run`: a weight out of [0, 1] on line 3, and a missing sample.
    let w = write(d, "w1.csv", "demo,i,w\n1,0,1\n1,1,1.5\n");
    let err = inspect_fails(&w);
    assert!(err.contains(&format!("{w}:3: column `w`")), "{err}");
    let w = write(
        d,
        "w2.csv",
        "demo,i,t,d,w\na.csv,0,0,1,1\na.csv,2,0.1,1,1\n",
    );
    let err = inspect_fails(&w);
    assert!(err.contains(&format!("{w}:3: column `i`")), "{err}");
    let w = write(d, "w3.csv", "demo,i,t,d,w\na.csv,0,0,NaN,1\n");
    let err = inspect_fails(&w);
    assert!(err.contains(&format!("{w}:2: column `d`")), "{err}");
    let w = write(d, "w4.csv", "demo,i,x\n1,0,1\n");
    let err = inspect_fails(&w);
    assert!(
        err.contains(&format!("{w}:1:")) && err.contains("demo,i,t,d,w"),
        "{err}"
    );

    // A manifest whose demo names no file.
    let f = write(d, "scenario.toml", "[[demo]]\nscene = \"room.toml\"\n");
    let err = inspect_fails(&f);
    assert!(err.contains("field `demo[1].file`"), "{err}");

    // A learner state whose count is negative.
    let demo = write_demo(d, "a.csv", 0.0);
    let (prior, state) = (s(&d.join("p.json")), s(&d.join("s.json")));
    run_ok(&[
        "learn",
        &demo,
        "--learner",
        "incremental",
        "-o",
        &prior,
        "--state",
        &state,
    ]);
    let mut st = json(&state);
    st["count"] = serde_json::json!(-1);
    let err = inspect_fails(&write_json(d, "state.json", &st));
    assert!(err.contains("state.json"), "{err}");

    // A report without its solver's iterations, and one without its verdict.
    let syn = synth(d, 2);
    let traj = s(&d.join("tr.csv"));
    let report = s(&d.join("rep.json"));
    let room = s(&syn.join("room.toml"));
    let d1 = s(&syn.join("demo_01.csv"));
    let d2 = s(&syn.join("demo_02.csv"));
    let p2 = s(&d.join("p2.json"));
    run_ok(&["learn", &d1, &d2, "--steps", "20", "-o", &p2]);
    let o = clamp(&[
        "reproduce",
        "--prior",
        &p2,
        "--scene",
        &room,
        "--start",
        "-0.3,-0.05,0.2",
        "--goal",
        "0,-0.69,0.07",
        "-o",
        &traj,
        "--report",
        &report,
    ]);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{o:?}");
    let mut r = json(&report);
    r["solve"].as_object_mut().unwrap().remove("iterations");
    let err = inspect_fails(&write_json(d, "r1.json", &r));
    assert!(
        err.contains("field `solve.iterations`") && err.contains("missing"),
        "{err}"
    );
    let mut r = json(&report);
    r["valid"] = serde_json::json!(1);
    let err = inspect_fails(&write_json(d, "r2.json", &r));
    assert!(err.contains("field `valid`"), "{err}");

    // A run's marker listing a number for a file.
    let f = write(
        d,
        "marker.json",
        r#"{"format": "clamp-run-outputs", "version": 1, "files": [1], "folders": []}"#,
    );
    let err = inspect_fails(&f);
    assert!(err.contains("field `files[0]`"), "{err}");

    // JSON and TOML of no clamp kind.
    let f = write(d, "x.json", "{\"format\": \"something-else\"}");
    let err = inspect_fails(&f);
    assert!(
        err.contains("unknown format") && err.contains("clamp-reproduce-report"),
        "{err}"
    );
    let f = write(d, "learn.toml", "demos = [\"a.csv\"]\n");
    let err = inspect_fails(&f);
    assert!(
        err.contains("field `demos`") && err.contains("[[obstacle]]"),
        "{err}"
    );
    let err = inspect_fails("/no/such/file.csv");
    assert!(err.contains("/no/such/file.csv"), "{err}");
}

#[test]
fn plugins_json_is_valid_json_and_matches_the_text_listing() {
    let out = clamp(&["plugins", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    let list = v.as_array().expect("a list of plugins");
    let text = String::from_utf8(clamp(&["plugins"]).stdout).unwrap();
    for p in list {
        for key in ["kind", "name", "summary", "params"] {
            assert!(p.get(key).is_some(), "{key} missing in {p}");
        }
        assert!(text.contains(p["name"].as_str().unwrap()));
    }
}

/// A prior whose rollout blows up (written by an older clamp, or by hand) is summarised
/// as unstable, not with the `σ ≤ 0` its overflowed (NaN) covariance used to print.
#[test]
fn an_unstable_prior_is_said_to_be_unstable() {
    let dir = tempfile::tempdir().unwrap();
    let path = write(dir.path(), "p.json", &common::unstable_prior_json(1e100));
    let text = inspect(&[&path]);
    assert!(text.contains("mean start [1]"), "{text}");
    assert!(
        text.contains("unstable") && text.contains("state 2"),
        "{text}"
    );
    assert!(!text.contains("σ ≤"), "{text}");
}
