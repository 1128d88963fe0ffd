//! Hostile numbers (issue 14): values whose squares overflow, time columns whose steps
//! under- or overflow, DTW on such demos. Every one is bad input naming the demo and the
//! column, never a panic or a numerical failure deep in a learner. The CSV reader
//! refuses numbers beyond ±1e150 itself; these demos are built in code, as a library
//! user (or a future reader) may build them, and the preprocessing must hold on its own.

use clamp_api::nalgebra::DMatrix;
use clamp_api::{io, Demonstration, InputKind, PriorLearner};
use clamp_prior::{preprocess, Align, BatchLearner, Preprocessing};

/// A demo from CSV-like text, parsed here without the reader's range check: header
/// `t,<names>[,d<names>]`, one row per sample.
fn parse(text: &str, origin: &str) -> Demonstration {
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let names: Vec<String> = header[1..]
        .iter()
        .filter(|n| !n.starts_with('d'))
        .cloned()
        .collect();
    let d = names.len();
    let n = rows.len();
    let column = |k: usize| DMatrix::from_fn(d, n, |r, c| rows[c][k + r]);
    let velocities = (header.len() == 1 + 2 * d).then(|| column(1 + d));
    let times = rows.iter().map(|r| r[0]).collect();
    Demonstration::new(origin, names, times, column(1), velocities).unwrap()
}

fn dtw() -> Preprocessing {
    Preprocessing {
        align: Align::Dtw,
        ..Default::default()
    }
}

/// The case: demos of different lengths, the second at 1e200, with DTW. It
/// panicked (index out of bounds in the DTW backtrack); now the square of 1e200 is
/// refused up front, naming the demo and the column.
#[test]
fn dtw_on_values_whose_squares_overflow_is_refused_naming_the_demo() {
    let a = parse("t,x\n0,0\n1,1\n2,2\n3,3\n", "a.csv");
    let b = parse(
        "t,x\n0,1e200\n1,2e200\n2,3e200\n3,4e200\n4,5e200\n",
        "b.csv",
    );
    for opts in [dtw(), Preprocessing::default()] {
        let e = preprocess(&[a.clone(), b.clone()], &opts).unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::InvalidValue), "{e}");
        let s = e.to_string();
        assert!(s.starts_with("b.csv: field `x`"), "{s}");
        assert!(s.contains("1e200") && s.contains("overflows"), "{s}");
    }
}

/// Coordinates near 1e300 made the batch learner fail with "the normal equations do not
/// factor even with a ridge of inf" (exit 1, no file named).
#[test]
fn coordinates_near_1e300_are_refused_before_learning() {
    let a = parse("t,x\n0,0\n1,1\n2,2\n3,3\n4,4\n", "a.csv");
    let b = parse(
        "t,x\n0,1e300\n1,1.1e300\n2,1.2e300\n3,1.3e300\n4,1.4e300\n",
        "big.csv",
    );
    let e = preprocess(&[a, b], &Preprocessing::default()).unwrap_err();
    assert!(e.is_bad_input());
    assert!(e.to_string().starts_with("big.csv: field `x`"), "{e}");
}

/// A given velocity column is checked like a position.
#[test]
fn given_velocities_are_checked_and_named() {
    let a = parse("t,x,dx\n0,0,1\n1,1,1\n2,2,1e250\n3,3,1\n", "v.csv");
    let e = preprocess(&[a], &Preprocessing::default()).unwrap_err();
    assert!(e.to_string().starts_with("v.csv: field `dx`"), "{e}");
}

/// Values whose squares fit one by one but whose sum over all demos overflows would make
/// every learner's scatter infinite: refused, naming the demo that tips it over.
#[test]
fn sums_of_squares_over_all_demos_are_bounded() {
    let big = "t,x\n0,1e147\n1,1e147\n2,1e147\n3,1e147\n";
    let demos: Vec<Demonstration> = (0..60).map(|k| parse(big, &format!("d{k}.csv"))).collect();
    let e = preprocess(&demos, &Preprocessing::default()).unwrap_err();
    let s = e.to_string();
    assert!(
        s.contains("field `x`") && s.contains("demos learned together"),
        "{s}"
    );
    // A few of them learn.
    let few = preprocess(&demos[..2], &Preprocessing::default()).unwrap();
    let learned = BatchLearner::default()
        .learn(&few, &vec![vec![1.0; 4]; 2])
        .unwrap();
    assert!(learned.prior.initial_mean()[0].is_finite());
}

