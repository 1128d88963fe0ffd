//! Every experiment file in `examples/` (and `examples/slurm/`) parses and checks
//! against the registry (plugins, parameters, keys), so the examples cannot rot.

#[test]
fn example_experiments_parse() {
    let registry = clamp::registry().unwrap();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let mut seen = 0;
    let entries = std::fs::read_dir(&dir)
        .unwrap()
        .chain(std::fs::read_dir(dir.join("slurm")).unwrap());
    for entry in entries {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let exp = clamp::experiment::Experiment::read(&path, registry)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert!(!exp.cases.is_empty(), "{}: no cases", path.display());
            seen += 1;
        }
    }
    assert!(seen >= 3, "examples/ holds the experiment files");
}

#[test]
fn the_builtin_experiment_is_examples_reaching() {
    let file = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/reaching.toml"),
    )
    .unwrap();
    assert_eq!(file, clamp::experiment::BUILTIN_REACHING);
}

#[test]
fn the_readme_lists_every_registered_plugin() {
    let readme =
        std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
            .unwrap();
    for p in clamp::registry().unwrap().plugins() {
        let row = format!("| {} | `{}` |", p.kind(), p.name);
        let line = readme.lines().find(|l| l.starts_with(&row));
        let Some(line) = line else {
            panic!("README.md's plugin table lacks {row}");
        };
        // Every parameter is listed in the row.
        for param in p.params {
            assert!(
                line.contains(&format!("`{}`", param.name)),
                "README.md's row of {} lacks its parameter `{}`",
                p.name,
                param.name
            );
        }
    }
}
