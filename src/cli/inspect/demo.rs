//! A demonstration or trajectory CSV (`clamp synth`, `clamp reproduce`, `clamp run`, and
//! the joint-space and link recordings of `clamp fk` / `clamp ik`): what its columns are,
//! its size, times, sampling and where it starts and ends.

use clamp::api::io;
use clamp::api::{Demonstration, Result};

use super::numbers::{count, num, sampling, span, vector};

/// What the columns of a CSV say it is.
fn kind(demo: &Demonstration) -> String {
    let names = demo.names();
    let velocities = demo.velocities().is_some();
    let joints = names
        .iter()
        .enumerate()
        .all(|(k, n)| *n == format!("q{}", k + 1));
    let links = names.iter().filter(|n| n.ends_with("_x")).count();
    if joints {
        let what = if velocities {
            "joint-space trajectory (joints with velocities"
        } else {
            "joint-space recording (joint angles"
        };
        format!("{what}; `clamp fk` reads it, `clamp ik` and `reproduce --robot` write it)")
    } else if links > 0 && names.iter().take(3).eq(["x", "y", "z"].iter()) {
        format!("task-space path with {links} link origins (`clamp fk --frames all`)")
    } else if velocities {
        "trajectory (demonstration with velocity columns)".into()
    } else {
        "demonstration (positions; velocities to be estimated)".into()
    }
}

/// The coordinates shown as start and end: the tip's of a link recording, else all.
fn shown(demo: &Demonstration) -> usize {
    let names = demo.names();
    if names.iter().any(|n| n.ends_with("_x")) && names.len() > 3 {
        3
    } else {
        names.len()
    }
}

/// The largest speed between samples, over the shown coordinates (finite differences).
fn peak_speed(demo: &Demonstration, d: usize) -> f64 {
    let p = demo.positions();
    let t = demo.times();
    (1..demo.len())
        .map(|i| {
            let dt = t[i] - t[i - 1];
            (0..d)
                .map(|r| ((p[(r, i)] - p[(r, i - 1)]) / dt).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .fold(0.0, f64::max)
}

/// The summary of demonstration CSV `text` from `origin`.
pub(super) fn describe(text: &str, origin: &str) -> Result<String> {
    let demo = io::parse_demonstration(text, origin)?;
    let d = shown(&demo);
    let p = demo.positions();
    let first: Vec<f64> = (0..d).map(|r| p[(r, 0)]).collect();
    let last: Vec<f64> = (0..d).map(|r| p[(r, demo.len() - 1)]).collect();
    let which = if d < demo.position_dim() {
        " (tip)"
    } else {
        ""
    };
    Ok(format!(
        "{}: {} [{}], {}, {}\n  {}\n  start{which} {}, end{which} {}, straight-line distance \
         {}, peak speed between samples {}",
        kind(&demo),
        count(demo.position_dim(), "position coordinate"),
        demo.names().join(", "),
        count(demo.len(), "row"),
        span(demo.times()),
        sampling(demo.times()),
        vector(&first),
        vector(&last),
        num(first
            .iter()
            .zip(&last)
            .map(|(a, b)| (b - a).powi(2))
            .sum::<f64>()
            .sqrt()),
        num(peak_speed(&demo, d))
    ))
}
