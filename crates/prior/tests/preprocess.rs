//! Preprocessing: files used bit for bit when asked, spline velocities, resampling, DTW.

use clamp_api::nalgebra::DMatrix;
use clamp_api::{io, Demonstration, InputKind};
use clamp_prior::{preprocess, Align, Preprocessing, VelocitySource};

fn demo(
    src: &str,
    times: &[f64],
    f: impl Fn(f64) -> f64,
    df: Option<&dyn Fn(f64) -> f64>,
) -> Demonstration {
    let n = times.len();
    let pos = DMatrix::from_fn(1, n, |_, i| f(times[i]));
    let vel = df.map(|g| DMatrix::from_fn(1, n, |_, i| g(times[i])));
    Demonstration::new(src, vec!["x".into()], times.to_vec(), pos, vel).unwrap()
}

#[test]
fn align_none_velocity_given_uses_the_file_numbers_bit_for_bit() {
    let text_a = "t,x,y,dx,dy\n0,0.1,0.30000000000000004,1e-17,3\n0.5,0.7,0.2,2.5,-1\n1,1.3,0.1,0.3333333333333333,5\n1.5,1.9,0,1,1\n";
    let text_b = "t,x,y,dx,dy\n0,0.2,0.4,1,1\n0.6,0.8,0.3,2,2\n1.1,1.4,0.123456789012345678,3,3\n2,2.0,0.1,4,4\n";
    let a = io::parse_demonstration(text_a, "a.csv").unwrap();
    let b = io::parse_demonstration(text_b, "b.csv").unwrap();
    let opts = Preprocessing {
        align: Align::None,
        velocity: VelocitySource::Given,
        steps: None,
        band: None,
    };
    let out = preprocess(&[a.clone(), b.clone()], &opts).unwrap();
    for (t, d) in out.iter().zip([&a, &b]) {
        for i in 0..d.len() {
            for j in 0..2 {
                assert_eq!(t.state(i)[j].to_bits(), d.positions()[(j, i)].to_bits());
                assert_eq!(
                    t.state(i)[2 + j].to_bits(),
                    d.velocities().unwrap()[(j, i)].to_bits()
                );
            }
        }
        assert_eq!(t.times(), a.times());
    }
}

#[test]
fn given_without_columns_is_an_error_naming_the_file() {
    let t = [0.0, 1.0, 2.0, 3.0];
    let d = demo("nov.csv", &t, |t| t, None);
    let opts = Preprocessing {
        velocity: VelocitySource::Given,
        ..Default::default()
    };
    let e = preprocess(&[d], &opts).unwrap_err();
    assert_eq!(e.input_kind(), Some(InputKind::MissingField));
    assert!(e.to_string().starts_with("nov.csv"), "{e}");
}

#[test]
fn spline_velocities_and_resampling_are_exact_on_cubics() {
    let f = |t: f64| 0.3 - t + 0.7 * t * t - 0.2 * t * t * t;
    let df = |t: f64| -1.0 + 1.4 * t - 0.6 * t * t;
    let times = [0.0, 0.2, 0.5, 0.9, 1.0, 1.6, 2.0];
    let d = demo("c.csv", &times, f, None);
    let opts = Preprocessing {
        velocity: VelocitySource::Spline,
        steps: Some(13),
        ..Default::default()
    };
    let out = preprocess(&[d], &opts).unwrap();
    assert_eq!(out[0].len(), 14);
    for (i, &t) in out[0].times().iter().enumerate() {
        assert!((out[0].state(i)[0] - f(t)).abs() < 1e-12);
        assert!((out[0].state(i)[1] - df(t)).abs() < 1e-12);
    }
    assert_eq!(*out[0].times().last().unwrap(), 2.0);
}

#[test]
fn demos_of_other_lengths_are_mapped_onto_the_reference_span() {
    // b is a twice slower copy of a: on a's grid it has a's positions and velocities.
    let ta: Vec<f64> = (0..11).map(|i| i as f64 * 0.1).collect();
    let tb: Vec<f64> = (0..31).map(|i| i as f64 * 2.0 / 30.0).collect();
    let f = |t: f64| t * t * (3.0 - 2.0 * t);
    let df = |t: f64| 6.0 * t * (1.0 - t);
    let a = demo("a.csv", &ta, f, Some(&df));
    let b = demo(
        "b.csv",
        &tb,
        |t| f(t / 2.0),
        Some(&|t: f64| df(t / 2.0) / 2.0),
    );
    let out = preprocess(&[a, b], &Preprocessing::default()).unwrap();
    assert_eq!(out[1].times(), &ta[..]);
    for (i, &t) in ta.iter().enumerate() {
        assert!((out[1].state(i)[0] - f(t)).abs() < 1e-12);
        assert!((out[1].state(i)[1] - df(t)).abs() < 1e-12);
    }
}

#[test]
fn dtw_aligns_a_demo_that_dwells() {
    // b follows a's path but waits at the start: the same phase lands on the same step.
    let ta: Vec<f64> = (0..41).map(|i| i as f64 * 0.05).collect();
    let f = |t: f64| (t * 1.5).sin();
    let a = demo("a.csv", &ta, f, None);
    let tb: Vec<f64> = (0..61).map(|i| i as f64 * 0.05).collect();
    let b = demo("b.csv", &tb, |t| f((t - 1.0).max(0.0)), None);
    let none = preprocess(&[a.clone(), b.clone()], &Preprocessing::default()).unwrap();
    let opts = Preprocessing {
        align: Align::Dtw,
        band: Some(30),
        ..Default::default()
    };
    let dtw = preprocess(&[a, b], &opts).unwrap();
    let err = |p: &[clamp_api::Trajectory]| {
        (0..41)
            .map(|i| (p[1].state(i)[0] - p[0].state(i)[0]).abs())
            .fold(0.0, f64::max)
    };
    assert!(
        err(&dtw) < 0.1 && err(&none) > 0.3,
        "{} {}",
        err(&dtw),
        err(&none)
    );
    assert_eq!(dtw[1].state(0)[0], 0.0);
    assert_eq!(dtw[1].state(40)[0], f(2.0));
}

#[test]
fn zero_steps_and_mismatched_coordinates_are_refused() {
    let t = [0.0, 1.0, 2.0, 3.0];
    let d = demo("a.csv", &t, |t| t, None);
    let opts = Preprocessing {
        steps: Some(0),
        ..Default::default()
    };
    assert_eq!(
        preprocess(std::slice::from_ref(&d), &opts)
            .unwrap_err()
            .input_kind(),
        Some(InputKind::InvalidValue)
    );
    let other = Demonstration::new(
        "b.csv",
        vec!["y".into()],
        t.to_vec(),
        DMatrix::zeros(1, 4),
        None,
    )
    .unwrap();
    let e = preprocess(&[d, other], &Preprocessing::default()).unwrap_err();
    assert!(e.to_string().starts_with("b.csv"), "{e}");
}
