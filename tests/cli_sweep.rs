//! `[sweep]` and `[[case_grid]]` in an experiment file: the variants of the Cartesian
//! product named by their values, the generated cases, `clamp run --list` with the shard
//! of each case, a sharded sweep merged into the unsharded run, and bad sweeps refused
//! with exit code 2 naming the field.

mod common;
use common::{clamp, json, timeless, write};

/// Two solvers × two hinge widths over a grid of 3 starts and one fixed case.
const SWEEP: &str = r#"
name = "sweep"
learner = "batch"
weight = { name = "obstacle-hinge", epsilon = 0.3, sigma = 0.01 }
[data]
scenario = "reaching"
seed = 3
demos = 4
[preprocess]
steps = 16
[outputs]
plots = false
[sweep]
weight.sigma = [0.01, 0.05]
solver = ["gauss-newton", { name = "clarabel-sqp", max_iterations = 20 }]
[[case]]
name = "same"
scene = "room"
[[case_grid]]
name = "start"
scene = "room_displaced"
start = { min = [-0.4, -0.1, 0.15], max = [0.1, -0.1, 0.15], steps = [3, 1, 1] }
"#;

fn ok(args: &[&str]) -> String {
    let o = clamp(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
    String::from_utf8(o.stdout).unwrap()
}

#[test]
fn list_prints_the_expanded_variants_and_cases_with_their_shards() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write(dir.path(), "sweep.toml", SWEEP);
    let out = ok(&["run", &exp, "--list", "--shard", "1/3"]);
    assert!(
        out.contains("sweep: 4 variants × 4 cases = 16 pairs"),
        "{out}"
    );
    for v in [
        "solver=gauss-newton,weight.sigma=0.01",
        "solver=gauss-newton,weight.sigma=0.05",
        "solver=clarabel-sqp:max_iterations=20,weight.sigma=0.01",
        "solver=clarabel-sqp:max_iterations=20,weight.sigma=0.05",
    ] {
        assert!(out.contains(v), "{v}: {out}");
    }
    assert!(out.contains("shard 1/3  same"), "{out}");
    assert!(out.contains("shard 2/3  start-1"), "{out}");
    assert!(
        out.contains("shard 1/3  start-3  scene room_displaced, start [0.1, -0.1, 0.15]"),
        "{out}"
    );
    assert!(out.contains("pairs per shard (1..3): 8, 4, 4"), "{out}");
    // Nothing is run or written.
    assert!(!dir.path().join("runs").exists());
}

#[test]
fn a_sharded_sweep_merges_into_the_unsharded_run() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write(dir.path(), "sweep.toml", SWEEP);
    let full = dir.path().join("full");
    ok(&["run", &exp, "--out", full.to_str().unwrap()]);
    let m = json(&full.join("metrics.json"));
    let names: Vec<&str> = m["variants"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v["name"].as_str().unwrap())
        .collect();
    assert_eq!(names.len(), 4);
    assert_eq!(names[0], "solver=gauss-newton,weight.sigma=0.01");
    // Each variant's choices, spelled out in the resolved configuration.
    let config = std::fs::read_to_string(full.join("config.toml")).unwrap();
    assert!(config.contains("max_iterations = 20") && config.contains("sigma = 0.05"));
    assert!(full
        .join("solver_gauss-newton_weight_sigma_0_05/start-2.csv")
        .is_file());
    let mut shards = Vec::new();
    for k in 1..=2 {
        let d = dir.path().join(format!("shard{k}"));
        ok(&[
            "run",
            &exp,
            "--out",
            d.to_str().unwrap(),
            "--shard",
            &format!("{k}/2"),
        ]);
        shards.push(d.display().to_string());
    }
    let merged = dir.path().join("merged");
    let mut args = vec!["merge"];
    args.extend(shards.iter().map(String::as_str));
    args.extend(["--out", merged.to_str().unwrap()]);
    ok(&args);
    assert_eq!(timeless(&m), timeless(&json(&merged.join("metrics.json"))));
    assert!(merged.join("summary.md").is_file());
    // A merge of a sweep with one shard missing names it.
    let o = clamp(&[
        "merge",
        &shards[1],
        "--out",
        dir.path().join("m2").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("shard 1 of 2 missing"));
}

#[test]
fn explicit_variants_cross_the_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let text = SWEEP.replace(
        "[[case]]",
        "[[variant]]\nname = \"full\"\n[[variant]]\nname = \"axes\"\nlearner = { structure = \"per-axis\" }\n[[case]]",
    );
    let exp = write(dir.path(), "sweep.toml", &text);
    let out = ok(&["run", &exp, "--list"]);
    assert!(out.contains("8 variants × 4 cases = 32 pairs"), "{out}");
    assert!(
        out.contains("axes,solver=gauss-newton,weight.sigma=0.05"),
        "{out}"
    );
    assert!(out.contains("shard 1/1  start-2"), "{out}");
}

#[test]
fn bad_sweeps_and_grids_are_refused_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    for (from, to, expect) in [
        (
            "weight.sigma = [0.01, 0.05]",
            "weight.sigmaa = [0.01]",
            &["sweep.weight", "sigmaa"][..],
        ),
        (
            "weight.sigma = [0.01, 0.05]",
            "wieght.sigma = [0.01]",
            &["sweep.wieght.sigma", "unknown path"],
        ),
        (
            "weight.sigma = [0.01, 0.05]",
            "weight.sigma = []",
            &["sweep.weight.sigma", "non-empty list"],
        ),
        (
            "weight.sigma = [0.01, 0.05]",
            "weight.sigma = [\"wide\"]",
            &["sweep.weight", "sigma"],
        ),
        (
            "solver = [\"gauss-newton\",",
            "solver = [\"gauss-newtn\",",
            &["gauss-newtn"],
        ),
        (
            "steps = [3, 1, 1]",
            "steps = [3, 1]",
            &["case_grid[1].start.steps", "one per coordinate"],
        ),
        (
            "steps = [3, 1, 1]",
            "samples = 0",
            &["case_grid[1].start.samples"],
        ),
        (
            "max = [0.1, -0.1, 0.15]",
            "max = [0.1, -0.1]",
            &["case_grid[1].start.max"],
        ),
        (
            "name = \"start\"",
            "name = \"same\"\nstart = [0, 0, 0]",
            &[],
        ),
    ] {
        assert!(SWEEP.contains(from), "{from}");
        let text = SWEEP.replacen(from, to, 1);
        let exp = write(dir.path(), "bad.toml", &text);
        let o = clamp(&["run", &exp, "--list"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{to}: {err}");
        assert!(err.contains("bad.toml"), "{to}: {err}");
        for e in expect {
            assert!(err.contains(e), "{to}: expected `{e}` in {err}");
        }
    }
}

#[test]
fn a_generated_start_inside_an_obstacle_names_its_grid() {
    let dir = tempfile::tempdir().unwrap();
    // Three samples in a box of one point, inside box1 of the reaching room.
    let text = format!(
        "{SWEEP}[[case_grid]]\nname = \"inside\"\nscene = \"room\"\nstart = {{ min = [0.28, -0.46, 0.075], max = [0.28, -0.46, 0.075], samples = 3 }}\n"
    );
    let exp = write(dir.path(), "inside.toml", &text);
    let out = dir.path().join("o");
    let o = clamp(&["run", &exp, "--out", out.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("case_grid[2][1].start") && err.contains("inside an obstacle"),
        "{err}"
    );
    assert!(!out.exists(), "nothing written: {err}");
}