/// Times near 1e300 blamed `states[0][3]`, a derived velocity; now the time column of
/// the demo is named.
#[test]
fn time_spans_whose_squares_overflow_name_the_time_column() {
    let a = parse("t,x\n0,0\n1e300,1\n2e300,2\n3e300,3\n4e300,4\n", "bigt.csv");
    let b = parse("t,x\n0,0\n1,1\n2,2\n3,3\n4,4\n", "c.csv");
    for demos in [vec![a.clone(), b.clone()], vec![b, a]] {
        let e = preprocess(&demos, &Preprocessing::default()).unwrap_err();
        assert_eq!(e.input_kind(), Some(InputKind::InvalidValue));
        let s = e.to_string();
        assert!(s.starts_with("bigt.csv: field `t`"), "{s}");
        assert!(s.contains("span"), "{s}");
    }
    // Tiny steps pass the CSV reader: the preprocessing refuses them.
    let tiny = io::parse_demonstration("t,x\n0,0\n1e-170,1\n1,2\n2,3\n", "tiny.csv").unwrap();
    let e = preprocess(&[tiny], &Preprocessing::default()).unwrap_err();
    assert!(e.to_string().starts_with("tiny.csv: field `t`"), "{e}");
    assert!(e.to_string().contains("time step"), "{e}");
}

/// Steps that are fine on their own but make spline velocities overflow are refused
/// naming the velocity column.
#[test]
fn derived_velocities_that_overflow_are_named() {
    let a = parse(
        "t,x\n0,0\n1e-150,1e147\n2e-150,0\n3e-150,1e147\n",
        "steep.csv",
    );
    let e = preprocess(&[a], &Preprocessing::default()).unwrap_err();
    let s = e.to_string();
    assert!(s.starts_with("steep.csv: field `dx`"), "{s}");
    assert!(s.contains("after preprocessing"), "{s}");
}

/// Learners called directly (without the preprocessing) refuse weights outside [0, 1]
/// and states whose squares overflow; the incremental learner also refuses a demo that
/// would make its running sums of squares overflow.
#[test]
fn learners_refuse_what_preprocessing_would_have() {
    use clamp_api::nalgebra::DMatrix;
    use clamp_api::Trajectory;
    use clamp_prior::{IncrementalLearnerPlugin, IncrementalParams};
    let times: Vec<f64> = (0..4).map(|i| i as f64).collect();
    let traj = |v: f64| {
        Trajectory::new(
            vec!["x".into()],
            times.clone(),
            DMatrix::from_element(2, 4, v),
        )
        .unwrap()
    };
    let e = BatchLearner::default()
        .learn(&[traj(1.0)], &[vec![1.0, 2.0, 1.0, 1.0]])
        .unwrap_err();
    assert!(e.to_string().contains("weights[0][1]"), "{e}");
    let e = BatchLearner::default()
        .learn(&[traj(1e155)], &[vec![1.0; 4]])
        .unwrap_err();
    assert!(
        e.to_string().starts_with("demonstrations[0]: field `x`"),
        "{e}"
    );
    // α = β = 1: with the default α = 1e10, `α‖x̃‖²` of such values overflows V, and the
    // learner refuses the first demo (`incremental_refuses_what_overflows_its_state`).
    let plugin = IncrementalLearnerPlugin::new(IncrementalParams {
        alpha: 1.0,
        beta: 1.0,
        ..IncrementalParams::default()
    });
    let mut l = plugin.incremental().unwrap();
    // At rest there: with positions and velocities both near 1e147 every step's data lie
    // on one line at that scale, the mean `P R⁻¹` rounds to NaN (`R`'s condition number
    // is ~1e295) and such a demo is refused for that
    // (`a_demo_whose_mean_overflows_is_refused_or_its_state_reads_back`).
    let mut big = traj(THIRD_OF_THE_LIMIT);
    let mut at_rest = big.states().clone();
    at_rest.row_mut(1).fill(0.0);
    big = Trajectory::new(vec!["x".into()], times.clone(), at_rest).unwrap();
    for _ in 0..3 {
        l.assimilate(&big, &[1.0; 4]).unwrap();
    }
    let e = l.assimilate(&big, &[1.0; 4]).unwrap_err();
    assert!(e.to_string().contains("learned together"), "{e}");
    assert_eq!(l.count(), 3);
}

