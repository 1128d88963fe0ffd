//! Round trips of every file format, and one test per class of bad input, asserting the
//! error kind and that the message names the line or field.

use clamp_api::io;
use clamp_api::nalgebra::{DMatrix, DVector, Vector3};
use clamp_api::{
    Demonstration, GaussMarkovPrior, InputKind, Location, Obstacle, Scene, Shape, Trajectory,
    Transition,
};

fn kind_and_text(r: clamp_api::Result<impl std::fmt::Debug>) -> (InputKind, String, Location) {
    let e = r.expect_err("bad input must be refused");
    let i = e.as_input().expect("a bad-input error").clone();
    (i.kind, e.to_string(), i.location)
}

fn demo_err(text: &str) -> (InputKind, String, Location) {
    kind_and_text(io::parse_demonstration(text, "demo.csv"))
}

fn prior(d: usize, n: usize) -> GaussMarkovPrior {
    let dim = 2 * d;
    let names = (0..d).map(|k| format!("p{k}")).collect();
    let times = (0..=n).map(|i| 0.1 * i as f64 + 0.25).collect();
    let trs = (0..n)
        .map(|i| Transition {
            phi: DMatrix::from_fn(dim, dim, |r, c| {
                (r == c) as u8 as f64 + 0.01 * ((r * 7 + c * 3 + i) % 5) as f64 / 3.0
            }),
            u: DVector::from_fn(dim, |r, _| (r as f64 - 1.0) / 7.0),
            q: DMatrix::from_fn(
                dim,
                dim,
                |r, c| if r == c { 0.02 + 1e-3 * r as f64 } else { 1e-3 },
            ),
        })
        .collect();
    GaussMarkovPrior::new(
        "test",
        names,
        times,
        DVector::from_fn(dim, |r, _| r as f64 / 3.0),
        DMatrix::from_fn(dim, dim, |r, c| if r == c { 1.0 / 3.0 } else { 0.1 }),
        trs,
    )
    .unwrap()
}

