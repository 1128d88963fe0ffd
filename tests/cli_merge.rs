//! `clamp merge`: shards of one run joined into the folder the unsharded run writes, and
//! shards that cannot be joined refused (different configurations, a shard twice, a
//! shard missing, unknown keys).

use std::path::{Path, PathBuf};
mod common;
use common::{clamp, json, timeless, write};

/// Three cases, so that three shards hold one each; an incremental variant, so that the
/// priors after each update are merged too.
const EXP: &str = r#"
name = "sharded"
learner = "batch"
weight = "obstacle-hinge"
solver = "gauss-newton"
[data]
scenario = "reaching"
seed = 3
demos = 4
[preprocess]
steps = 16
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
via = [{ t = 1.0, position = [0.05, -0.3, 0.12] }]
[[variant]]
name = "weighted"
[[variant]]
name = "incremental"
learner = "incremental"
weight = "uniform"
"#;

fn run(exp: &str, out: &Path, shard: Option<&str>) {
    let mut args = vec!["run", exp, "--out", out.to_str().unwrap()];
    if let Some(s) = shard {
        args.extend(["--shard", s]);
    }
    let o = clamp(&args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

fn merge(dirs: &[&Path], out: &Path) -> (Option<i32>, String) {
    let mut args = vec!["merge".to_string()];
    args.extend(dirs.iter().map(|d| d.display().to_string()));
    args.extend(["--out".into(), out.display().to_string()]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = clamp(&args);
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// Every file below `dir`, relative, sorted.
fn tree(dir: &Path) -> Vec<PathBuf> {
    fn walk(root: &Path, d: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.push(p.strip_prefix(root).unwrap().to_path_buf());
            }
        }
    }
    let mut v = Vec::new();
    walk(dir, dir, &mut v);
    v.sort();
    v
}

/// The full run, its three shards, and the experiment's path.
fn shards(dir: &Path) -> (PathBuf, Vec<PathBuf>, String) {
    let exp = write(dir, "exp.toml", EXP);
    let full = dir.join("full");
    run(&exp, &full, None);
    let shards: Vec<PathBuf> = (1..=3)
        .map(|k| {
            let d = dir.join(format!("shard{k}"));
            run(&exp, &d, Some(&format!("{k}/3")));
            d
        })
        .collect();
    (full, shards, exp)
}

#[test]
fn a_sharded_run_merged_equals_the_unsharded_run() {
    let dir = tempfile::tempdir().unwrap();
    let (full, shards, _) = shards(dir.path());
    let merged = dir.path().join("merged");
    // Given in any order.
    let (code, err) = merge(&[&shards[2], &shards[0], &shards[1]], &merged);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(
        timeless(&json(&full.join("metrics.json"))),
        timeless(&json(&merged.join("metrics.json")))
    );
    // The same files: config, metrics, summary, priors (after each update too), weights,
    // trajectories and every plot; the data files byte for byte. (The records of
    // finished pairs are a run's own, for --resume.)
    let outputs = |d: &Path| -> Vec<PathBuf> {
        tree(d)
            .into_iter()
            .filter(|p| !p.starts_with(".clamp-work"))
            .collect()
    };
    assert_eq!(outputs(&full), tree(&merged));
    assert!(tree(&merged).contains(&PathBuf::from("incremental/prior_after_04.json")));
    assert!(tree(&merged).contains(&PathBuf::from("plots/reproduction_displaced.png")));
    for f in [
        "config.toml",
        "weighted/prior.json",
        "weighted/weights.csv",
        "incremental/prior_after_02.json",
        "weighted/same.csv",
        "incremental/displaced.csv",
    ] {
        assert_eq!(
            std::fs::read(full.join(f)).unwrap(),
            std::fs::read(merged.join(f)).unwrap(),
            "{f}"
        );
    }
    // Merging again into the same folder replaces it.
    let (code, err) = merge(&[&shards[0], &shards[1], &shards[2]], &merged);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(outputs(&full), tree(&merged));
    // A run writes metrics.json and summary.md a pair at a time from its records; the
    // text is that of a merge, which writes them whole (the unsharded run merged alone).
    let alone = dir.path().join("alone");
    let (code, err) = merge(&[&full], &alone);
    assert_eq!(code, Some(0), "{err}");
    for f in ["metrics.json", "summary.md"] {
        assert_eq!(
            std::fs::read_to_string(full.join(f)).unwrap(),
            std::fs::read_to_string(alone.join(f)).unwrap(),
            "{f}"
        );
    }
}

#[test]
fn shards_that_cannot_be_joined_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (_, shards, _) = shards(dir.path());
    let out = dir.path().join("merged");
    let refused = |dirs: &[&Path], expect: &[&str]| {
        let (code, err) = merge(dirs, &out);
        assert_eq!(code, Some(2), "{err}");
        for e in expect {
            assert!(err.contains(e), "expected `{e}` in: {err}");
        }
        assert!(!out.exists(), "nothing written: {err}");
    };
    // A shard missing, named by number.
    refused(&[&shards[0], &shards[2]], &["shard 2 of 3 missing"]);
    refused(&[&shards[1]], &["shards 1, 3 of 3 missing"]);
    // The same shard twice.
    let copy = dir.path().join("copy");
    std::fs::create_dir(&copy).unwrap();
    for f in ["metrics.json", "config.toml"] {
        std::fs::copy(shards[0].join(f), copy.join(f)).unwrap();
    }
    refused(
        &[&shards[0], &shards[1], &shards[2], &copy],
        &["shard 1/3 is given twice", "copy"],
    );
    // A shard of another configuration: named with its file and the first field that
    // differs.
    let other = dir.path().join("other");
    let exp = write(
        dir.path(),
        "other.toml",
        &EXP.replace(
            "solver = \"gauss-newton\"",
            "solver = { name = \"gauss-newton\", max_iterations = 7 }",
        ),
    );
    run(&exp, &other, Some("2/3"));
    refused(
        &[&shards[0], &other, &shards[2]],
        &["other/config.toml", "max_iterations", "found 7"],
    );
    // A shard of another split.
    let two = dir.path().join("two");
    run(&write(dir.path(), "exp2.toml", EXP), &two, Some("2/2"));
    refused(&[&shards[0], &two], &["2/2", "one split"]);
    // Unknown keys in a shard's metrics, named with the file.
    let tampered = dir.path().join("tampered");
    std::fs::create_dir(&tampered).unwrap();
    std::fs::copy(shards[1].join("config.toml"), tampered.join("config.toml")).unwrap();
    let mut m = json(&shards[1].join("metrics.json"));
    m["comment"] = serde_json::json!("added");
    std::fs::write(tampered.join("metrics.json"), m.to_string()).unwrap();
    refused(
        &[&shards[0], &tampered, &shards[2]],
        &["tampered/metrics.json", "`comment`", "unknown field"],
    );
    // The output may not be one of the shards.
    let (code, err) = merge(&[&shards[0], &shards[1], &shards[2]], &shards[0]);
    assert_eq!(code, Some(2), "{err}");
    assert!(shards[0].join("metrics.json").is_file());
}
