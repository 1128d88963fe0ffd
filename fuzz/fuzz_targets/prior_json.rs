//! Prior JSON (`clamp_api::io::parse_prior`): never panics; what it accepts is finite and
//! formats and re-parses to an equal prior.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common/mod.rs"]
mod common;

use clamp_api::io::{format_prior, parse_prior};

fuzz_target!(|data: &[u8]| {
    let Some(text) = common::text(data) else {
        return;
    };
    let Ok(prior) = parse_prior(text, "fuzz.json") else {
        return;
    };
    common::finite_prior(&prior);
    assert_eq!(prior.state_dim(), 2 * prior.position_dim());
    assert_eq!(prior.times().len(), prior.steps() + 1);
    let out = format_prior(&prior);
    let back = parse_prior(&out, "fuzz.json")
        .unwrap_or_else(|e| panic!("the formatted prior does not re-parse: {e}\n{out}"));
    assert_eq!(back, prior, "\n{out}");
    assert_eq!(format_prior(&back), out);
    // A rollout of what was accepted does not panic (an extreme prior may overflow).
    let _ = clamp_prior::rollout(&prior);
});
