//! Helpers shared by the end-to-end tests of the `clamp` command.
#![allow(dead_code)] // each test crate uses the helpers it needs

use std::path::Path;
use std::process::{Command, Output};

/// Run the `clamp` binary built for these tests with `args`.
pub fn clamp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_clamp"))
        .args(args)
        .output()
        .expect("the clamp binary runs")
}

/// Write `text` to `dir/name` and return the path as a string.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

/// The JSON file at `p`.
pub fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap()
}

/// `v` without the solve times (they differ between any two runs).
pub fn timeless(v: &serde_json::Value) -> serde_json::Value {
    match v {
        serde_json::Value::Object(m) => m
            .iter()
            .filter(|(k, _)| k.as_str() != "seconds")
            .map(|(k, x)| (k.clone(), timeless(x)))
            .collect(),
        serde_json::Value::Array(a) => a.iter().map(timeless).collect(),
        other => other.clone(),
    }
}

/// Write a constant-velocity prior in 3-D, from the origin along +x at 1 m/s for
/// `length` m in `n` steps, to `dir/prior.json`; its path as a string.
pub fn write_line_prior(dir: &Path, n: usize, length: f64) -> String {
    use clamp::api::nalgebra::{DMatrix, DVector};
    use clamp::api::{io, GaussMarkovPrior, Transition};
    let dt = length / n as f64;
    let mut phi = DMatrix::identity(6, 6);
    let mut q = DMatrix::zeros(6, 6);
    for k in 0..3 {
        phi[(k, 3 + k)] = dt;
        q[(k, k)] = dt.powi(3) / 3.0;
        q[(k, 3 + k)] = dt.powi(2) / 2.0;
        q[(3 + k, k)] = dt.powi(2) / 2.0;
        q[(3 + k, 3 + k)] = dt;
    }
    let tr = Transition {
        phi,
        u: DVector::zeros(6),
        q,
    };
    let mut mean = DVector::zeros(6);
    mean[3] = 1.0;
    let prior = GaussMarkovPrior::new(
        "test",
        vec!["x".into(), "y".into(), "z".into()],
        (0..=n).map(|i| i as f64 * dt).collect(),
        mean,
        DMatrix::identity(6, 6) * 1e-4,
        vec![tr; n],
    )
    .unwrap();
    let p = dir.join("prior.json");
    io::write_prior(&p, &prior).unwrap();
    p.display().to_string()
}

/// The smallest signed distance to `scene` of a task-space trajectory's cubic Hermite
/// path (its first three coordinates), checked densely: 2 000 points per interval.
pub fn dense_clearance(t: &clamp::api::Trajectory, scene: &clamp::api::Scene) -> f64 {
    use clamp::api::hermite::{hermite_position, hermite_weights};
    let x = t.states();
    let mut p = vec![0.0; t.position_dim()];
    let mut best = f64::INFINITY;
    for i in 0..x.ncols() - 1 {
        for j in 0..=2000 {
            let w = hermite_weights(j as f64 / 2000.0, t.times()[i + 1] - t.times()[i]);
            hermite_position(
                x.column(i).as_slice(),
                x.column(i + 1).as_slice(),
                &w,
                &mut p,
            );
            let near = scene.nearest(&clamp::api::PointBody::point(&p));
            best = best.min(near.map_or(f64::INFINITY, |n| n.1));
        }
    }
    best
}

/// A 2-D demo along x at height y = offset, 12 samples over 1.1 s, written to `dir/name`;
/// its path as a string.
pub fn write_demo(dir: &Path, name: &str, offset: f64) -> String {
    let mut s = String::from("t,x,y\n");
    for i in 0..12 {
        let t = i as f64 * 0.1;
        s.push_str(&format!(
            "{t},{},{}\n",
            t * t * (3.0 - 2.0 * t),
            offset + 0.01 * (t * 3.0).sin()
        ));
    }
    write(dir, name, &s)
}

/// The JSON of a 1-D prior over 6 states whose transitions are `Φ = phi · I` (mean start
/// 1, unit covariances): with `phi` far above 1 its rollout blows up, an unstable prior.
#[allow(dead_code)]
pub fn unstable_prior_json(phi: f64) -> String {
    use clamp::api::nalgebra::{DMatrix, DVector};
    use clamp::api::{GaussMarkovPrior, Transition};
    let t = Transition {
        phi: DMatrix::identity(2, 2) * phi,
        u: DVector::zeros(2),
        q: DMatrix::identity(2, 2),
    };
    let prior = GaussMarkovPrior::new(
        "p",
        vec!["x".into()],
        (0..6).map(f64::from).collect(),
        DVector::from_element(2, 1.0),
        DMatrix::identity(2, 2),
        vec![t; 5],
    )
    .unwrap();
    clamp::api::io::format_prior(&prior)
}

/// A scene of one 10 cm sphere at (0.5, 0, 0), in the demos' way.
pub const SPHERE_ROOM: &str =
    "[[obstacle]]\nshape = \"sphere\"\nradius = 0.1\nposition = [0.5, 0.0, 0.0]\n";
