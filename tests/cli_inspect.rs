//! `clamp inspect` and `clamp plugins` end to end: what they print and their exit codes.

mod common;
use common::{clamp, write};

#[test]
fn nan_on_line_7_exits_2_naming_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let f = write(
        dir.path(),
        "demo.csv",
        "t,x,y\n0,0,0\n0.1,1,1\n0.2,2,2\n0.3,3,3\n0.4,4,4\n0.5,NaN,5\n0.6,6,6\n",
    );
    let out = clamp(&["inspect", &f]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(err.lines().count(), 1, "one clear message: {err}");
    assert!(err.contains(&format!("{f}:7:")), "{err}");
    assert!(err.contains("NaN"), "{err}");
}

#[test]
fn inspect_summarises_every_kind_of_file() {
    let dir = tempfile::tempdir().unwrap();
    let demo = write(
        dir.path(),
        "d.csv",
        "t,x,y\n0,0,0\n0.5,1,1\n1,2,2\n1.5,3,3\n",
    );
    let traj = write(
        dir.path(),
        "tr.csv",
        "t,x,dx\n0,0,1\n0.5,0.5,1\n1,1,1\n1.5,1.5,1\n",
    );
    let scene = write(
        dir.path(),
        "room.toml",
        "[[obstacle]]\nname = \"drawer\"\nshape = \"box\"\nsize = [0.1, 0.1, 0.1]\nposition = [0, 0, 0]\n",
    );
    let prior = dir.path().join("p.json");
    let p = clamp::api::GaussMarkovPrior::new(
        "t",
        vec!["x".into()],
        vec![0.0, 1.0],
        clamp::api::nalgebra::DVector::zeros(2),
        clamp::api::nalgebra::DMatrix::identity(2, 2),
        vec![clamp::api::Transition {
            phi: clamp::api::nalgebra::DMatrix::identity(2, 2),
            u: clamp::api::nalgebra::DVector::zeros(2),
            q: clamp::api::nalgebra::DMatrix::identity(2, 2),
        }],
    )
    .unwrap();
    clamp::api::io::write_prior(&prior, &p).unwrap();
    let prior = prior.display().to_string();
    let out = clamp(&["inspect", &demo, &traj, &scene, &prior]);
    assert_eq!(out.status.code(), Some(0), "{:?}", out);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("demonstration") && text.contains("2 position coordinates [x, y], 4 rows"),
        "{text}"
    );
    assert!(text.contains("trajectory"), "{text}");
    assert!(
        text.contains("scene: 1 obstacles") && text.contains("drawer"),
        "{text}"
    );
    assert!(
        text.contains("prior: 1 position coordinates [x] (state dimension 2), 1 steps"),
        "{text}"
    );
}

#[test]
fn inspect_reports_unknown_files_and_missing_ones_with_code_2() {
    let dir = tempfile::tempdir().unwrap();
    let other = write(dir.path(), "x.json", "{\"format\": \"something-else\"}");
    let out = clamp(&["inspect", &other]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown format"));
    let out = clamp(&["inspect", "/no/such/file.csv"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/file.csv"));
}

#[test]
fn plugins_json_is_valid_json_and_matches_the_text_listing() {
    let out = clamp(&["plugins", "--json"]);
    assert_eq!(out.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("valid JSON");
    let list = v.as_array().expect("a list of plugins");
    let text = String::from_utf8(clamp(&["plugins"]).stdout).unwrap();
    for p in list {
        for key in ["kind", "name", "summary", "params"] {
            assert!(p.get(key).is_some(), "{key} missing in {p}");
        }
        assert!(text.contains(p["name"].as_str().unwrap()));
    }
}
