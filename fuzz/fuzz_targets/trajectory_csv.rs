//! Trajectory CSV (`clamp_api::io::parse_trajectory`): never panics; what it accepts is
//! finite, and formats and re-parses to an equal trajectory.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common/mod.rs"]
mod common;

use clamp_api::io::{format_trajectory, parse_trajectory};

fuzz_target!(|data: &[u8]| {
    let Some(text) = common::text(data) else {
        return;
    };
    let Ok(traj) = parse_trajectory(text, "fuzz.csv") else {
        return;
    };
    common::finite("times", traj.times().iter().copied());
    common::finite_matrix("states", traj.states());
    assert_eq!(traj.state_dim(), 2 * traj.position_dim());
    let out = format_trajectory(&traj);
    let back = parse_trajectory(&out, "fuzz.csv")
        .unwrap_or_else(|e| panic!("the formatted trajectory does not re-parse: {e}\n{out}"));
    assert_eq!(back, traj, "\n{out}");
    assert_eq!(format_trajectory(&back), out);
});
