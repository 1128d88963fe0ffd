//! Outputs never clobber inputs, special paths are written as what they are, and a
//! failed or interrupted command changes no file (issue 14, items 2 and 3).

mod common;

use std::fs;
use std::path::Path;

use common::{clamp, write, write_demo, write_line_prior, SPHERE_ROOM};

/// Assert `args` exits 2 naming `flag`, and that every file of `kept` is unchanged.
fn refused(args: &[&str], flag: &str, kept: &[&str]) {
    let before: Vec<Vec<u8>> = kept.iter().map(|p| fs::read(p).unwrap()).collect();
    let out = clamp(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(
        err.contains(flag) && err.contains("same file"),
        "{args:?}: {err}"
    );
    for (p, b) in kept.iter().zip(before) {
        assert_eq!(fs::read(p).unwrap(), b, "{p} changed by {args:?}");
    }
}

/// A joint-space CSV of the JACO2 (three rows at home), its path.
fn joints(dir: &Path) -> String {
    let mut s = String::from("t,q1,q2,q3,q4,q5,q6,q7\n");
    for i in 0..3 {
        s.push_str(&format!("{i},4.7,2.8,0,0.75,4.6,4.5,0\n"));
    }
    write(dir, "q.csv", &s)
}

#[test]
fn no_command_writes_over_its_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let demo = write_demo(d, "d.csv", 0.0);
    let demo2 = write_demo(d, "e.csv", 0.1);
    let scene = write(d, "room.toml", SPHERE_ROOM);
    let sub = d.join("sub");
    fs::create_dir(&sub).unwrap();
    let dotted = format!("{}/../d.csv", sub.display());
    refused(&["learn", &demo, "-o", &demo], "-o", &[&demo]);
    refused(&["learn", &demo, "-o", &dotted], "-o", &[&demo]);
    refused(
        &["learn", &demo, "--scene", &scene, "-o", &scene],
        "-o",
        &[&scene],
    );
    let prior = d.join("p.json").display().to_string();
    refused(
        &[
            "learn",
            &demo,
            "--learner",
            "incremental",
            "--state",
            &demo,
            "-o",
            &prior,
        ],
        "--state",
        &[&demo],
    );
    let cfg = write(
        d,
        "learn.toml",
        "demos = [\"d.csv\"]\noutput = \"learn.toml\"\n",
    );
    refused(&["learn", "--config", &cfg], "-o", &[&cfg, &demo]);

    let state = d.join("s.json").display().to_string();
    let out = clamp(&[
        "learn",
        &demo,
        "--learner",
        "incremental",
        "--state",
        &state,
        "-o",
        &prior,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    refused(
        &["update", "--state", &state, &demo2, "-o", &demo2],
        "-o",
        &[&demo2, &state],
    );
    refused(
        &["update", "--state", &state, &demo2, "-o", &state],
        "--state",
        &[&state],
    );

    let line = write_line_prior(d, 20, 1.0);
    let task = ["--start", "0,0,0", "--goal", "1,0,0"];
    let reproduce = |extra: &[&str]| {
        let mut a = vec!["reproduce", "--prior", line.as_str()];
        a.extend_from_slice(&task);
        a.extend_from_slice(extra);
        a.iter().map(|s| s.to_string()).collect::<Vec<_>>()
    };
    let x = d.join("x.csv").display().to_string();
    for (extra, flag) in [
        (vec!["-o", line.as_str()], "-o"),
        (
            vec!["-o", x.as_str(), "--report", line.as_str()],
            "--report",
        ),
        (vec!["--scene", scene.as_str(), "-o", scene.as_str()], "-o"),
        (vec!["-o", x.as_str(), "--report", x.as_str()], "--report"),
    ] {
        let a = reproduce(&extra);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        refused(&a, flag, &[&line, &scene]);
    }
    assert!(
        !Path::new(&x).exists(),
        "nothing written for a refused command"
    );

    refused(
        &["weights", &demo, "--scene", &scene, "-o", &demo],
        "-o",
        &[&demo],
    );
    let q = joints(d);
    refused(&["fk", &q, "-o", &q], "-o", &[&q]);
    let ee = write(d, "ee.csv", "t,x,y,z\n0,0.2,-0.3,0.4\n1,0.2,-0.3,0.45\n");
    refused(&["ik", &ee, "-o", &ee], "-o", &[&ee]);
}

#[test]
fn a_failed_update_leaves_the_state_as_it_was() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let demo = write_demo(d, "d.csv", 0.0);
    let demo2 = write_demo(d, "e.csv", 0.1);
    let state = d.join("s.json").display().to_string();
    let prior = d.join("p.json").display().to_string();
    let out = clamp(&[
        "learn",
        &demo,
        "--learner",
        "incremental",
        "--state",
        &state,
        "-o",
        &prior,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let before = fs::read(&state).unwrap();
    let missing = d.join("nodir/u.json").display().to_string();
    let out = clamp(&["update", "--state", &state, &demo2, "-o", &missing]);
    assert_eq!(out.status.code(), Some(1));
    assert_eq!(fs::read(&state).unwrap(), before, "the state advanced");
    let names: Vec<_> = fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 4, "no temporary left: {names:?}");
}

#[test]
fn symlinks_fifos_devices_and_stdout_are_written_as_what_they_are() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let demo = write_demo(d, "d.csv", 0.0);
    // A symlink: written through, the link kept.
    let link = d.join("link.json");
    std::os::unix::fs::symlink("real.json", &link).unwrap();
    let out = clamp(&["learn", &demo, "-o", link.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(fs::read_to_string(d.join("real.json"))
        .unwrap()
        .contains("clamp-prior"));
    // A FIFO: written into, not replaced.
    let fifo = d.join("fifo.json");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || fs::read_to_string(fifo).unwrap())
    };
    let out = clamp(&["learn", &demo, "-o", fifo.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(reader.join().unwrap().contains("clamp-prior"));
    {
        use std::os::unix::fs::FileTypeExt;
        assert!(fs::metadata(&fifo).unwrap().file_type().is_fifo());
    }
    // A device: /dev/null stays a device, even given twice.
    let line = write_line_prior(d, 10, 1.0);
    let task = ["--start", "0,0,0", "--goal", "1,0,0"];
    let mut a = vec![
        "reproduce",
        "--prior",
        &line,
        "-o",
        "/dev/null",
        "--report",
        "/dev/null",
    ];
    a.extend_from_slice(&task);
    let out = clamp(&a);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!fs::metadata("/dev/null").unwrap().is_file());
    // `-`: standard output.
    let mut a = vec!["reproduce", "--prior", &line, "-o", "-"];
    a.extend_from_slice(&task);
    let out = clamp(&a);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).starts_with("t,x,y,z,dx,dy,dz\n"));
    assert!(!Path::new("-").exists());
}

