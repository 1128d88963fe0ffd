//! `clamp learn` and `clamp update` end to end: outputs, reports, exit codes, and that
//! nothing is written when any input is bad.

use std::path::Path;
mod common;
use common::{clamp, write};

/// A demo along x at height y = offset (see [`common::write_demo`]).
fn demo(dir: &Path, name: &str, offset: f64) -> String {
    common::write_demo(dir, name, offset)
}

const ROOM: &str = common::SPHERE_ROOM;

#[test]
fn learn_writes_a_prior_and_reports() {
    let dir = tempfile::tempdir().unwrap();
    let d: Vec<String> = (0..4)
        .map(|k| demo(dir.path(), &format!("d{k}.csv"), 0.2 + 0.05 * k as f64))
        .collect();
    let room = write(dir.path(), "room.toml", ROOM);
    let out = dir.path().join("prior.json").display().to_string();
    let mut args = vec!["learn"];
    args.extend(d.iter().map(String::as_str));
    args.extend([
        "--scene",
        &room,
        "--weight",
        "obstacle-hinge:epsilon=0.3,sigma=0.01",
        "--learner",
        "batch:structure=full,lambda=1e-4,prior=paper",
        "-o",
        &out,
    ]);
    let o = clamp(&args);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        stdout.contains("learned from 4 demos with `batch`: 11 steps, state dimension 4"),
        "{stdout}"
    );
    assert!(
        stdout.contains("regularised: variance floor on Q"),
        "{stdout}"
    );
    let prior = clamp::api::io::read_prior(Path::new(&out)).unwrap();
    assert_eq!(prior.steps(), 11);
    let i = clamp(&["inspect", &out]);
    assert!(String::from_utf8_lossy(&i.stdout).contains("prior: 2 position coordinates"));
}

