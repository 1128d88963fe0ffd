//! A tampered learner state (issue 14: `ν = −3`, `V = −I`, negative weight sums, a count
//! that disagrees with the sums) is refused on load, naming the state file and the
//! state's own field; a state as the learner wrote it resumes.

mod support;

use clamp_api::PriorLearner;
use clamp_prior::{IncrementalLearnerPlugin, IncrementalParams, Structure};
use serde_json::{json, Value};
use support::*;

/// The state after three weighted demos (some weights ≠ 1, so uniform posteriors
/// exist) of the given structure, as JSON.
fn state(structure: Structure) -> (IncrementalLearnerPlugin, Value) {
    let plugin = IncrementalLearnerPlugin::new(IncrementalParams {
        structure,
        ..Default::default()
    });
    let mut l = plugin.incremental().unwrap();
    let demos = random_demos(3, 2, 5, 4);
    let mut w = random_weights(3, 5, 8);
    w[0][2] = 1.0;
    for (d, w) in demos.iter().zip(&w) {
        l.assimilate(d, w).unwrap();
    }
    (plugin, l.state())
}

fn refused(plugin: &IncrementalLearnerPlugin, s: &Value) -> String {
    match plugin.resume(s, "s.json").unwrap() {
        Ok(l) => panic!("accepted a tampered state claiming {} demos", l.count()),
        Err(e) => {
            assert!(e.is_bad_input(), "{e}");
            e.to_string()
        }
    }
}

#[test]
fn an_untouched_state_resumes() {
    for structure in [Structure::Full, Structure::PerAxis] {
        let (plugin, s) = state(structure);
        let text = serde_json::to_string(&s).unwrap();
        let value = clamp_api::io::parse_json(&text, "s.json").unwrap();
        let l = plugin.resume(&value, "s.json").unwrap().unwrap();
        assert_eq!(l.count(), 3);
        assert!(l.prior().is_ok());
    }
}

/// Every tampering the issue names, and more, each refused naming its field.
#[test]
fn every_tampered_field_is_refused_and_named() {
    type Tamper = fn(&mut Value);
    let cases: &[(&str, Tamper)] = &[
        ("posterior.steps[1].blocks[0].nu", |s| {
            s["posterior"]["steps"][1]["blocks"][0]["nu"] = json!(-3.0)
        }),
        ("posterior.steps[0].blocks[1].v", |s| {
            s["posterior"]["steps"][0]["blocks"][1]["v"] = json!([[-1.0, 0.0], [0.0, -1.0]])
        }),
        ("posterior.steps[2].blocks[0].v", |s| {
            s["posterior"]["steps"][2]["blocks"][0]["v"] = json!([[1.0, 2.0], [2.0, 1.0]])
        }),
        ("posterior.steps[3].sum_w", |s| {
            s["posterior"]["steps"][3]["sum_w"] = json!(-1.0)
        }),
        // Finite, but more than the states seen can sum to (it overflowed V to inf on the
        // next update: fuzz/artifacts-found/learner_state/huge-p-*).
        ("posterior.steps[0].blocks[0].p", |s| {
            s["posterior"]["steps"][0]["blocks"][0]["p"][0][1] = json!(8.9e191)
        }),
        ("posterior.steps[3].sum_w", |s| {
            s["posterior"]["steps"][3]["sum_w"] = json!(7.0)
        }),
        ("posterior.initial.sum_w", |s| {
            s["posterior"]["initial"]["sum_w"] = json!(-0.5)
        }),
        ("posterior.initial.sum_w2", |s| {
            s["posterior"]["initial"]["sum_w2"] = json!(5.0)
        }),
        ("count", |s| s["count"] = json!(1)),
        ("count", |s| s["count"] = json!(0)),
        ("count", |s| s["posterior"] = Value::Null),
        ("params.alpha", |s| s["params"]["alpha"] = json!(-1.0)),
        ("params.beta", |s| s["params"]["beta"] = json!(1e-320)),
        ("params.variance_floor", |s| {
            s["params"]["variance_floor"] = json!(-1.0)
        }),
        ("posterior.names[1]", |s| {
            s["posterior"]["names"] = json!(["x", "x"])
        }),
        ("posterior.times[2]", |s| {
            s["posterior"]["times"][2] = json!(0.0)
        }),
        ("posterior.times", |s| {
            s["posterior"]["times"][1] = json!(1e-170)
        }),
        ("posterior.scale.sq[1]", |s| {
            s["posterior"]["scale"]["sq"][1] = json!(-2.0)
        }),
        ("posterior.initial.scatter", |s| {
            s["posterior"]["initial"]["scatter"][0] = json!(-2.0)
        }),
        ("posterior.steps[0].blocks[0].l", |s| {
            s["posterior"]["steps"][0]["blocks"][0]["l"][0][0] = json!(7.0)
        }),
        ("posterior.steps[1].uniform", |s| {
            s["posterior"]["steps"][1]["uniform"] = Value::Null
        }),
        ("posterior.steps[1].uniform[0].nu", |s| {
            s["posterior"]["steps"][1]["uniform"][0]["nu"] = json!(2.0)
        }),
    ];
    let (plugin, good) = state(Structure::PerAxis);
    for (field, tamper) in cases {
        let mut s = good.clone();
        tamper(&mut s);
        let msg = refused(&plugin, &s);
        assert!(
            msg.starts_with(&format!("s.json: field `{field}`")),
            "{field}: {msg}"
        );
        assert!(!msg.contains("trajectory"), "{field}: {msg}");
    }
}