#[test]
fn a_legal_long_output_name_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let demo = write_demo(dir.path(), "d.csv", 0.0);
    let long = dir.path().join(format!("{}.json", "p".repeat(245)));
    let out = clamp(&["learn", &demo, "-o", long.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(long.exists());
}

#[test]
fn sigterm_leaves_no_temporary_file() {
    use std::os::unix::process::ExitStatusExt;
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("run");
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_clamp"))
        .args(["run", "--out", out_dir.to_str().unwrap()])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1500));
    let pid = child.id().to_string();
    let killed = std::process::Command::new("kill")
        .args(["-TERM", &pid])
        .status()
        .unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert!(
        status.signal() == Some(15) || status.success(),
        "dies of the signal, as without a handler (or had finished): {status:?}"
    );
    let mut stack = vec![dir.path().to_path_buf()];
    while let Some(p) = stack.pop() {
        for e in fs::read_dir(&p).into_iter().flatten().flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            assert!(!name.ends_with(".tmp"), "temporary left: {name}");
            if e.path().is_dir() {
                stack.push(e.path());
            }
        }
    }
}

/// A file whose text, or whose JSON value, would not fit the budget is refused as it is
/// read: a JSON value takes up to ~90× its text (`[{"a":0},…]`), so a hostile file of
/// tens of MB would take gigabytes.
#[test]
fn files_are_read_within_the_memory_budget() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // 2 MB of JSON objects: about 170 MB as a value; 3 MB of CSV (the least budget is 1 MiB).
    let objects = format!("[{}]", vec![r#"{"a":0}"#; 250_000].join(","));
    let json = write(d, "p.json", &objects);
    let mut csv = String::from("t,x\n");
    for r in 0..300_000 {
        csv.push_str(&format!("{r},0.5\n"));
    }
    let demo = write(d, "d.csv", &csv);
    let out_path = d.join("out.json").display().to_string();
    for (args, want) in [
        (
            vec!["--memory-gb", "0.05", "inspect", &json],
            "reading this JSON",
        ),
        (
            vec![
                "--memory-gb",
                "0.05",
                "reproduce",
                "--prior",
                &json,
                "-o",
                &out_path,
            ],
            "reading this JSON",
        ),
        (
            vec!["--memory-gb", "0.001", "inspect", &demo],
            "reading this file",
        ),
    ] {
        let out = clamp(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(want) && err.contains("--memory-gb"),
            "{args:?}: {err}"
        );
        assert!(err.contains("p.json") || err.contains("d.csv"), "{err}");
    }
    // Within the default budget the same JSON is read (and refused for what it is).
    let out = clamp(&["inspect", &json]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!err.contains("budget"), "{err}");
}

#[test]
fn the_memory_budget_refuses_before_allocating() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // 300 columns × 400 rows (about 0.7 MB of CSV): a prior of 399 blocks of 600 × 600.
    let mut s = String::from("t");
    for k in 0..300 {
        s.push_str(&format!(",c{k}"));
    }
    s.push('\n');
    for r in 0..400 {
        s.push_str(&format!("{}", r as f64 * 0.01));
        for k in 0..300 {
            s.push_str(&format!(",{}", ((r * 7 + k * 13) % 100) as f64 * 0.01));
        }
        s.push('\n');
    }
    let wide = write(d, "wide.csv", &s);
    let demo = write(
        d,
        "d.csv",
        "t,x,y,z\n0,0,0,0\n0.1,0.1,0,0\n0.2,0.2,0.1,0\n0.3,0.3,0.1,0.1\n",
    );
    let prior = d.join("p.json").display().to_string();
    for args in [
        vec!["learn", wide.as_str(), "-o", prior.as_str()],
        vec![
            "learn",
            demo.as_str(),
            "--steps",
            "1000000",
            "-o",
            prior.as_str(),
        ],
    ] {
        let out = clamp(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("--memory-gb") && err.contains("budget"),
            "{err}"
        );
        assert!(!Path::new(&prior).exists());
    }
    // The budget is the user's to set: a tiny one refuses even a small prior.
    let out = clamp(&[
        "--memory-gb",
        "0.001",
        "learn",
        &demo,
        "--steps",
        "20000",
        "-o",
        &prior,
    ]);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let out = clamp(&["learn", &demo, "--steps", "20000", "-o", &prior]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn an_unstable_prior_is_refused_where_it_is_learned_and_read() {
    // Found by the learn_reproduce fuzzer: a prior learned from one demo of huge steps
    // whose solution reaches −7.6e155, which the trajectory reader refuses.
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let demo = write(
        d,
        "demo.csv",
        "t,x,dx\n-13.875,15.0,1000000.0\n999986.125,1000000.0,1000000.0\n\
         1999986.125,1000000.0,1000000.0\n2999986.125,1000000.0,1000000.0\n\
         3999986.125,1000000.0,2.2250738585072014e-308\n",
    );
    let prior = d.join("p.json").display().to_string();
    let out = clamp(&[
        "learn",
        &demo,
        "--learner",
        "incremental:alpha=1e150,variance_floor=11.5,prior=paper",
        "--align",
        "dtw",
        "--band",
        "6",
        "--velocity",
        "given",
        "--steps",
        "9",
        "-o",
        &prior,
    ]);
    // Such a prior is refused where it is learned now (its rollout blows up) ...
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("the prior is unstable"), "{err}");
    assert!(!Path::new(&prior).exists());
    // ... and one written by hand is refused by `reproduce`, naming it (a solution beyond
    // ±1e150 that gets through is not written either: `io::check_readable`).
    std::fs::write(&prior, common::unstable_prior_json(1e40)).unwrap();
    let traj = d.join("out.csv");
    let out = clamp(&[
        "reproduce",
        "--prior",
        &prior,
        "--solver",
        "gauss-newton:max_iterations=1",
        "--coarse",
        "off",
        "--refine-passes",
        "0",
        "-o",
        traj.to_str().unwrap(),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("p.json: invalid value: the prior is unstable"),
        "{err}"
    );
    assert!(!traj.exists());
}