#[test]
fn demonstration_round_trip() {
    let n = 9;
    let pos = DMatrix::from_fn(3, n, |r, c| (r as f64 + 1.0) * (c as f64 * 0.1).sin() / 3.0);
    let d = Demonstration::new(
        "x",
        vec!["x".into(), "y".into(), "z".into()],
        (0..n).map(|i| i as f64 / 46.0).collect(),
        pos,
        None,
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("demo.csv");
    io::write_demonstration(&path, &d).unwrap();
    let back = io::read_demonstration(&path).unwrap();
    assert_eq!(back.names(), d.names());
    assert_eq!(back.times(), d.times());
    assert_eq!(back.positions(), d.positions());
    assert!(back.velocities().is_none());
}

#[test]
fn trajectory_round_trip_is_exact() {
    let states = DMatrix::from_fn(4, 6, |r, c| ((r * 13 + c * 7) as f64).sqrt() / 7.0 - 0.3);
    let t = Trajectory::new(
        vec!["x".into(), "y".into()],
        (0..6).map(|i| i as f64 * 0.1).collect(),
        states,
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("traj.csv");
    io::write_trajectory(&path, &t).unwrap();
    assert_eq!(io::read_trajectory(&path).unwrap(), t);
}

#[test]
fn scene_round_trip() {
    let scene = Scene::new(vec![
        Obstacle::new(
            Some("drawer".into()),
            Shape::Box {
                size: [0.09, 0.05, 0.25],
            },
            Vector3::new(0.28, -0.46, 0.075),
            Vector3::new(0.0, 0.1, 0.3),
        )
        .unwrap(),
        Obstacle::new(
            None,
            Shape::Sphere { radius: 0.05 },
            Vector3::new(0.1, 0.2, 0.3),
            Vector3::zeros(),
        )
        .unwrap(),
        Obstacle::new(
            None,
            Shape::Cylinder {
                radius: 0.04,
                length: 0.3,
            },
            Vector3::new(-0.1, 0.0, 0.15),
            Vector3::zeros(),
        )
        .unwrap(),
        Obstacle::new(
            None,
            Shape::Capsule {
                radius: 0.02,
                length: 0.2,
            },
            Vector3::new(0.0, 0.5, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
        )
        .unwrap(),
    ]);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("room.toml");
    io::write_scene(&path, &scene).unwrap();
    let back = io::read_scene(&path).unwrap();
    assert_eq!(back.len(), 4);
    for (a, b) in scene.obstacles().iter().zip(back.obstacles()) {
        assert_eq!(a.shape(), b.shape());
        assert_eq!(a.position(), b.position());
        assert_eq!(a.rpy(), b.rpy());
        assert_eq!(a.name(), b.name());
    }
}

#[test]
fn prior_round_trip_is_exact() {
    let p = prior(3, 5);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("prior.json");
    io::write_prior(&path, &p).unwrap();
    assert_eq!(io::read_prior(&path).unwrap(), p);
}

#[test]
fn missing_header() {
    let (k, msg, _) = demo_err("0,1\n1,2\n2,3\n3,4\n");
    assert_eq!(k, InputKind::MissingHeader);
    assert!(msg.starts_with("demo.csv:1:"), "{msg}");
    let (k, _, _) = demo_err("");
    assert_eq!(k, InputKind::MissingHeader);
}

#[test]
fn duplicated_header() {
    let (k, msg, _) = demo_err("t,x,x\n0,1,1\n1,2,2\n2,3,3\n3,4,4\n");
    assert_eq!(k, InputKind::DuplicateColumn);
    assert!(msg.contains(":1: column `x`"), "{msg}");
}

#[test]
fn time_not_first() {
    let (k, msg, _) = demo_err("x,t\n0,1\n1,2\n2,3\n3,4\n");
    assert_eq!(k, InputKind::TimeNotFirst);
    assert!(msg.contains("demo.csv:1:") && msg.contains("`x`"), "{msg}");
}

#[test]
fn non_numeric_cell() {
    let (k, msg, loc) = demo_err("t,x,y\n0,1,1\n1,2,2\n2,abc,3\n3,4,4\n");
    assert_eq!(k, InputKind::NotANumber);
    assert_eq!(
        loc,
        Location::Cell {
            line: 4,
            column: "x".into()
        }
    );
    assert!(
        msg.contains("demo.csv:4: column `x`") && msg.contains("abc"),
        "{msg}"
    );
}

#[test]
fn nan_or_infinity() {
    let text = "t,x\n0,0\n1,1\n2,2\n3,3\n4,4\n5,NaN\n";
    let (k, msg, _) = demo_err(text);
    assert_eq!(k, InputKind::NonFinite);
    assert!(msg.starts_with("demo.csv:7:"), "{msg}");
    let (k, _, _) = demo_err("t,x\n0,0\n1,inf\n2,2\n3,3\n");
    assert_eq!(k, InputKind::NonFinite);
}

#[test]
fn ragged_row() {
    let (k, msg, _) = demo_err("t,x,y\n0,1,1\n1,2\n2,3,3\n3,4,4\n");
    assert_eq!(k, InputKind::RaggedRow);
    assert!(msg.starts_with("demo.csv:3:"), "{msg}");
}

#[test]
fn time_not_increasing() {
    let (k, msg, _) = demo_err("t,x\n0,1\n1,2\n1,3\n3,4\n");
    assert_eq!(k, InputKind::TimeNotIncreasing);
    assert!(msg.starts_with("demo.csv:4: column `t`"), "{msg}");
}

#[test]
fn fewer_than_four_rows() {
    let (k, msg, _) = demo_err("t,x\n0,1\n1,2\n2,3\n");
    assert_eq!(k, InputKind::TooFewRows);
    assert!(
        msg.contains("3 data rows") && msg.contains("at least 4"),
        "{msg}"
    );
}

#[test]
fn dimension_mismatch_between_demos() {
    let a = io::parse_demonstration("t,x,y\n0,1,1\n1,2,2\n2,3,3\n3,4,4\n", "a.csv").unwrap();
    let b = io::parse_demonstration("t,x\n0,1\n1,2\n2,3\n3,4\n", "b.csv").unwrap();
    let (k, msg, _) = kind_and_text(Demonstration::check_consistent(&[a, b]));
    assert_eq!(k, InputKind::DimensionMismatch);
    assert!(
        msg.starts_with("b.csv:1:") && msg.contains("a.csv"),
        "{msg}"
    );
}

#[test]
fn partial_velocity_columns() {
    let (k, msg, _) = demo_err("t,x,y,dx\n0,1,1,0\n1,2,2,0\n2,3,3,0\n3,4,4,0\n");
    assert_eq!(k, InputKind::MissingField);
    assert!(msg.contains("dy"), "{msg}");
}

fn scene_err(text: &str) -> (InputKind, String, Location) {
    kind_and_text(io::parse_scene(text, "room.toml"))
}

#[test]
fn negative_or_zero_shape_sizes() {
    let (k, msg, _) =
        scene_err("[[obstacle]]\nshape = \"box\"\nsize = [0.1, -0.2, 0.3]\nposition = [0, 0, 0]\n");
    assert_eq!(k, InputKind::InvalidSize);
    assert!(msg.contains("obstacle[1].size[1]"), "{msg}");
    let (k, msg, _) = scene_err(
        "[[obstacle]]\nshape = \"sphere\"\nradius = 0.1\nposition = [0, 0, 0]\n\
         [[obstacle]]\nshape = \"sphere\"\nradius = 0\nposition = [0, 0, 0]\n",
    );
    assert_eq!(k, InputKind::InvalidSize);
    assert!(
        msg.contains("room.toml: field `obstacle[2].radius`"),
        "{msg}"
    );
}

#[test]
fn unknown_shape() {
    let (k, msg, _) = scene_err("[[obstacle]]\nshape = \"cone\"\nposition = [0, 0, 0]\n");
    assert_eq!(k, InputKind::UnknownShape);
    assert!(
        msg.contains("obstacle[1].shape") && msg.contains("sphere, box"),
        "{msg}"
    );
}

#[test]
fn scene_syntax_unknown_key_and_nan() {
    let (k, msg, _) = scene_err("[[obstacle]]\nshape = \"box\"\nsize = [1, 1\n");
    assert_eq!(k, InputKind::Syntax);
    assert!(msg.starts_with("room.toml:"), "{msg}");
    let (k, msg, _) = scene_err(
        "[[obstacle]]\nshape = \"sphere\"\nradius = 1\nsize = [1, 1, 1]\nposition = [0, 0, 0]\n",
    );
    assert_eq!(k, InputKind::UnknownField);
    assert!(
        msg.contains("obstacle[1].size") && msg.contains("accepted"),
        "{msg}"
    );
    let (k, msg, _) =
        scene_err("[[obstacle]]\nshape = \"sphere\"\nradius = 1\nposition = [0, nan, 0]\n");
    assert_eq!(k, InputKind::NonFinite);
    assert!(msg.contains("obstacle[1].position[1]"), "{msg}");
}

fn prior_text_with(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v = io::prior_to_json(&prior(1, 3));
    edit(&mut v);
    v.to_string()
}

fn prior_err(text: &str) -> (InputKind, String, Location) {
    kind_and_text(io::parse_prior(text, "prior.json"))
}

#[test]
fn covariance_not_spd() {
    let text =
        prior_text_with(|v| v["transitions"][1]["q"] = serde_json::json!([[1.0, 2.0], [2.0, 1.0]]));
    let (k, msg, _) = prior_err(&text);
    assert_eq!(k, InputKind::NotPositiveDefinite);
    assert!(msg.contains("transitions[1].q"), "{msg}");
    let text =
        prior_text_with(|v| v["initial"]["cov"] = serde_json::json!([[1.0, 0.5], [0.0, 1.0]]));
    let (k, msg, _) = prior_err(&text);
    assert_eq!(k, InputKind::NotPositiveDefinite);
    assert!(
        msg.contains("initial.cov") && msg.contains("symmetric"),
        "{msg}"
    );
}

#[test]
fn matrix_of_the_wrong_size() {
    let text = prior_text_with(|v| {
        v["transitions"][2]["phi"] = serde_json::json!([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    });
    let (k, msg, _) = prior_err(&text);
    assert_eq!(k, InputKind::WrongShape);
    assert!(
        msg.contains("transitions[2].phi") && msg.contains("2×2"),
        "{msg}"
    );
    let text =
        prior_text_with(|v| v["transitions"][0]["q"] = serde_json::json!([[1.0, 0.0], [0.0]]));
    let (k, msg, _) = prior_err(&text);
    assert_eq!(k, InputKind::WrongShape);
    assert!(msg.contains("transitions[0].q[1]"), "{msg}");
    let text = prior_text_with(|v| v["initial"]["mean"] = serde_json::json!([1.0]));
    let (k, msg, _) = prior_err(&text);
    assert_eq!(k, InputKind::WrongShape);
    assert!(msg.contains("initial.mean"), "{msg}");
}

#[test]
fn unknown_format_or_version() {
    let text = prior_text_with(|v| v["format"] = serde_json::json!("gpmp2-prior"));
    let (k, msg, _) = prior_err(&text);
    assert_eq!(k, InputKind::UnknownFormat);
    assert!(
        msg.contains("field `format`") && msg.contains("clamp-prior"),
        "{msg}"
    );
    let text = prior_text_with(|v| v["version"] = serde_json::json!(2));
    let (k, msg, _) = prior_err(&text);
    assert_eq!(k, InputKind::UnsupportedVersion);
    assert!(
        msg.contains("field `version`") && msg.contains("found 2"),
        "{msg}"
    );
}

#[test]
fn prior_json_syntax_and_missing_field() {
    let (k, msg, _) = prior_err("{\n\"format\": \"clamp-prior\",\n\"version\": 1,,\n}");
    assert_eq!(k, InputKind::Syntax);
    assert!(msg.starts_with("prior.json:3:"), "{msg}");
    let text = prior_text_with(|v| {
        v.as_object_mut().unwrap().remove("times");
    });
    let (k, msg, _) = prior_err(&text);
    assert_eq!(k, InputKind::MissingField);
    assert!(msg.contains("times"), "{msg}");
}

#[test]
fn missing_file_is_bad_input_naming_it() {
    let e = io::read_demonstration(std::path::Path::new("/no/such/demo.csv")).unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::Unreadable));
    assert!(e.to_string().starts_with("/no/such/demo.csv"));
}

#[test]
fn one_to_seven_position_dimensions_round_trip() {
    for d in [1usize, 2, 5, 7] {
        let names: Vec<String> = (1..=d).map(|k| format!("q{k}")).collect();
        let n = 6;
        let states = DMatrix::from_fn(2 * d, n, |r, c| (r as f64 - c as f64) / 9.0);
        let t = Trajectory::new(
            names.clone(),
            (0..n).map(|i| i as f64 / 46.0).collect(),
            states,
        )
        .unwrap();
        let text = io::format_trajectory(&t);
        assert_eq!(text.lines().next().unwrap().split(',').count(), 1 + 2 * d);
        assert_eq!(io::parse_trajectory(&text, "t.csv").unwrap(), t);
        let demo = io::parse_demonstration(&text, "d.csv").unwrap();
        assert_eq!(demo.position_dim(), d);
        assert_eq!(demo.names(), names.as_slice());
    }
}

#[test]
fn two_d_data_lies_in_the_z_plane_of_the_scene() {
    use clamp_api::{PointBody, SignedDistance};
    let scene = io::parse_scene(
        "[[obstacle]]\nshape = \"sphere\"\nradius = 0.5\nposition = [1, 0, 0]\n",
        "room.toml",
    )
    .unwrap();
    let p = PointBody::point(&[1.0, 2.0]);
    assert_eq!(p, Vector3::new(1.0, 2.0, 0.0));
    assert!((scene.distance(&p) - 1.5).abs() < 1e-12);
}

#[test]
fn a_velocity_of_a_velocity_is_refused_not_dropped() {
    let (k, msg, loc) = demo_err("t,x,dx,ddx\n0,1,0,0\n1,2,0,0\n2,3,0,0\n3,4,0,0\n");
    assert_eq!(k, InputKind::InvalidValue);
    assert!(
        msg.contains("ddx") && msg.contains("accelerations"),
        "{msg}"
    );
    assert_eq!(
        loc,
        Location::Cell {
            line: 1,
            column: "ddx".into()
        }
    );
}

#[test]
fn prior_names_that_collide_in_a_header_and_empty_priors_are_refused() {
    let p = prior(3, 2);
    for names in [
        serde_json::json!(["x", "x", "z"]),
        serde_json::json!(["x", "dx", "z"]),
    ] {
        let mut v = io::prior_to_json(&p);
        v["names"] = names;
        let (k, msg, loc) = prior_err(&v.to_string());
        assert_eq!(k, InputKind::InvalidValue, "{msg}");
        assert_eq!(loc, Location::Field("names[1]".into()));
    }
    let mut v = io::prior_to_json(&p);
    v["transitions"] = serde_json::json!([]);
    v["times"] = serde_json::json!([0.0]);
    let (k, msg, _) = prior_err(&v.to_string());
    assert_eq!(k, InputKind::TooFewRows, "{msg}");
    assert!(msg.contains("no transition"), "{msg}");
}

#[test]
fn numbers_whose_squares_overflow_are_refused_where_read() {
    let (k, msg, loc) = demo_err("t,x\n0,0\n1,1e200\n2,2\n3,3\n");
    assert_eq!(k, InputKind::InvalidValue);
    assert!(msg.contains("1e200") && msg.contains("overflow"), "{msg}");
    assert_eq!(
        loc,
        Location::Cell {
            line: 3,
            column: "x".into()
        }
    );
    let (k, msg, _) =
        scene_err("[[obstacle]]\nshape = \"sphere\"\nradius = 1\nposition = [0, 1e300, 0]\n");
    assert_eq!(k, InputKind::InvalidValue);
    assert!(
        msg.contains("obstacle[1].position[1]") && msg.contains("overflow"),
        "{msg}"
    );
}
