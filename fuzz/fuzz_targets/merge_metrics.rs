//! The shards' `metrics.json` that `clamp merge` reads and joins
//! (`clamp::experiment::merge`). A tiny experiment is run once per process as two shards
//! (`clamp::experiment::run`, 1/2 and 2/2, three cases, two variants, no plots); the
//! input replaces their `metrics.json`: one or two files separated by a 0xFF byte (never
//! in UTF-8 text); with one, only the first shard folder is given. Never panics; a
//! merged result is finite and merges again (alone, as an unsharded run) to itself.
//!
//! `CLAMP_FUZZ_SEED_OUT=FILE` writes the two shards' own `metrics.json`, joined by 0xFF,
//! to FILE (the seed of the corpus).
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common/mod.rs"]
mod common;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use clamp::experiment::{merge, run, Experiment, Shard};

const EXPERIMENT: &str = r#"name = "tiny"
solver = "gauss-newton:max_iterations=20"

[data]
files = ["a.csv", "b.csv"]
scene = "room.toml"

[[case]]
name = "one"
start = [0.0, 0.0, 0.0]

[[case]]
name = "two"
start = [0.05, 0.0, 0.0]
goal = [0.4, 0.0, 0.2]

[[case]]
name = "three"
scene = "room"
start = [0.02, 0.01, 0.0]

[[variant]]
name = "weighted"

[[variant]]
name = "flat"
weight = "uniform"

[outputs]
plots = false
"#;

struct Fixture {
    dir: PathBuf,
    shards: [PathBuf; 2],
}

/// The scratch folder (in memory where there is a tmpfs) with the two shard folders.
fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let shm = Path::new("/dev/shm");
        let root = if shm.is_dir() { shm.to_path_buf() } else { std::env::temp_dir() };
        let dir = root.join(format!("clamp-fuzz-merge-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let w = |name: &str, text: &str| std::fs::write(dir.join(name), text).unwrap();
        w("a.csv", "t,x,y,z\n0,0,0,0\n0.5,0.1,0.02,0.2\n1,0.2,0.05,0.21\n1.5,0.3,0.05,0.2\n2,0.4,0.02,0.2\n");
        w("b.csv", "t,x,y,z\n0,0.01,0,0\n0.5,0.12,0.05,0.2\n1,0.22,0.08,0.21\n1.5,0.31,0.06,0.2\n2,0.41,0.03,0.2\n");
        w("room.toml", "[[obstacle]]\nshape = \"box\"\nsize = [0.1, 0.1, 0.3]\nposition = [0.2, 0.2, 0.1]\n");
        w("tiny.toml", EXPERIMENT);
        let registry = clamp::registry().unwrap();
        let origin = dir.join("tiny.toml").display().to_string();
        let exp = Experiment::parse(EXPERIMENT, &origin, &dir, registry).unwrap();
        let shards = [dir.join("s1"), dir.join("s2")];
        for (k, s) in shards.iter().enumerate() {
            run(&exp, s, Some(Shard { index: k + 1, count: 2 }), registry)
                .unwrap_or_else(|e| panic!("the fixture's shard {} does not run: {e}", k + 1));
        }
        if let Some(out) = std::env::var_os("CLAMP_FUZZ_SEED_OUT") {
            let mut seed = std::fs::read(shards[0].join("metrics.json")).unwrap();
            seed.push(0xFF);
            seed.extend(std::fs::read(shards[1].join("metrics.json")).unwrap());
            std::fs::write(out, seed).unwrap();
        }
        Fixture { dir, shards }
    })
}

fuzz_target!(|data: &[u8]| {
    let f = fixture();
    let pieces: Vec<&[u8]> = data.split(|b| *b == 0xFF).take(2).collect();
    let dirs: Vec<PathBuf> = f.shards[..pieces.len()].to_vec();
    for (d, bytes) in dirs.iter().zip(&pieces) {
        std::fs::write(d.join("metrics.json"), bytes).unwrap();
    }
    let registry = clamp::registry().expect("registry");
    let out = f.dir.join("out");
    let Ok(merged) = merge(&dirs, &out, registry) else {
        return;
    };
    common::finite_json(&merged, "merged");
    assert!(merged["shard"].is_null(), "a merged run is unsharded");
    let again = merge(std::slice::from_ref(&out), &f.dir.join("again"), registry)
        .unwrap_or_else(|e| panic!("a merged folder does not merge again: {e}\n{merged:#}"));
    assert_eq!(again, merged, "merging a merged run changes it");
});