/// A value whose 4 states per demo sum to between a quarter and a third of the learners'
/// limit of sums of squares: three demos fit, a fourth does not.
const THIRD_OF_THE_LIMIT: f64 = 3.5e147;

/// Other gaps found on the way: a band radius of `usize::MAX` overflowed the band's
/// limits; a variance floor whose product with the data variance overflows made every
/// Q infinite ("the learner produced an invalid prior"); a single-state demo or a state
/// of zero steps can never give a prior without transitions.
#[test]
fn other_gaps_are_closed() {
    use clamp_api::nalgebra::DMatrix;
    use clamp_api::Trajectory;
    use clamp_prior::{BatchParams, Floor, IncrementalLearnerPlugin};
    let a = parse("t,x\n0,0\n1,1\n2,2\n3,3\n", "a.csv");
    let b = parse("t,x\n0,0\n1,1\n2,3\n3,4\n4,4\n", "b.csv");
    let opts = Preprocessing {
        align: Align::Dtw,
        band: Some(usize::MAX),
        ..Default::default()
    };
    assert!(preprocess(&[a.clone(), b], &opts).is_ok());

    let times: Vec<f64> = (0..4).map(|i| i as f64).collect();
    let big = Trajectory::new(
        vec!["x".into()],
        times.clone(),
        DMatrix::from_fn(2, 4, |r, c| (r + c) as f64 * 1e100),
    )
    .unwrap();
    let learner = BatchLearner::new(BatchParams {
        floor: Floor {
            relative: 1e150,
            absolute: 0.0,
        },
        ..Default::default()
    });
    let e = learner.learn(&[big], &[vec![1.0; 4]]).unwrap_err();
    assert!(e.is_bad_input(), "{e}");
    assert!(e.to_string().contains("variance_floor"), "{e}");

    let one = Trajectory::new(vec!["x".into()], vec![0.0], DMatrix::zeros(2, 1)).unwrap();
    for learner in [
        Box::new(BatchLearner::default()) as Box<dyn PriorLearner>,
        Box::new(IncrementalLearnerPlugin::default()),
    ] {
        let e = learner
            .learn(std::slice::from_ref(&one), &[vec![1.0]])
            .unwrap_err();
        assert!(e.to_string().contains("at least 2 states"), "{e}");
    }
    let plugin = IncrementalLearnerPlugin::default();
    let mut l = plugin.incremental().unwrap();
    let demos = preprocess(&[a], &Preprocessing::default()).unwrap();
    l.assimilate(&demos[0], &[1.0; 4]).unwrap();
    let mut s = l.state();
    s["posterior"]["times"] = serde_json::json!([0.0]);
    s["posterior"]["steps"] = serde_json::json!([]);
    let e = plugin.resume(&s, "s.json").unwrap().err().unwrap();
    assert!(
        e.to_string().starts_with("s.json: field `posterior`"),
        "{e}"
    );
}

