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
