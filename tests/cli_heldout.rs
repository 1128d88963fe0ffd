//! `clamp heldout`: the leave-one-out table and its CSV, and refused arguments.

use std::process::Command;

fn clamp() -> Command {
    Command::new(env!("CARGO_BIN_EXE_clamp"))
}

#[test]
fn heldout_prints_every_method_and_writes_every_score() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("rows.csv");
    let out = clamp()
        .args(["heldout", "--demos", "4", "--skill", "stroke", "--method"])
        .arg("cv=batch:prior=constant-velocity@uniform")
        .arg("--out")
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8(out.stdout).unwrap();
    for row in ["| cv |", "| straight line |", "| mean demo, blended |"] {
        assert!(table.contains(row), "{table}");
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "skill,method,held_out,rmse,dtw");
    assert_eq!(lines.len(), 1 + 4 * 3, "{text}");
    for line in &lines[1..] {
        let cells: Vec<&str> = line.rsplitn(3, ',').collect();
        for v in &cells[..2] {
            let v: f64 = v.parse().unwrap();
            assert!((0.0..1.0).contains(&v), "{line}");
        }
    }
}

#[test]
fn heldout_refuses_what_it_cannot_run() {
    for args in [
        vec!["heldout", "--demos", "2"],
        vec!["heldout", "--skill", "juggle"],
        vec!["heldout", "--method", "no-label"],
        vec!["heldout", "--method", "x=batch:prior=sideways@uniform"],
    ] {
        let out = clamp().args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("expected"), "{args:?}: {err}");
    }
}