/// The full structure's one block per step is checked the same way.
#[test]
fn the_full_structure_is_checked_too() {
    let (plugin, mut s) = state(Structure::Full);
    s["posterior"]["steps"][0]["blocks"][0]["nu"] = json!(-3.0);
    let msg = refused(&plugin, &s);
    assert!(
        msg.starts_with("s.json: field `posterior.steps[0].blocks[0].nu`"),
        "{msg}"
    );
}

/// Every state the learner reaches reads back as it is, and a demo it refuses leaves it
/// as it was: over random demos whose coordinates span 1e-3 .. 1e90 (the range where the
/// running sums of the default `α = β = 1e10` lose V's positive definiteness to rounding,
/// or overflow it: fuzz/artifacts-found/learn_reproduce/state-*), both structures.
#[test]
fn every_state_the_learner_reaches_reads_back() {
    use clamp_api::nalgebra::DMatrix;
    use clamp_api::Trajectory;
    use rand::{Rng, SeedableRng};
    let mut rng = rand::rngs::StdRng::seed_from_u64(14);
    let (mut taken, mut refused) = (0, 0);
    for case in 0..200 {
        let structure = [Structure::Full, Structure::PerAxis][case % 2];
        let plugin = IncrementalLearnerPlugin::new(IncrementalParams {
            structure,
            ..Default::default()
        });
        let mut l = plugin.incremental().unwrap();
        let (d, n) = (rng.random_range(1..=3), rng.random_range(2..=6));
        let times: Vec<f64> = (0..n).map(|i| i as f64 * 0.5).collect();
        for _ in 0..3 {
            let states = DMatrix::from_fn(2 * d, n, |_, _| {
                let scale = 10f64.powf(rng.random_range(-3.0..90.0));
                rng.random_range(-1.0..1.0) * scale
            });
            let demo = Trajectory::new(names(d), times.clone(), states).unwrap();
            let weights: Vec<f64> = (0..n).map(|_| rng.random_range(0.0..=1.0)).collect();
            let before = l.state();
            match l.assimilate(&demo, &weights) {
                Ok(()) => {
                    taken += 1;
                    let state = l.state();
                    let text = serde_json::to_string(&state).unwrap();
                    let value = clamp_api::io::parse_json(&text, "s.json").unwrap();
                    let back = plugin
                        .resume(&value, "s.json")
                        .unwrap()
                        .unwrap_or_else(|e| {
                            panic!("case {case}: the state does not read back: {e}")
                        });
                    assert_eq!(back.state(), state, "case {case}");
                }
                Err(e) => {
                    refused += 1;
                    assert!(e.is_bad_input(), "case {case}: {e}");
                    assert_eq!(
                        l.state(),
                        before,
                        "case {case}: a refused demo changed the state"
                    );
                }
            }
        }
    }
    assert!(taken > 100, "only {taken} demos taken, {refused} refused");
}