/// A prior whose rollout blows up (Φ far above 1) is refused where it is learned, and
/// `check_rollout` finds both kinds of blow-up: of the mean, and of the covariance alone
/// (a zero mean, which Φ keeps at zero). Fuzz finding artifacts-found/learn_reproduce/
/// beyond-1e150-states: `α = 1e150` learned such a prior and its reproduction went to
/// 7.6e155.
#[test]
fn unstable_priors_are_refused() {
    use clamp_api::nalgebra::DVector;
    use clamp_api::{GaussMarkovPrior, Transition};
    use clamp_prior::{check_rollout, IncrementalLearnerPlugin, IncrementalParams};
    let prior = |phi: f64, mean: f64| {
        let t = Transition {
            phi: DMatrix::identity(2, 2) * phi,
            u: DVector::zeros(2),
            q: DMatrix::identity(2, 2),
        };
        GaussMarkovPrior::new(
            "p",
            vec!["x".into()],
            (0..6).map(|i| i as f64).collect(),
            DVector::from_element(2, mean),
            DMatrix::identity(2, 2),
            vec![t; 5],
        )
        .unwrap()
    };
    assert!(check_rollout(&prior(0.9, 1.0)).is_ok());
    assert!(check_rollout(&prior(1e10, 1.0)).is_ok());
    let e = check_rollout(&prior(1e40, 1.0)).unwrap_err().to_string();
    assert!(
        e.contains("unstable") && e.contains("a mean of") && e.contains("state 4"),
        "{e}"
    );
    let e = check_rollout(&prior(1e40, 0.0)).unwrap_err().to_string();
    assert!(e.contains("a variance of") && e.contains("state 4"), "{e}");

    let d = parse(
        "t,x,dx\n-13.875,15.0,1000000.0\n999986.125,1000000.0,1000000.0\n\
         1999986.125,1000000.0,1000000.0\n2999986.125,1000000.0,1000000.0\n\
         3999986.125,1000000.0,2.2250738585072014e-308\n",
        "demo.csv",
    );
    let opts = Preprocessing {
        align: Align::Dtw,
        velocity: clamp_prior::VelocitySource::Given,
        steps: Some(9),
        band: Some(6),
        ..Default::default()
    };
    let traj = preprocess(&[d], &opts).unwrap();
    let plugin = IncrementalLearnerPlugin::new(IncrementalParams {
        alpha: 1e150,
        floor: clamp_prior::Floor {
            relative: 11.5,
            absolute: 0.0,
        },
        ..IncrementalParams::paper()
    });
    let e = plugin
        .learn(&traj, &[vec![1.0; 10]])
        .unwrap_err()
        .to_string();
    assert!(e.contains("unstable"), "{e}");
}

/// A demo whose learned mean `M = P R⁻¹` overflows although `P` and `L` are finite (one
/// sample at −3.2e134 among values near 0.4, `incremental:structure=full,alpha=0.435`: the
/// fuzzer's `learn_reproduce` input of 2026-12-17, whose state had `m` written as `null`)
/// is refused naming the demo, or its state reads back.
#[test]
fn a_demo_whose_mean_overflows_is_refused_or_its_state_reads_back() {
    use clamp_prior::{IncrementalLearnerPlugin, IncrementalParams, Structure};
    let d = parse(
        "t,x\n0.01,0.43529411764705883\n0.44529411764705884,0.43529411764705883\n\
         0.8805882352941177,0.43529411764705883\n1.3158823529411765,0.27058823529411763\n\
         1.586470588235294,0.27058823529411763\n1.8570588235294117,-3.1638862116397002e134\n\
         2.1276470588235292,0.27058823529411763\n2.562941176470588,0.43529411764705883\n",
        "demo.csv",
    );
    let opts = Preprocessing {
        velocity: clamp_prior::VelocitySource::Smooth,
        steps: Some(9),
        ..Default::default()
    };
    let traj = preprocess(&[d], &opts).unwrap();
    let plugin = IncrementalLearnerPlugin::new(IncrementalParams {
        alpha: 0.43529411764705883,
        structure: Structure::Full,
        floor: clamp_prior::Floor {
            relative: 0.43529411764705883,
            absolute: 0.0,
        },
        ..IncrementalParams::default()
    });
    let mut inc = plugin.incremental().unwrap();
    match inc.assimilate(&traj[0], &[1.0; 10]) {
        Err(e) => assert!(e.is_bad_input() && e.to_string().contains("m["), "{e}"),
        Ok(()) => {
            let state = inc.state();
            let back = clamp_prior::state::from_json(&state, "state.json");
            assert!(back.is_ok(), "{:?}", back.err());
        }
    }
}
