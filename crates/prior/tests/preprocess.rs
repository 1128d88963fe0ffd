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
        duration: clamp_prior::Duration::First,
        ..Default::default()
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
    let first = Preprocessing {
        duration: clamp_prior::Duration::First,
        ..Default::default()
    };
    let out = preprocess(&[a, b], &first).unwrap();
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

/// A reach of 0.4 m between two rests of 0.6 s, sampled at 50 Hz with 2 mm of white noise.
fn resting_demo(seed: u64) -> Demonstration {
    use rand::{Rng, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    let times: Vec<f64> = (0..150).map(|i| i as f64 * 0.02).collect();
    let reach = |t: f64| {
        let tau = ((t - 0.6) / 1.8).clamp(0.0, 1.0);
        0.4 * tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau)
    };
    let pos = DMatrix::from_fn(1, times.len(), |_, i| {
        reach(times[i]) + 0.002 * rng.random_range(-1.0..1.0) * 3f64.sqrt()
    });
    Demonstration::new("rest.csv", vec!["x".into()], times, pos, None).unwrap()
}

#[test]
fn smoothed_velocities_keep_a_noisy_demo_at_rest_where_it_rests() {
    let demo = resting_demo(4);
    let spline = clamp_prior::with_velocities(&demo, VelocitySource::Spline).unwrap();
    let smooth = clamp_prior::with_velocities(&demo, VelocitySource::Smooth).unwrap();
    let at_rest = |t: &clamp_api::Trajectory| {
        (0..150)
            .filter(|&i| t.times()[i] < 0.5 || t.times()[i] > 2.5)
            .map(|i| t.velocity(i)[0].abs())
            .fold(0.0, f64::max)
    };
    let (vs, vm) = (at_rest(&spline), at_rest(&smooth));
    assert!(vs > 0.15, "the spline follows the noise: {vs}");
    assert!(
        vm < 0.3 * vs && vm < 0.05,
        "smoothed {vm} against spline {vs}"
    );
    // In the middle of the reach it keeps the speed: peak 0.4 · 1.875 / 1.8 m/s.
    let peak = (0..150).map(|i| smooth.velocity(i)[0]).fold(0.0, f64::max);
    assert!((peak - 0.4 * 1.875 / 1.8).abs() < 0.03, "peak {peak}");
}

#[test]
fn demos_are_mapped_onto_the_mean_or_a_chosen_duration() {
    // x = v t over 2 s and over 4 s, 21 samples each: on a 3-s grid both keep their path
    // and their velocity is v · T_k / 3.
    let line = |src: &str, span: f64, v: f64| {
        let times: Vec<f64> = (0..21).map(|i| span * i as f64 / 20.0).collect();
        demo(src, &times, |t| v * t, Some(&|_| v))
    };
    let demos = [line("a.csv", 2.0, 1.0), line("b.csv", 4.0, 0.5)];
    for (duration, span) in [
        (clamp_prior::Duration::Mean, 3.0),
        (clamp_prior::Duration::Seconds(5.0), 5.0),
    ] {
        let opts = Preprocessing {
            velocity: VelocitySource::Given,
            duration,
            ..Default::default()
        };
        let out = preprocess(&demos, &opts).unwrap();
        for (t, (k_span, v)) in out.iter().zip([(2.0, 1.0), (4.0, 0.5)]) {
            assert!((t.duration() - span).abs() < 1e-12);
            for i in 0..t.len() {
                let tau = t.times()[i] / span;
                assert!((t.position(i)[0] - 2.0 * tau).abs() < 1e-12);
                assert!((t.velocity(i)[0] - v * k_span / span).abs() < 1e-12);
            }
        }
    }
    // The default is the mean; `first` keeps the first demo's duration and its samples as
    // they are.
    assert_eq!(
        Preprocessing::default().duration,
        clamp_prior::Duration::Mean
    );
    let first = Preprocessing {
        velocity: VelocitySource::Given,
        duration: clamp_prior::Duration::First,
        ..Default::default()
    };
    let out = preprocess(&demos, &first).unwrap();
    assert_eq!(out[0].times(), demos[0].times());
    assert_eq!(
        out[0].states(),
        preprocess(&demos[..1], &first).unwrap()[0].states()
    );
}