#[test]
fn config_file_gives_the_same_prior_as_flags() {
    let dir = tempfile::tempdir().unwrap();
    let d: Vec<String> = (0..3)
        .map(|k| demo(dir.path(), &format!("d{k}.csv"), 0.1 * k as f64))
        .collect();
    let flags_out = dir.path().join("a.json").display().to_string();
    let o = clamp(&[
        "learn",
        &d[0],
        &d[1],
        &d[2],
        "--velocity",
        "spline",
        "--steps",
        "20",
        "--learner",
        "batch:lambda=1e-5",
        "-o",
        &flags_out,
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let cfg = write(
        dir.path(),
        "learn.toml",
        "demos = [\"d0.csv\", \"d1.csv\", \"d2.csv\"]\nvelocity = \"spline\"\nsteps = 20\noutput = \"b.json\"\n[learner]\nname = \"batch\"\nlambda = 1e-5\n",
    );
    let o = clamp(&["learn", "--config", &cfg]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let a = std::fs::read_to_string(&flags_out).unwrap();
    let b = std::fs::read_to_string(dir.path().join("b.json")).unwrap();
    assert_eq!(a, b);
}

#[test]
fn update_equals_learning_all_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let d: Vec<String> = (0..5)
        .map(|k| demo(dir.path(), &format!("d{k}.csv"), 0.2 + 0.03 * k as f64))
        .collect();
    let room = write(dir.path(), "room.toml", ROOM);
    let p = |n: &str| dir.path().join(n).display().to_string();
    let (all, part, upd, state, state_all) = (
        p("all.json"),
        p("part.json"),
        p("upd.json"),
        p("s.json"),
        p("s_all.json"),
    );
    let common = [
        "--scene",
        room.as_str(),
        "--learner",
        "incremental",
        "--weight",
        "obstacle-hinge",
        "--align",
        "dtw",
        "--velocity",
        "spline",
    ];
    let mut a = vec!["learn", &d[0], &d[1], &d[2], &d[3], &d[4]];
    a.extend(common);
    a.extend(["-o", &all, "--state", &state_all]);
    assert_eq!(clamp(&a).status.code(), Some(0));
    let mut b = vec!["learn", &d[0], &d[1]];
    b.extend(common);
    b.extend(["-o", &part, "--state", &state]);
    assert_eq!(clamp(&b).status.code(), Some(0));
    let o = clamp(&[
        "update", "--state", &state, &d[2], &d[3], &d[4], "--scene", &room, "-o", &upd,
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains("learned from 5 demos"));
    let x = clamp::api::io::read_prior(Path::new(&all)).unwrap();
    let y = clamp::api::io::read_prior(Path::new(&upd)).unwrap();
    for (ta, tb) in x.transitions().iter().zip(y.transitions()) {
        assert!((&ta.phi - &tb.phi).amax() <= 1e-12 * tb.phi.amax());
        assert!((&ta.q - &tb.q).amax() <= 1e-12 * tb.q.amax());
    }
    let i = clamp(&["inspect", &state]);
    assert!(String::from_utf8_lossy(&i.stdout).contains("5 demos assimilated"));
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let good = demo(dir.path(), "good.csv", 0.0);
    let bad = write(dir.path(), "bad.csv", "t,x\n0,0\n0.1,1\n0.2,NaN\n0.3,3\n");
    let other = write(dir.path(), "other.csv", "t,q\n0,0\n0.1,1\n0.2,2\n0.3,3\n");
    // Numbers the incremental learner's running sums overflow on (fuzz finding
    // artifacts-found/learn_reproduce/state-null-after-learn).
    let huge = write(
        dir.path(),
        "huge.csv",
        "t,x,y,dx,dy\n-4.643398383407494e-226,15.0,-12.375,0.403921568627451,0.6470588235294118\n\
         0.40784313725490196,-6.899140975684784e85,-571442051.5137254,3.625,0.43529411764705883\n\
         0.8431372549019608,0.43529411764705883,0.43529411764705883,0.45098039215686275,13.875\n\
         4.4681372549019605,0.43529411764705883,3.625,0.43529411764705883,0.5647058823529412\n",
    );
    let room = write(dir.path(), "room.toml", ROOM);
    let out = dir.path().join("p.json");
    let o_s = out.display().to_string();
    let state = dir.path().join("s.json").display().to_string();
    let full =
        "incremental:structure=full,alpha=0.3333333333333333,variance_floor=0.43529411764705883";
    let huge_learn = vec![
        "learn",
        &huge,
        "--learner",
        full,
        "--align",
        "dtw",
        "--band",
        "7",
        "--steps",
        "12",
        "-o",
        &o_s,
    ];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["learn", &good, &bad, "-o", &o_s], "bad.csv:4"),
        (
            vec![
                "learn",
                &good,
                "--weight",
                "body-hinge",
                "--scene",
                &room,
                "-o",
                &o_s,
            ],
            "good.csv: field `states[0]`",
        ),
        (
            [huge_learn.as_slice(), &["--state", &state]].concat(),
            "huge.csv: invalid value: assimilating it",
        ),
        (
            huge_learn.clone(),
            "huge.csv: invalid value: assimilating it",
        ),
        (vec!["learn", &good, &other, "-o", &o_s], "other.csv"),
        (
            vec!["learn", &good, "--learner", "batch:lambda=-1", "-o", &o_s],
            "lambda",
        ),
        (
            vec!["learn", &good, "--weight", "nope", "-o", &o_s],
            "no weight named `nope`",
        ),
        (
            vec!["learn", &good, "--align", "sideways", "-o", &o_s],
            "--align",
        ),
        (
            vec!["learn", &good, "--velocity", "given", "-o", &o_s],
            "velocity = given",
        ),
        (
            vec!["learn", &good, "--scene", "missing.toml", "-o", &o_s],
            "missing.toml",
        ),
        (
            vec!["learn", &good, "--state", &state, "-o", &o_s],
            "not incremental",
        ),
        (
            vec!["update", "--state", &good, &good, "-o", &o_s],
            "good.csv",
        ),
    ];
    for (args, want) in cases {
        let o = clamp(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote the prior");
        assert!(!Path::new(&state).exists());
    }
}

/// The demos and recording room of the built-in reaching scenario, written to `dir`.
fn reaching(dir: &Path) -> (Vec<String>, String) {
    let o = clamp(&[
        "synth",
        "reaching",
        "--demos",
        "6",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let demos = (1..=6)
        .map(|k| dir.join(format!("demo_{k:02}.csv")).display().to_string())
        .collect();
    (demos, dir.join("room.toml").display().to_string())
}

/// `clamp learn` with `extra` flags; the prior's text and the stderr.
fn learn(demos: &[String], extra: &[&str], out: &Path) -> (String, String) {
    let out_s = out.display().to_string();
    let mut args = vec!["learn"];
    args.extend(demos.iter().map(String::as_str));
    args.extend(extra);
    args.extend(["-o", &out_s]);
    let o = clamp(&args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
    (std::fs::read_to_string(out).unwrap(), err)
}

#[test]
fn with_a_scene_the_default_weight_is_the_obstacle_hinge() {
    let dir = tempfile::tempdir().unwrap();
    let (demos, room) = reaching(dir.path());
    let p = |n: &str| dir.path().join(n);
    let (default, err) = learn(&demos, &["--scene", &room], &p("default.json"));
    assert!(
        err.contains("; weight obstacle-hinge:epsilon=0.3,sigma=0.01 (default with a scene);"),
        "{err}"
    );
    let (hinge, _) = learn(
        &demos,
        &[
            "--scene",
            &room,
            "--weight",
            "obstacle-hinge:epsilon=0.3,sigma=0.01",
        ],
        &p("hinge.json"),
    );
    let (uniform, err) = learn(
        &demos,
        &["--scene", &room, "--weight", "uniform"],
        &p("uniform.json"),
    );
    assert!(err.contains("; weight uniform;"), "{err}");
    assert_eq!(default, hinge);
    assert_ne!(default, uniform, "the reaching demos come near the boxes");
    // A scene from `--config` is a scene too.
    let cfg = write(dir.path(), "learn.toml", "scene = \"room.toml\"\n");
    let (from_cfg, _) = learn(&demos, &["--config", &cfg], &p("cfg.json"));
    assert_eq!(from_cfg, hinge);
    // The learner state records the weight for `clamp update`.
    let state = p("state.json");
    learn(
        &demos,
        &[
            "--scene",
            &room,
            "--learner",
            "incremental",
            "--state",
            state.to_str().unwrap(),
        ],
        &p("inc.json"),
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&state).unwrap()).unwrap();
    assert_eq!(
        v["pipeline"]["weight"], "obstacle-hinge",
        "{}",
        v["pipeline"]
    );
}

#[test]
fn without_a_scene_the_default_weight_is_uniform() {
    let dir = tempfile::tempdir().unwrap();
    let d: Vec<String> = (0..3)
        .map(|k| demo(dir.path(), &format!("d{k}.csv"), 0.1 * k as f64))
        .collect();
    let p = |n: &str| dir.path().join(n);
    let (default, err) = learn(&d, &[], &p("default.json"));
    assert!(
        err.contains("; weight uniform (default without a scene);"),
        "{err}"
    );
    let (uniform, _) = learn(&d, &["--weight", "uniform"], &p("uniform.json"));
    assert_eq!(default, uniform);
    // `weight` in `--config` is a choice, not a default, even with a scene.
    write(dir.path(), "room.toml", ROOM);
    let cfg = write(
        dir.path(),
        "learn.toml",
        "scene = \"room.toml\"\nweight = \"uniform\"\n",
    );
    let (from_cfg, err) = learn(&d, &["--config", &cfg], &p("cfg.json"));
    assert!(err.contains("; weight uniform;"), "{err}");
    assert_eq!(from_cfg, uniform);
}

#[test]
fn learn_smooths_velocities_and_normalises_time_as_asked_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let d: Vec<String> = (0..3)
        .map(|k| demo(dir.path(), &format!("d{k}.csv"), 0.2 + 0.05 * k as f64))
        .collect();
    let out = dir.path().join("prior.json").display().to_string();
    let mut args = vec!["learn"];
    args.extend(d.iter().map(String::as_str));
    args.extend([
        "--learner",
        "batch:prior=constant-velocity",
        "--velocity",
        "smooth",
        "--smooth-window",
        "0.3",
        "--duration",
        "2.5",
        "-o",
        &out,
    ]);
    let o = clamp(&args);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
    );
    assert_eq!(o.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains("velocity smooth (window 0.3 s)") && stderr.contains("duration 2.5"),
        "{stderr}"
    );
    assert!(
        stdout.contains("preprocessing: velocity smooth (window 0.3 s)"),
        "{stdout}"
    );
    assert!(stdout.contains("onto 2.500 s (2.5)"), "{stdout}");
    let prior = clamp::api::io::read_prior(Path::new(&out)).unwrap();
    assert!((prior.times()[prior.times().len() - 1] - prior.times()[0] - 2.5).abs() < 1e-9);
    for (flag, value) in [("--duration", "soon"), ("--smooth-window", "-1")] {
        let mut bad = vec!["learn", d[0].as_str(), "--velocity", "smooth", flag, value];
        let o2 = dir.path().join("p2.json").display().to_string();
        bad.extend(["-o", o2.as_str()]);
        let o = clamp(&bad);
        assert_eq!(o.status.code(), Some(2), "{flag} {value}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("expected"), "{err}");
        assert!(!dir.path().join("p2.json").exists());
    }
}
