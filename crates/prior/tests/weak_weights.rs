//! The weak-weight fallback: a step whose weights sum to less than `min_weight` is learned
//! with uniform weights, exactly as if all its weights were zero; just above, the weighted
//! fit is used. Batch and incremental agree, and the state carries the parameter.

mod support;

use clamp_api::{GaussMarkovPrior, Learned, PriorLearner};
use clamp_prior::report::what;
use clamp_prior::{
    BatchLearner, BatchParams, Floor, IncrementalLearnerPlugin, IncrementalParams, Structure,
};
use support::*;

const TINY: Floor = Floor {
    relative: 1e-30,
    absolute: 0.0,
};

fn learners(min_weight: f64) -> Vec<(String, Box<dyn PriorLearner>)> {
    let mut v: Vec<(String, Box<dyn PriorLearner>)> = vec![];
    for structure in [Structure::Full, Structure::PerAxis] {
        v.push((
            format!("batch {structure:?}"),
            Box::new(BatchLearner::new(BatchParams {
                structure,
                lambda: 1e-12,
                min_weight,
                ..BatchParams::paper()
            })),
        ));
        v.push((
            format!("incremental {structure:?}"),
            Box::new(IncrementalLearnerPlugin::new(IncrementalParams {
                structure,
                min_weight,
                ..IncrementalParams::paper()
            })),
        ));
    }
    v
}

fn has(l: &Learned, step: Option<usize>, kind: &str) -> bool {
    l.report
        .regularisations
        .iter()
        .any(|r| r.step == step && r.what == kind)
}

fn same_step(a: &GaussMarkovPrior, b: &GaussMarkovPrior, i: usize) -> bool {
    let (ta, tb) = (&a.transitions()[i], &b.transitions()[i]);
    ta.phi == tb.phi && ta.u == tb.u && ta.q == tb.q
}

fn with_step(w: &[Vec<f64>], i: usize, f: impl Fn(usize) -> f64) -> Vec<Vec<f64>> {
    let mut w = w.to_vec();
    for (k, wk) in w.iter_mut().enumerate() {
        wk[i] = f(k);
    }
    w
}

#[test]
fn tiny_weights_give_the_all_zero_prior() {
    let (k, n) = (6, 9);
    let demos = random_demos(k, 2, n, 31);
    let base = random_weights(k, n, 32);
    // Step 4 and the first state: 1e-100 against exactly 0.
    let tiny = with_step(&with_step(&base, 4, |_| 1e-100), 0, |_| 1e-100);
    let zero = with_step(&with_step(&base, 4, |_| 0.0), 0, |_| 0.0);
    for (name, l) in learners(1e-6) {
        let a = l.learn(&demos, &tiny).unwrap();
        let b = l.learn(&demos, &zero).unwrap();
        assert_spd(&a.prior);
        for i in 0..n - 1 {
            assert!(same_step(&a.prior, &b.prior, i), "{name} step {i}");
        }
        assert_eq!(a.prior.initial_mean(), b.prior.initial_mean(), "{name}");
        assert_eq!(a.prior.initial_cov(), b.prior.initial_cov(), "{name}");
        assert!(has(&a, Some(4), what::WEAK), "{name}: {:?}", a.report);
        assert!(has(&a, None, what::WEAK), "{name}: {:?}", a.report);
        assert!(has(&b, Some(4), what::UNIFORM), "{name}: {:?}", b.report);
        assert!(!has(&a, Some(3), what::WEAK), "{name}");
    }
    // min_weight = 0 keeps the old behaviour: 1e-100 is a real (ridge-dominated) fit.
    for (name, l) in learners(0.0) {
        let a = l.learn(&demos, &tiny).unwrap();
        let b = l.learn(&demos, &zero).unwrap();
        assert!(!same_step(&a.prior, &b.prior, 4), "{name}");
        assert!(!has(&a, Some(4), what::WEAK), "{name}");
        assert!(a.prior.transitions()[4].phi.amax() < 1e-6, "{name}");
    }
}