#[test]
fn demos_of_one_duration_keep_their_samples_under_the_mean() {
    // Three demos of 2.7 s (a span whose mean of three could round): the mean grid is the
    // first demo's own samples, and given velocities reach the learner bit for bit.
    let times: Vec<f64> = (0..28).map(|i| 0.1 * i as f64).collect();
    let demos: Vec<_> = (0..3)
        .map(|k| {
            let v = 0.3 + 0.1 * k as f64;
            demo(
                &format!("{k}.csv"),
                &times,
                |t| v * t * t,
                Some(&|t| 2.0 * v * t),
            )
        })
        .collect();
    let opts = Preprocessing {
        velocity: VelocitySource::Given,
        ..Default::default()
    };
    let out = preprocess(&demos, &opts).unwrap();
    for (t, d) in out.iter().zip(&demos) {
        assert_eq!(t.times(), &times[..]);
        for i in 0..t.len() {
            assert_eq!(t.position(i)[0], d.positions()[(0, i)]);
            assert_eq!(t.velocity(i)[0], d.velocities().unwrap()[(0, i)]);
        }
    }
}

#[test]
fn the_duration_reads_from_words_and_toml() {
    use clamp_prior::Duration;
    assert_eq!(
        Duration::parse("mean", "--duration").unwrap(),
        Duration::Mean
    );
    assert_eq!(
        Duration::parse("2.5", "--duration").unwrap(),
        Duration::Seconds(2.5)
    );
    for bad in ["fast", "0", "-1", "inf", "nan"] {
        let e = Duration::parse(bad, "--duration").unwrap_err().to_string();
        assert!(
            e.contains("--duration") && e.contains("expected first, mean"),
            "{e}"
        );
    }
    let t: Preprocessing =
        toml::from_str("duration = 3\nvelocity = \"smooth\"\nsmooth_window = 0.1").unwrap();
    assert_eq!(t.duration, Duration::Seconds(3.0));
    assert_eq!(t.smooth_window, Some(0.1));
    let t: Preprocessing = toml::from_str("duration = \"mean\"").unwrap();
    assert_eq!(t.duration, Duration::Mean);
    let e = toml::from_str::<Preprocessing>("duration = \"soon\"")
        .unwrap_err()
        .to_string();
    assert!(e.contains("expected first, mean"), "{e}");
    // A duration built in code is checked as a parsed one is.
    let times: Vec<f64> = (0..5).map(|i| 0.25 * i as f64).collect();
    let d = demo("a.csv", &times, |t| t, None);
    for bad in [-1.0, 0.0, f64::NAN, f64::INFINITY, 1e-320] {
        let opts = Preprocessing {
            duration: Duration::Seconds(bad),
            ..Default::default()
        };
        let e = preprocess(std::slice::from_ref(&d), &opts)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("duration") && e.contains("expected first, mean"),
            "{e}"
        );
    }
    // A duration whose steps round away next to the start time (the fuzzer's
    // `learn_reproduce` input of 2026-12-17: 4.3e-305 s from t = 0.01 s in 13 steps, then
    // NaN warp times) is refused naming it, aligned or not.
    let late: Vec<f64> = (0..6).map(|i| 0.01 + 0.4353 * i as f64).collect();
    let d = demo("late.csv", &late, |t| t, None);
    for (align, steps) in [(Align::Dtw, Some(13)), (Align::None, None)] {
        let opts = Preprocessing {
            align,
            steps,
            velocity: VelocitySource::Smooth,
            duration: Duration::Seconds(4.3095857821427146e-305),
            ..Default::default()
        };
        let e = preprocess(std::slice::from_ref(&d), &opts)
            .unwrap_err()
            .to_string();
        assert!(e.contains("duration") && e.contains("resolves"), "{e}");
    }
}
