//! Experiment TOML (`clamp::experiment::Experiment::parse`, what `clamp run` reads):
//! never panics; what it accepts resolves (`resolved`, written as `config.toml`) to a
//! file that parses to the same experiment, whose resolved text is the same again.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common/mod.rs"]
mod common;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use clamp::experiment::{DataSource, Experiment};

/// A folder with files an experiment may name: `demo.csv`, `demo2.csv`, `room.toml`,
/// `manifest.toml` (relative paths are joined to it; they must exist).
fn base() -> &'static Path {
    static BASE: OnceLock<PathBuf> = OnceLock::new();
    BASE.get_or_init(|| {
        let dir =
            std::env::temp_dir().join(format!("clamp-fuzz-experiment-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let demo = "t,x,y,z\n0,0,0,0\n1,0.1,0,0\n2,0.2,0.1,0\n3,0.3,0.1,0.1\n";
        std::fs::write(dir.join("demo.csv"), demo).unwrap();
        std::fs::write(dir.join("demo2.csv"), demo).unwrap();
        std::fs::write(
            dir.join("room.toml"),
            "[[obstacle]]\nshape = \"sphere\"\nradius = 0.1\nposition = [0.5, 0, 0]\n",
        )
        .unwrap();
        std::fs::write(
            dir.join("manifest.toml"),
            "[[demo]]\nfile = \"demo.csv\"\nscene = \"room.toml\"\n",
        )
        .unwrap();
        dir
    })
}

fuzz_target!(|data: &[u8]| {
    let Some(text) = common::text(data) else {
        return;
    };
    let registry = clamp::registry().expect("registry");
    let Ok(exp) = Experiment::parse(text, "fuzz.toml", base(), registry) else {
        return;
    };
    assert!(!exp.variants.is_empty());
    for c in &exp.cases {
        for p in c.start.iter().chain(&c.goal) {
            common::finite("case position", p.iter().copied());
        }
        for (t, p) in &c.via {
            common::finite("via", std::iter::once(*t).chain(p.iter().copied()));
        }
    }
    let again =
        Experiment::parse(&exp.resolved, "fuzz.toml", base(), registry).unwrap_or_else(|e| {
            panic!(
                "the resolved experiment does not parse: {e}\n{}",
                exp.resolved
            )
        });
    assert_eq!(
        again.resolved, exp.resolved,
        "resolving is not a fixed point"
    );
    assert_eq!(again.name, exp.name);
    assert_eq!(again.cases.len(), exp.cases.len());
    for (a, b) in again.cases.iter().zip(&exp.cases) {
        assert_eq!(
            (&a.name, &a.scene, &a.start, &a.goal),
            (&b.name, &b.scene, &b.start, &b.goal)
        );
        assert_eq!(a.via, b.via);
        assert_eq!(a.events.len(), b.events.len());
    }
    assert_eq!(again.outputs, exp.outputs);
    assert_eq!(
        again.variants.iter().map(|v| &v.name).collect::<Vec<_>>(),
        exp.variants.iter().map(|v| &v.name).collect::<Vec<_>>()
    );
    for (a, b) in again.variants.iter().zip(&exp.variants) {
        assert_eq!(a.choices.coarse, b.choices.coarse);
        assert_eq!(a.choices.checks, b.choices.checks);
    }
    match (&again.data, &exp.data) {
        (DataSource::Scenario { .. }, _) => assert_eq!(again.data, exp.data),
        (DataSource::Manifest(a), DataSource::Manifest(b)) => {
            assert_eq!(a.canonicalize().ok(), b.canonicalize().ok())
        }
        (DataSource::Files { files: a, .. }, DataSource::Files { files: b, .. }) => {
            assert_eq!(a.len(), b.len())
        }
        (a, b) => panic!("the data source changed: {b:?} -> {a:?}"),
    }
});
