//! Weights of 10 demonstrations × 250 states in a 3-box scene.

use clamp_api::nalgebra::{DMatrix, Vector3};
use clamp_api::{Demonstration, Obstacle, Scene, Shape};
use clamp_weights::{weigh_demonstration, ObstacleHinge};
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn scene() -> Scene {
    let b = |size: [f64; 3], p: [f64; 3], yaw: f64| {
        Obstacle::new(
            None,
            Shape::Box { size },
            Vector3::from(p),
            Vector3::new(0.0, 0.0, yaw),
        )
        .unwrap()
    };
    Scene::new(vec![
        b([1.0, 0.6, 0.05], [0.0, 0.0, -0.3], 0.0),
        b([0.3, 0.2, 0.5], [0.5, 0.4, 0.0], 0.0),
        b([0.09, 0.05, 0.25], [0.28, -0.46, 0.075], 0.4),
    ])
}

/// Reaching arcs from (0.4, -0.1, 0.2) to (0, -0.69, 0.07), each bulging differently.
fn demos() -> Vec<Demonstration> {
    (0..10)
        .map(|k| {
            let n = 250;
            let bulge = 0.05 * k as f64;
            let pos = DMatrix::from_fn(3, n, |r, c| {
                let s = c as f64 / (n - 1) as f64;
                let a = [0.4, -0.1, 0.2][r];
                let b = [0.0, -0.69, 0.07][r];
                a + (b - a) * s + bulge * (std::f64::consts::PI * s).sin()
            });
            Demonstration::new(
                format!("demo{k}.csv"),
                vec!["x".into(), "y".into(), "z".into()],
                (0..n).map(|i| i as f64 * 0.02).collect(),
                pos,
                None,
            )
            .unwrap()
        })
        .collect()
}

fn benches(c: &mut Criterion) {
    let scene = scene();
    let demos = demos();
    let hinge = ObstacleHinge::default();
    let mut g = c.benchmark_group("weights");
    g.throughput(Throughput::Elements(2500));
    g.bench_function("obstacle_hinge_10x250_three_boxes", |b| {
        b.iter(|| {
            demos
                .iter()
                .map(|d| weigh_demonstration(&hinge, black_box(d), &scene).unwrap())
                .collect::<Vec<_>>()
        })
    });
    g.finish();
}

criterion_group!(weights, benches);
criterion_main!(weights);
