//! Learner-state JSON (`clamp_prior::state::from_json`, what `clamp update --state`
//! resumes): never panics; what it accepts writes back (`to_json`) to a state that reads
//! to the same state, and the prior it gives — before and after assimilating one more
//! demo, as `clamp update` does — is finite.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common/mod.rs"]
mod common;

use clamp_api::io::{format_prior, parse_json, parse_prior};
use clamp_api::nalgebra::DMatrix;
use clamp_api::{IncrementalLearner, Trajectory};
use clamp_prior::state::{from_json, to_json};

const ORIGIN: &str = "fuzz-state.json";

fn check_prior(inc: &dyn IncrementalLearner) {
    if let Ok(learned) = inc.prior() {
        common::finite_prior(&learned.prior);
        let text = format_prior(&learned.prior);
        let back = parse_prior(&text, "prior.json")
            .unwrap_or_else(|e| panic!("the learned prior does not re-parse: {e}\n{text}"));
        assert_eq!(back, learned.prior);
    }
}

fuzz_target!(|data: &[u8]| {
    let Some(text) = common::text(data) else {
        return;
    };
    let Ok(value) = parse_json(text, ORIGIN) else {
        return;
    };
    let Ok(mut inc) = from_json(&value, ORIGIN) else {
        return;
    };
    let written = to_json(&inc);
    let again = from_json(&written, ORIGIN)
        .unwrap_or_else(|e| panic!("the written state does not read back: {e}\n{written:#}"));
    assert_eq!(
        to_json(&again),
        written,
        "the state changes on a round trip"
    );
    assert_eq!(again.count(), inc.count());
    check_prior(&inc);
    // `clamp update`: one more demo on the state's grid.
    let post = &value["posterior"];
    let (Some(names), Some(times)) = (post["names"].as_array(), post["times"].as_array()) else {
        return;
    };
    let names: Vec<String> = names
        .iter()
        .filter_map(|n| n.as_str().map(String::from))
        .collect();
    let times: Vec<f64> = times.iter().filter_map(|t| t.as_f64()).collect();
    if names.is_empty() || times.len() < 2 || names.len() > 8 || times.len() > 64 {
        return;
    }
    let (d, n) = (names.len(), times.len());
    let states = DMatrix::from_fn(2 * d, n, |r, c| {
        if r < d {
            0.1 * (r + 1) as f64 * c as f64 / (n - 1) as f64
        } else {
            0.1 * (r - d + 1) as f64
        }
    });
    let Ok(demo) = Trajectory::new(names, times, states) else {
        return;
    };
    let before = to_json(&inc);
    if inc.assimilate(&demo, &vec![1.0; n]).is_err() {
        assert_eq!(to_json(&inc), before, "a refused demo changed the state");
    } else {
        check_prior(&inc);
        let after = to_json(&inc);
        // An update that would break the state is refused instead (artifacts-found/
        // learner_state/): every state the learner reaches reads back.
        match from_json(&after, ORIGIN) {
            Ok(_) => {}
            Err(e) => panic!("the state after an update does not read back: {e}\n{after:#}"),
        }
    }
});
