//! `clamp weights` end to end: the table it writes, its summaries, and what it refuses
//! before writing anything.

use std::path::Path;
mod common;
use common::{clamp, write};

/// A pass along x at height `y` over `n` samples from x = 0 to x = 1.
fn pass(y: f64, n: usize) -> String {
    let mut s = String::from("t,x,y\n");
    for i in 0..n {
        let x = i as f64 / (n - 1) as f64;
        s.push_str(&format!("{},{x},{y}\n", i as f64 * 0.1));
    }
    s
}

/// A 0.2 m cube centred at (0.5, 0, 0).
const ROOM: &str =
    "[[obstacle]]\nshape = \"box\"\nsize = [0.2, 0.2, 0.2]\nposition = [0.5, 0, 0]\n";

struct Row {
    demo: String,
    i: usize,
    t: f64,
    d: f64,
    w: f64,
}

fn rows(path: &Path) -> Vec<Row> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("demo,i,t,d,w"));
    lines
        .map(|l| {
            let c: Vec<&str> = l.split(',').collect();
            assert_eq!(c.len(), 5, "{l}");
            Row {
                demo: c[0].to_string(),
                i: c[1].parse().unwrap(),
                t: c[2].parse().unwrap(),
                d: c[3].parse().unwrap(),
                w: c[4].parse().unwrap(),
            }
        })
        .collect()
}

#[test]
fn weights_of_two_demos_in_one_room() {
    let dir = tempfile::tempdir().unwrap();
    let near = write(dir.path(), "near.csv", &pass(0.15, 11));
    let far = write(dir.path(), "far.csv", &pass(0.8, 5));
    let room = write(dir.path(), "room.toml", ROOM);
    let out_path = dir.path().join("w.csv");
    let out = clamp(&[
        "weights",
        &near,
        &far,
        "--scene",
        &room,
        "--weight",
        "obstacle-hinge:epsilon=0.3,sigma=0.01",
        "-o",
        out_path.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let r = rows(&out_path);
    assert_eq!(r.len(), 16);
    assert!(r[..11].iter().all(|x| x.demo == near) && r[11..].iter().all(|x| x.demo == far));
    // Sample 5 of the near pass is at (0.5, 0.15, 0): 0.05 above the cube.
    assert_eq!((r[5].i, r[5].t), (5, 0.5));
    assert!((r[5].d - 0.05).abs() < 1e-12 && r[5].w < 1e-6);
    assert!(r[0].w > 0.999 && r[11..].iter().all(|x| x.w == 1.0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains(&format!("{near}: 11 states")), "{text}");
    assert!(
        text.contains(&format!(
            "{far}: 5 states, mean weight 1.000, 0.0% below 0.5"
        )),
        "{text}"
    );
    assert!(text.contains("min clearance 0.050 m"), "{text}");
}

#[test]
fn one_scene_per_demo_and_uniform_weights() {
    let dir = tempfile::tempdir().unwrap();
    let a = write(dir.path(), "a.csv", &pass(0.15, 5));
    let b = write(dir.path(), "b.csv", &pass(0.15, 5));
    let room = write(dir.path(), "room.toml", ROOM);
    let empty = write(dir.path(), "empty.toml", "");
    let out_path = dir.path().join("w.csv");
    let o = out_path.to_str().unwrap();
    let out = clamp(&[
        "weights", &a, &b, "--scene", &room, "--scene", &empty, "-o", o,
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let r = rows(&out_path);
    assert!(r[2].w < 1e-6 && r[7].w == 1.0 && r[7].d == 1e6);
    let out = clamp(&[
        "weights", &a, "--scene", &room, "--weight", "uniform", "-o", o,
    ]);
    assert_eq!(out.status.code(), Some(0), "{out:?}");
    let r = rows(&out_path);
    assert!(r.iter().all(|x| x.w == 1.0) && (r[2].d - 0.05).abs() < 1e-12);
}

#[test]
fn bad_inputs_exit_2_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let good = write(dir.path(), "good.csv", &pass(0.15, 5));
    let nan = write(
        dir.path(),
        "nan.csv",
        "t,x,y\n0,0,0\n0.1,NaN,0\n0.2,1,0\n0.3,2,0\n",
    );
    let room = write(dir.path(), "room.toml", ROOM);
    let cone = write(
        dir.path(),
        "cone.toml",
        "[[obstacle]]\nshape = \"cone\"\nposition = [0, 0, 0]\n",
    );
    let negative = write(
        dir.path(),
        "neg.toml",
        "[[obstacle]]\nshape = \"sphere\"\nradius = -0.1\nposition = [0, 0, 0]\n",
    );
    let out_path = dir.path().join("w.csv");
    let o = out_path.to_str().unwrap();
    let cases: Vec<(Vec<&str>, String)> = vec![
        (vec![&good, &nan, "--scene", &room], format!("{nan}:3")),
        (vec![&good, "--scene", &cone], "unknown shape".into()),
        (
            vec![&good, "--scene", &negative],
            "obstacle[1].radius".into(),
        ),
        (
            vec![
                &good,
                "--scene",
                &room,
                "--weight",
                "obstacle-hinge:sigma=0",
            ],
            "sigma".into(),
        ),
        (
            vec![
                &good,
                "--scene",
                &room,
                "--weight",
                "obstacle-hinge:epsilon=-1",
            ],
            "epsilon".into(),
        ),
        (
            vec![&good, "--scene", &room, "--weight", "nope"],
            "no weight named `nope`".into(),
        ),
        (
            vec![&good, &good, &good, "--scene", &room, "--scene", &room],
            "--scene".into(),
        ),
        (
            vec![&good, "--scene", &room, "--radius", "-1"],
            "--radius".into(),
        ),
    ];
    for (mut args, expect) in cases {
        args.insert(0, "weights");
        args.extend(["-o", o]);
        let out = clamp(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(&expect), "{args:?}: {err}");
        assert!(!out_path.exists(), "{args:?} wrote a file");
    }
}

#[test]
fn both_weight_plugins_are_listed_with_their_parameters() {
    let out = clamp(&["plugins", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let names: Vec<(&str, &str)> = v
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p["kind"].as_str().unwrap(), p["name"].as_str().unwrap()))
        .collect();
    assert!(names.contains(&("weight", "uniform")), "{names:?}");
    assert!(names.contains(&("weight", "obstacle-hinge")), "{names:?}");
    let text = String::from_utf8(clamp(&["plugins"]).stdout).unwrap();
    assert!(
        text.contains("epsilon") && text.contains("sqrt(0.001)"),
        "{text}"
    );
}
