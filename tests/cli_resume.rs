//! `clamp run --resume`: every finished (variant, case) pair is recorded the moment it
//! is solved, a run killed half way continues where it stopped and ends with the
//! metrics of an uninterrupted run, a finished run resumed solves nothing, and a folder
//! of another configuration or with a damaged record is refused with exit code 2.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};
mod common;
use common::{clamp, json, timeless, write};

/// 2 variants × 8 cases (a grid of starts), enough work to be stopped half way.
const EXP: &str = r#"
name = "resumable"
learner = "batch"
[data]
scenario = "reaching"
seed = 5
demos = 4
[preprocess]
steps = 30
[sweep]
solver = ["gauss-newton", "clarabel-sqp"]
[[case_grid]]
name = "start"
scene = "room_displaced"
start = { min = [-0.4, -0.1, 0.15], max = [0.1, -0.05, 0.2], steps = [4, 1, 2] }
"#;

fn run(exp: &str, out: &Path, extra: &[&str]) -> (Option<i32>, String) {
    let mut args = vec!["run", exp, "--out", out.to_str().unwrap()];
    args.extend(extra);
    let o = clamp(&args);
    (
        o.status.code(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// The records below `out`.
fn records(out: &Path) -> Vec<PathBuf> {
    let work = out.join(".clamp-work");
    let mut v = Vec::new();
    for d in std::fs::read_dir(&work).into_iter().flatten().flatten() {
        if d.path().is_dir() {
            for f in std::fs::read_dir(d.path()).unwrap().flatten() {
                if f.path().extension().is_some_and(|e| e == "json") {
                    v.push(f.path());
                }
            }
        }
    }
    v.sort();
    v
}

/// Every file below `dir`, hidden ones included.
fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(walk(&p));
        } else {
            out.push(p);
        }
    }
    out
}

#[test]
fn a_killed_run_resumes_where_it_stopped() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write(dir.path(), "exp.toml", EXP);
    let full = dir.path().join("full");
    let (code, err) = run(&exp, &full, &[]);
    assert_eq!(code, Some(0), "{err}");
    assert_eq!(records(&full).len(), 16, "every pair recorded");
    // Killed once the first pairs are recorded.
    let out = dir.path().join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_clamp"))
        .args(["run", &exp, "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let t = Instant::now();
    while records(&out).is_empty() && t.elapsed() < Duration::from_secs(120) {
        if child.try_wait().unwrap().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let _ = child.kill();
    let _ = child.wait();
    let finished = records(&out).len();
    assert!(
        (1..16).contains(&finished),
        "records written as pairs finish, the run killed before the last: {finished}"
    );
    let (code, err) = run(&exp, &out, &["--resume"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains(&format!(
            "resuming: {finished} of 16 pairs finished earlier"
        )),
        "{err}"
    );
    assert_eq!(
        timeless(&json(&full.join("metrics.json"))),
        timeless(&json(&out.join("metrics.json")))
    );
    // No temporary file is left anywhere.
    let left: Vec<PathBuf> = walk(&out)
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "tmp"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    let marker = std::fs::read_to_string(out.join(".clamp-run.json")).unwrap();
    assert!(marker.contains(".clamp-work/"), "{marker}");
    assert!(records(&out).len() == 16);
}

#[test]
fn a_finished_run_resumed_solves_nothing_and_one_lost_pair_is_solved_again() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write(dir.path(), "exp.toml", EXP);
    let out = dir.path().join("out");
    let (code, err) = run(&exp, &out, &[]);
    assert_eq!(code, Some(0), "{err}");
    let before = json(&out.join("metrics.json"));
    let (code, err) = run(&exp, &out, &["--resume"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("resuming: 16 of 16 pairs finished earlier"),
        "{err}"
    );
    // Every entry taken as it was, solve times included.
    assert_eq!(before, json(&out.join("metrics.json")));
    let lost = &records(&out)[3];
    std::fs::remove_file(lost).unwrap();
    let (code, err) = run(&exp, &out, &["--resume"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        err.contains("resuming: 15 of 16 pairs finished earlier"),
        "{err}"
    );
    assert!(lost.is_file());
    // A record says what it holds.
    let o = clamp(&["inspect", lost.to_str().unwrap()]);
    let said = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{said}");
    assert!(
        said.contains("finished pair record") && said.contains("trajectory of 31 states"),
        "{said}"
    );
    assert_eq!(
        timeless(&before),
        timeless(&json(&out.join("metrics.json")))
    );
}

#[test]
fn another_configuration_or_a_damaged_record_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let exp = write(dir.path(), "exp.toml", EXP);
    let out = dir.path().join("out");
    let (code, err) = run(&exp, &out, &[]);
    assert_eq!(code, Some(0), "{err}");
    let metrics = std::fs::read(out.join("metrics.json")).unwrap();
    let other = write(
        dir.path(),
        "other.toml",
        &EXP.replace("steps = 30", "steps = 30\nband = 5"),
    );
    let (code, err) = run(&other, &out, &["--resume"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains(".clamp-work/config.toml")
            && err.contains("band")
            && err.contains("another resolved configuration"),
        "{err}"
    );
    assert_eq!(std::fs::read(out.join("metrics.json")).unwrap(), metrics);
    assert_eq!(records(&out).len(), 16, "nothing lost");
    // A record damaged by hand is named.
    let damaged = records(&out)[0].clone();
    std::fs::write(
        &damaged,
        "{\"format\": \"clamp-pair\", \"version\": 1, \"x\": 1}",
    )
    .unwrap();
    let (code, err) = run(&exp, &out, &["--resume"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains(&damaged.display().to_string()) && err.contains("`x`"),
        "{err}"
    );
    // Without --resume the run starts over and replaces it.
    let (code, err) = run(&other, &out, &[]);
    assert_eq!(code, Some(0), "{err}");
    assert!(std::fs::read_to_string(&damaged)
        .unwrap()
        .contains("\"entry\""));
}
