//! The memory budget (issue 14): a grid of many steps, a demo of 300 columns, a DTW of
//! two long demos and a learner's prior or posterior larger than the budget are refused
//! before anything is allocated, naming the flag or the file. The budget is
//! process-wide, so every test of this file sets the same small one (64 MiB).

use clamp_api::budget;
use clamp_api::nalgebra::DMatrix;
use clamp_api::{Demonstration, InputKind, PriorLearner, Trajectory};
use clamp_prior::{preprocess, Align, BatchLearner, IncrementalLearnerPlugin, Preprocessing};

const LIMIT: u64 = 64 << 20;

fn demo(src: &str, d: usize, n: usize) -> Demonstration {
    let names = (0..d).map(|k| format!("x{k}")).collect();
    let times = (0..n).map(|i| i as f64 * 0.01).collect();
    let pos = DMatrix::from_fn(d, n, |r, c| (r + c) as f64 * 1e-3);
    Demonstration::new(src, names, times, pos, None).unwrap()
}

fn refused(e: clamp_api::Error) -> String {
    assert_eq!(e.input_kind(), Some(InputKind::InvalidSize), "{e}");
    let s = e.to_string();
    assert!(s.contains("--memory-gb"), "{s}");
    s
}

/// `--steps 1000000` took 7.8 GB: the grid and the prior on it are counted first.
#[test]
fn a_grid_of_too_many_steps_is_refused_naming_steps() {
    budget::set_limit_bytes(LIMIT);
    let demos = [demo("a.csv", 3, 10), demo("b.csv", 3, 12)];
    let opts = Preprocessing {
        steps: Some(1_000_000),
        ..Default::default()
    };
    let s = refused(preprocess(&demos, &opts).unwrap_err());
    assert!(s.starts_with("preprocessing: field `steps`"), "{s}");
    assert!(s.contains("steps = 1000000"), "{s}");
    let fine = Preprocessing {
        steps: Some(1000),
        ..Default::default()
    };
    assert!(preprocess(&demos, &fine).is_ok());
}

/// A 784 KB CSV of 300 columns took 11 GB: 600 × 600 blocks per step.
#[test]
fn a_demo_of_300_columns_is_refused_naming_the_file() {
    budget::set_limit_bytes(LIMIT);
    let demos = [demo("wide.csv", 300, 40)];
    let s = refused(preprocess(&demos, &Preprocessing::default()).unwrap_err());
    assert!(s.starts_with("wide.csv"), "{s}");
    assert!(
        s.contains("300 coordinates") && s.contains("600×600"),
        "{s}"
    );
}

#[test]
fn a_dtw_of_two_long_demos_is_refused_naming_the_demo() {
    budget::set_limit_bytes(LIMIT);
    let demos = [demo("ref.csv", 1, 9000), demo("long.csv", 1, 9000)];
    let opts = Preprocessing {
        align: Align::Dtw,
        ..Default::default()
    };
    let s = refused(preprocess(&demos, &opts).unwrap_err());
    assert!(s.starts_with("long.csv") && s.contains("DTW"), "{s}");
    let banded = Preprocessing {
        band: Some(50),
        ..opts
    };
    assert!(preprocess(&demos, &banded).is_ok());
}

/// Learners called directly check the prior (and the incremental posterior) they would
/// make.
#[test]
fn learners_refuse_a_prior_above_the_budget() {
    budget::set_limit_bytes(LIMIT);
    let d = 200;
    let n = 40;
    let traj = Trajectory::new(
        (0..d).map(|k| format!("x{k}")).collect(),
        (0..n).map(|i| i as f64).collect(),
        DMatrix::zeros(2 * d, n),
    )
    .unwrap();
    let w = vec![vec![1.0; n]];
    let s = refused(
        BatchLearner::default()
            .learn(std::slice::from_ref(&traj), &w)
            .unwrap_err(),
    );
    assert!(
        s.starts_with("demonstrations") && s.contains("400×400"),
        "{s}"
    );
    let s = refused(
        IncrementalLearnerPlugin::default()
            .learn(std::slice::from_ref(&traj), &w)
            .unwrap_err(),
    );
    assert!(s.contains("prior of 39 steps"), "{s}");
}

/// The full structure's posterior (`L`, `P`, `V` of 81 × 81 per step, twice) is about
/// three times its prior: the prior fits, the posterior does not.
#[test]
fn the_incremental_posterior_is_counted_too() {
    use clamp_prior::{IncrementalParams, Structure};
    budget::set_limit_bytes(LIMIT);
    let (d, n) = (40, 40);
    let traj = Trajectory::new(
        (0..d).map(|k| format!("x{k}")).collect(),
        (0..n).map(|i| i as f64).collect(),
        DMatrix::zeros(2 * d, n),
    )
    .unwrap();
    let plugin = IncrementalLearnerPlugin::new(IncrementalParams {
        structure: Structure::Full,
        ..Default::default()
    });
    let s = refused(plugin.learn(&[traj], &[vec![1.0; n]]).unwrap_err());
    assert!(s.contains("incremental posterior of 39 steps"), "{s}");
}