#[test]
fn a_sum_just_above_min_weight_uses_the_weighted_fit() {
    let (k, n) = (8, 6);
    let demos = random_demos(k, 2, n, 41);
    let base = random_weights(k, n, 42);
    let rel_w: Vec<f64> = (0..k).map(|j| base[j][2]).collect();
    let total: f64 = rel_w.iter().sum();
    let scaled = |sum: f64| with_step(&base, 2, |j| rel_w[j] * sum / total);
    let (above, below) = (scaled(1.01e-6), scaled(0.99e-6));
    let zero = with_step(&base, 2, |_| 0.0);
    let big = scaled(1.0);
    for (name, l) in learners(1e-6) {
        let unforced = &learners(0.0)
            .into_iter()
            .find(|(n2, _)| *n2 == name)
            .unwrap()
            .1;
        let a = l.learn(&demos, &above).unwrap();
        assert!(!has(&a, Some(2), what::WEAK), "{name}: {:?}", a.report);
        assert!(same_step(
            &a.prior,
            &unforced.learn(&demos, &above).unwrap().prior,
            2
        ));
        // The weighted fit: nearly the one with the weights scaled up (the ridge is
        // small next to Σw = 1e-6), far from the uniform one.
        let b = l.learn(&demos, &big).unwrap();
        let u = l.learn(&demos, &zero).unwrap();
        let (ta, tb, tu) = (
            &a.prior.transitions()[2],
            &b.prior.transitions()[2],
            &u.prior.transitions()[2],
        );
        assert!(
            rel(&ta.phi, &tb.phi) < 1e-2,
            "{name}: {:e}",
            rel(&ta.phi, &tb.phi)
        );
        assert!(
            rel(&tu.phi, &tb.phi) > 10.0 * rel(&ta.phi, &tb.phi),
            "{name}"
        );
        // Just below: uniform, as with zeros.
        let c = l.learn(&demos, &below).unwrap();
        assert!(has(&c, Some(2), what::WEAK), "{name}");
        assert!(same_step(
            &c.prior,
            &l.learn(&demos, &zero).unwrap().prior,
            2
        ));
    }
}

#[test]
fn batch_and_incremental_agree_with_the_fallback() {
    let (k, d, n) = (9, 2, 7);
    let demos = random_demos(k, d, n, 51);
    let mut w = random_weights(k, n, 52);
    w = with_step(&w, 3, |_| 1e-90);
    w = with_step(&w, 5, |j| if j == 0 { 3e-7 } else { 0.0 });
    for structure in [Structure::Full, Structure::PerAxis] {
        let alpha = 1e8;
        let inc = IncrementalLearnerPlugin::new(IncrementalParams {
            alpha,
            structure,
            floor: TINY,
            ..IncrementalParams::paper()
        })
        .learn(&demos, &w)
        .unwrap();
        let bat = BatchLearner::new(BatchParams {
            lambda: 1.0 / alpha,
            structure,
            ridge_on_bias: true,
            ridge_relative: false,
            floor: TINY,
            ..BatchParams::paper()
        })
        .learn(&demos, &w)
        .unwrap();
        for (i, (a, b)) in inc
            .prior
            .transitions()
            .iter()
            .zip(bat.prior.transitions())
            .enumerate()
        {
            assert!(rel(&a.phi, &b.phi) < 1e-9, "{i}: {:e}", rel(&a.phi, &b.phi));
            assert!((&a.u - &b.u).amax() < 1e-9);
        }
        for l in [&inc, &bat] {
            assert!(has(l, Some(3), what::WEAK) && has(l, Some(5), what::WEAK));
            assert!(l.prior.transitions()[3].phi.amax() > 1e-3);
        }
    }
}

#[test]
fn the_state_carries_min_weight_and_old_states_read_the_default() {
    let demos = random_demos(3, 1, 5, 61);
    let w = vec![vec![1e-9; 5]; 3];
    let plugin = IncrementalLearnerPlugin::new(IncrementalParams {
        min_weight: 0.0,
        ..IncrementalParams::paper()
    });
    let mut l = plugin.incremental().unwrap();
    l.assimilate(&demos[0], &w[0]).unwrap();
    let mut s = l.state();
    assert_eq!(s["params"]["min_weight"], serde_json::json!(0.0));
    let mut resumed = plugin.resume(&s, "s.json").unwrap().unwrap();
    resumed.assimilate(&demos[1], &w[1]).unwrap();
    let report = resumed.prior().unwrap().report;
    assert!(!report.regularisations.iter().any(|r| r.what == what::WEAK));
    // A version-1 state written before min_weight existed: the default 1e-6.
    s["params"].as_object_mut().unwrap().remove("min_weight");
    let mut old = plugin.resume(&s, "old.json").unwrap().unwrap();
    old.assimilate(&demos[1], &w[1]).unwrap();
    let report = old.prior().unwrap().report;
    assert!(report
        .regularisations
        .iter()
        .any(|r| r.step == Some(2) && r.what == what::WEAK));
    assert_eq!(old.state()["params"]["min_weight"], serde_json::json!(1e-6));
    s["params"]["min_weight"] = serde_json::json!(-1.0);
    let e = plugin.resume(&s, "s.json").unwrap().err().unwrap();
    assert!(e.to_string().contains("params.min_weight"), "{e}");
}
