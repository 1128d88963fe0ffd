//! Demonstration CSV (`clamp_api::io::parse_demonstration`): never panics; what it accepts
//! is finite, and formats and re-parses to the same demonstration.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common/mod.rs"]
mod common;

use clamp_api::io::{format_demonstration, parse_demonstration};

fuzz_target!(|data: &[u8]| {
    let Some(text) = common::text(data) else {
        return;
    };
    let Ok(demo) = parse_demonstration(text, "fuzz.csv") else {
        return;
    };
    common::finite("times", demo.times().iter().copied());
    common::finite_matrix("positions", demo.positions());
    if let Some(v) = demo.velocities() {
        common::finite_matrix("velocities", v);
    }
    assert_eq!(demo.positions().nrows(), demo.names().len());
    assert_eq!(demo.positions().ncols(), demo.times().len());
    let out = format_demonstration(&demo);
    let back = parse_demonstration(&out, "fuzz.csv")
        .unwrap_or_else(|e| panic!("the formatted demonstration does not re-parse: {e}\n{out}"));
    assert_eq!(back.names(), demo.names(), "names\n{out}");
    assert_eq!(back.times(), demo.times(), "times\n{out}");
    assert_eq!(back.positions(), demo.positions(), "positions\n{out}");
    assert_eq!(back.velocities(), demo.velocities(), "velocities\n{out}");
    assert_eq!(format_demonstration(&back), out);
    // What the learner reads of it.
    if let Some(t) = demo.to_trajectory() {
        common::finite_matrix("trajectory", t.states());
    }
});