/// A `V` symmetric only to the reader's tolerance is read as exactly symmetric, so a demo
/// assimilated into it leaves a state that reads back (the fuzzer's
/// `learner_state` artifact of 2026-12-17: an asymmetry at the tolerance's edge, carried
/// over it by the update's rounding).
#[test]
fn a_v_symmetric_to_rounding_is_read_exactly_symmetric() {
    let (plugin, mut s) = state(Structure::PerAxis);
    let v = &mut s["posterior"]["steps"][1]["blocks"][0]["v"];
    let off = v[0][1].as_f64().unwrap();
    // Within `SYMMETRY_TOLERANCE · max(1, max|V|)` of the other side.
    let scale = [
        v[0][0].as_f64().unwrap(),
        v[1][1].as_f64().unwrap(),
        off.abs(),
    ]
    .into_iter()
    .fold(1.0, f64::max);
    v[0][1] = json!(off + 0.999 * clamp_api::linalg::SYMMETRY_TOLERANCE * scale);
    let text = serde_json::to_string(&s).unwrap();
    let value = clamp_api::io::parse_json(&text, "s.json").unwrap();
    let mut l = plugin.resume(&value, "s.json").unwrap().unwrap();
    let read = l.state();
    let v = &read["posterior"]["steps"][1]["blocks"][0]["v"];
    assert_eq!(v[0][1], v[1][0]);
    let demo = random_demos(1, 2, 5, 9).remove(0);
    l.assimilate(&demo, &[1.0; 5]).unwrap();
    let after = l.state();
    let back = plugin.resume(&after, "s.json").unwrap().unwrap();
    assert_eq!(back.state(), after);
}

/// A state learned from coordinates near 1e-151, whose sums of squares multiply to below
/// the smallest double, or near 1e-167, whose squares underflow, reads back (the fuzzer's
/// `learn_reproduce` inputs of 2026-12-17: the bound on `P`, √(sq_a·sq_b), was 0).
#[test]
fn a_state_of_tiny_coordinates_reads_back() {
    use clamp_api::nalgebra::DMatrix;
    use clamp_api::Trajectory;
    let plugin = IncrementalLearnerPlugin::new(IncrementalParams::default());
    let times: Vec<f64> = (0..5).map(|i| i as f64).collect();
    // Two demos near 1e-151, one near 1e-167 (its squares sum to 0).
    for (scale, demos) in [(1e-151, 2), (1e-167, 1)] {
        let mut l = plugin.incremental().unwrap();
        for k in 1..=demos {
            let at = |r: usize, c: usize| {
                let v = k as f64 * scale;
                if r == 0 {
                    v * c as f64
                } else {
                    v
                }
            };
            let demo = Trajectory::new(vec!["x".into()], times.clone(), DMatrix::from_fn(2, 5, at))
                .unwrap();
            l.assimilate(&demo, &[1.0; 5]).unwrap();
        }
        let s = l.state();
        let back = plugin
            .resume(&s, "s.json")
            .unwrap()
            .unwrap_or_else(|e| panic!("{scale:e}: {e}"));
        assert_eq!(back.state(), s);
    }
}

/// A state whose first states' running moments are finite but near the largest double
/// (the fuzzer's `learner_state` input of 2026-12-18: `plain_mean` 1.6e307, accepted on
/// reading) does not overflow on the next demo: the demo is refused, naming the field,
/// and the state stays as it was (before, `update` wrote `null` into `plain_scatter`).
#[test]
fn a_demo_that_would_overflow_the_first_states_moments_is_refused() {
    use clamp_api::nalgebra::DMatrix;
    use clamp_api::Trajectory;
    let plugin = IncrementalLearnerPlugin::new(IncrementalParams::paper());
    let times: Vec<f64> = (0..4).map(|i| i as f64).collect();
    let demo = |k: f64| {
        let at = |r: usize, c: usize| if r == 0 { 0.1 * k * c as f64 } else { 0.1 * k };
        Trajectory::new(vec!["x".into()], times.clone(), DMatrix::from_fn(2, 4, at)).unwrap()
    };
    let mut l = plugin.incremental().unwrap();
    for k in [1.0, 2.0] {
        l.assimilate(&demo(k), &[1.0; 4]).unwrap();
    }
    let mut s = l.state();
    s["posterior"]["initial"]["plain_mean"][1] = json!(1.6333334e307);
    let mut resumed = plugin
        .resume(&s, "s.json")
        .unwrap()
        .expect("finite moments read");
    let before = resumed.state();
    let e = resumed.assimilate(&demo(3.0), &[1.0; 4]).unwrap_err();
    assert!(e.is_bad_input(), "{e}");
    assert!(
        e.to_string().contains("posterior.initial.plain_scatter"),
        "{e}"
    );
    assert_eq!(resumed.state(), before, "a refused demo changed the state");
}
