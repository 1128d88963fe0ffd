//! `clamp run` and `clamp merge` end to end: outputs, shards, and bad experiment files
//! refused with exit code 2 before any work starts.

use std::path::Path;
mod common;
use common::{clamp, write};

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
steps = 30
[[case]]
name = "empty"
scene = "room_empty"
start = [-0.4, -0.08, 0.2]
[[case]]
name = "same"
scene = "room"
[[case]]
name = "displaced"
scene = "room_displaced"
start = [0.1, -0.05, 0.15]
[[variant]]
name = "weighted"
[[variant]]
name = "plain"
weight = "uniform"
"#;

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn run_writes_every_output() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write(dir.path(), "small.toml", SMALL);
    let out = dir.path().join("out");
    let o = clamp(&["run", &exp, "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    // Each variant's plugins with every parameter resolved, as words the flags take.
    assert!(
        err.contains("clamp run: plain: learner batch:lambda=1e-6,")
            && err.contains("weight uniform; solver gauss-newton:max_iterations=300,"),
        "{err}"
    );
    for f in [
        "metrics.json",
        "summary.md",
        "config.toml",
        "weighted/prior.json",
        "plain/prior.json",
        "weighted/weights.csv",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    for case in ["empty", "same", "displaced"] {
        let t = clamp::api::io::read_trajectory(&out.join("weighted").join(format!("{case}.csv")))
            .unwrap();
        assert_eq!(t.len(), 31);
    }
    clamp::api::io::read_prior(&out.join("weighted/prior.json")).unwrap();
    let m = json(&out.join("metrics.json"));
    assert_eq!(m["variants"].as_array().unwrap().len(), 2);
    assert_eq!(m["variants"][0]["cases"].as_array().unwrap().len(), 3);
    // A point in task space: one solve, no initial guess or endpoint configurations.
    let c = &m["variants"][0]["cases"][0];
    assert_eq!(c["attempts"], 1);
    assert!(
        c.get("initial").is_none() && c.get("endpoints").is_none(),
        "{c}"
    );
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(
        summary.contains("| weighted | displaced |") && summary.contains("| plain | empty |"),
        "{summary}"
    );
    let stdout = String::from_utf8(o.stdout).unwrap();
    assert!(stdout.contains("## Reproductions"), "{stdout}");
}

#[test]
fn shards_merge_into_the_full_summary() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write(dir.path(), "small.toml", SMALL);
    let full = dir.path().join("full");
    assert_eq!(
        clamp(&["run", &exp, "--out", full.to_str().unwrap()])
            .status
            .code(),
        Some(0)
    );
    let mut shards = Vec::new();
    for k in 1..=2 {
        let d = dir.path().join(format!("shard{k}"));
        let o = clamp(&[
            "run",
            &exp,
            "--out",
            d.to_str().unwrap(),
            "--shard",
            &format!("{k}/2"),
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        shards.push(d.display().to_string());
    }
    let n1 = json(&Path::new(&shards[0]).join("metrics.json"))["variants"][0]["cases"]
        .as_array()
        .unwrap()
        .len();
    assert_eq!(n1, 2, "shard 1/2 runs cases 1 and 3");
    let merged = dir.path().join("merged");
    let mut args = vec!["merge"];
    args.extend(shards.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    assert_eq!(clamp(&args).status.code(), Some(0));
    let a = std::fs::read_to_string(full.join("summary.md")).unwrap();
    let b = std::fs::read_to_string(merged.join("summary.md")).unwrap();
    // Solve times differ between runs; everything else must agree.
    let strip = |s: &str| -> Vec<String> {
        s.lines()
            .map(|l| {
                let mut cells: Vec<&str> = l.split('|').collect();
                // Rows of the reproductions table: 12 columns; the 6th is the solve time.
                if cells.len() == 14 {
                    cells[6] = "";
                }
                cells.join("|")
            })
            .collect()
    };
    assert_eq!(strip(&a), strip(&b));
    let o = clamp(&["run", &exp, "--shard", "3/2"]);
    assert_eq!(o.status.code(), Some(2));
}

fn refused(text: &str, expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let exp = write(dir.path(), "bad.toml", text);
    let out = dir.path().join("out");
    let o = clamp(&["run", &exp, "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(&exp), "names the file: {err}");
    for e in expect {
        assert!(err.contains(e), "expected `{e}` in: {err}");
    }
    assert!(!out.exists(), "nothing is written for a bad experiment");
}

#[test]
fn bad_experiments_exit_2_before_any_work() {
    refused(
        &SMALL.replace("name = \"small\"", "name = \"small\"\nseeds = 3"),
        &["`seeds`", "accepted: name, data"],
    );
    refused(
        &SMALL.replace("weight = \"obstacle-hinge\"", "weight = \"obstacle-hing\""),
        &["no weight named `obstacle-hing`", "obstacle-hinge"],
    );
    refused(
        &SMALL.replace(
            "weight = \"obstacle-hinge\"",
            "weight = \"obstacle-hinge:epsilom=0.3\"",
        ),
        &["epsilom", "accepted: epsilon"],
    );
    refused(
        &SMALL.replace(
            "weight = \"uniform\"",
            "weight = \"uniform\"\nsolvers = \"x\"",
        ),
        &["variant[2].solvers", "accepted: name, preprocess"],
    );
    refused(
        &SMALL.replace(
            "solver = \"gauss-newton\"",
            "solver = \"gauss-newton\"\ncoarse = 0",
        ),
        &["coarse", "expected `off`, `auto` or a stride"],
    );
    refused(
        &SMALL.replace("weight = \"uniform\"", "weight = \"uniform\"\ncoarse = 2.5"),
        &["variant[2].coarse", "found a float, expected \"auto\""],
    );
    refused(
        &SMALL.replace("steps = 30", "steps = 30\nalign = \"dtv\""),
        &["preprocess"],
    );
    refused(
        &SMALL.replace("scene = \"room_empty\"", "scene = \"no-such-room.toml\""),
        &["case[1].scene", "no-such-room.toml"],
    );
    refused(
        &SMALL.replace(
            "scenario = \"reaching\"\nseed = 4\ndemos = 6",
            "files = [\"missing.csv\"]",
        ),
        &["data.files[0]", "missing.csv"],
    );
    refused(
        &SMALL.replace(
            "solver = \"gauss-newton\"",
            "solver = { name = \"gauss-newton\", max_iterations = \"many\" }",
        ),
        &["solver.max_iterations", "integer"],
    );
    refused("name = [1, 2", &["syntax"]);
}

#[test]
fn a_scene_that_does_not_parse_is_named() {
    let dir = tempfile::tempdir().unwrap();
    write(
        dir.path(),
        "room.toml",
        "[[obstacle]]\nshape = \"cone\"\nposition = [0, 0, 0]\n",
    );
    let text = SMALL.replace("scene = \"room_empty\"", "scene = \"room.toml\"");
    let exp = write(dir.path(), "exp.toml", &text);
    let out = dir.path().join("out");
    let o = clamp(&["run", &exp, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("room.toml") && err.contains("unknown shape"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn the_resolved_config_reruns_to_the_same_priors() {
    let dir = tempfile::tempdir().unwrap();
    // The second variant turns the coarse stage off; the resolved file says so.
    let text = SMALL.replace(
        "weight = \"uniform\"",
        "weight = \"uniform\"\ncoarse = \"off\"",
    );
    let exp = write(dir.path(), "small.toml", &text);
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    assert_eq!(
        clamp(&["run", &exp, "--out", a.to_str().unwrap()])
            .status
            .code(),
        Some(0)
    );
    let resolved = std::fs::read_to_string(a.join("config.toml")).unwrap();
    assert!(
        resolved.contains("variance_floor") && resolved.contains("epsilon = 0.3"),
        "{resolved}"
    );
    assert!(
        resolved.contains("coarse = \"auto\"") && resolved.contains("coarse = \"off\""),
        "{resolved}"
    );
    let o = clamp(&[
        "run",
        a.join("config.toml").to_str().unwrap(),
        "--out",
        b.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let (ma, mb) = (json(&a.join("metrics.json")), json(&b.join("metrics.json")));
    for k in 0..2 {
        assert_eq!(ma["variants"][k]["priors"], mb["variants"][k]["priors"]);
        assert_eq!(
            ma["variants"][k]["cases"][0]["metrics"],
            mb["variants"][k]["cases"][0]["metrics"]
        );
    }
}

#[test]
fn a_jaco2_experiment_reproduces_with_the_whole_arm() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/jaco2_reaching.toml"
    ))
    .unwrap()
    .replace("steps = 30", "steps = 12")
    .replace("demos = 16", "demos = 8");
    let dir = tempfile::tempdir().unwrap();
    let exp = write(dir.path(), "arm.toml", &text);
    let out = dir.path().join("out");
    let o = clamp(&["run", &exp, "--out", out.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let q = clamp::api::io::read_trajectory(&out.join("weighted/displaced-open.csv")).unwrap();
    assert_eq!(q.names(), ["q1", "q2", "q3", "q4", "q5", "q6", "q7"]);
    let ee = clamp::api::io::read_trajectory(&out.join("weighted/displaced-open_ee.csv")).unwrap();
    assert_eq!(ee.names(), ["x", "y", "z"]);
    assert_eq!(ee.len(), 13);
    // The end effector starts where the case says and ends at the scenario's goal.
    let (a, b) = (ee.position(0), ee.position(12));
    assert!(
        (a[0] + 0.4).abs() < 0.01 && (a[1] + 0.08).abs() < 0.01 && (a[2] - 0.2).abs() < 0.01,
        "{a:?}"
    );
    assert!(
        b[0].abs() < 0.01 && (b[1] + 0.69).abs() < 0.01 && (b[2] - 0.07).abs() < 0.01,
        "{b:?}"
    );
    let m = json(&out.join("metrics.json"));
    for v in m["variants"].as_array().unwrap() {
        let c = &v["cases"][0];
        assert_eq!(c["metrics"]["collision"], false, "{}: {c}", v["name"]);
        assert!(c["metrics"]["min_clearance"].as_f64().unwrap() > 0.0);
    }
    assert!(out.join("plots/arm_weighted_displaced-open.png").is_file());
}

#[test]
fn verdict_and_refine_keys_reach_every_case_and_the_resolved_config() {
    let dir = tempfile::tempdir().unwrap();
    // A variant that calls every event missed: every case of it is invalid, the summary
    // says why; its refinement is off.
    let text = SMALL.to_string()
        + "[[variant]]\nname = \"strict\"\nverdict = { max_event_sigmas = 1e-12 }\n\
           refine = { passes = 0 }\n";
    let exp = write(dir.path(), "strict.toml", &text);
    let out = dir.path().join("out");
    let o = clamp(&["run", &exp, "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(
        err.contains("not valid: ") && err.contains("strict/empty"),
        "{err}"
    );
    let m = json(&out.join("metrics.json"));
    let strict = &m["variants"][2];
    assert_eq!(strict["name"], "strict");
    for c in strict["cases"].as_array().unwrap() {
        assert_eq!(c["assessment"]["verdict"]["valid"], false, "{c}");
        assert_eq!(c["assessment"]["thresholds"]["max_event_sigmas"], 1e-12);
        assert_eq!(c["refine"]["passes"], 0);
    }
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(
        summary.contains("- strict / empty: start at state 0 missed by"),
        "{summary}"
    );
    let resolved = std::fs::read_to_string(out.join("config.toml")).unwrap();
    assert!(
        resolved.contains("max_event_sigmas = 0.000000000001"),
        "{resolved}"
    );
    // Unknown or impossible keys are refused before any work, naming the field.
    for (bad, field) in [
        ("verdict = { max_sigma = 2 }", "verdict"),
        ("verdict = { velocity_scale = 0 }", "velocity_scale"),
        ("refine = { below = 2 }", "below"),
    ] {
        let exp = write(dir.path(), "bad.toml", &format!("{bad}\n{SMALL}"));
        let o = clamp(&[
            "run",
            &exp,
            "--out",
            dir.path().join("bad").to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{bad}: {err}");
        assert!(err.contains(field), "{bad}: {err}");
    }
}
