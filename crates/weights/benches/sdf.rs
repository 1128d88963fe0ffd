//! Signed distance queries: exact scene (3 boxes, 30 mixed obstacles) against the
//! precomputed field. Throughput is in queries.

use std::sync::Arc;

use clamp_api::nalgebra::Vector3;
use clamp_api::{Obstacle, Scene, Shape, SignedDistance};
use clamp_weights::DistanceField;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};

/// Uniform pseudo-random numbers in [0, 1) (a fixed LCG: benches need no `rand`).
fn lcg(seed: u64) -> impl FnMut() -> f64 {
    let mut s = seed;
    move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn points(n: usize, half: f64) -> Vec<Vector3<f64>> {
    let mut r = lcg(1);
    (0..n)
        .map(|_| Vector3::new(r(), r(), r()).map(|v| (2.0 * v - 1.0) * half))
        .collect()
}

/// A table, a shelf and a turned drawer.
fn three_boxes() -> Scene {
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

/// 30 obstacles of every shape at pseudo-random poses in [-1, 1]³.
fn thirty() -> Scene {
    let mut r = lcg(42);
    Scene::new(
        (0..30)
            .map(|k| {
                let shape = match k % 4 {
                    0 => Shape::Sphere {
                        radius: 0.05 + 0.1 * r(),
                    },
                    1 => Shape::Box {
                        size: [0.05 + 0.2 * r(), 0.05 + 0.2 * r(), 0.05 + 0.2 * r()],
                    },
                    2 => Shape::Cylinder {
                        radius: 0.03 + 0.05 * r(),
                        length: 0.1 + 0.3 * r(),
                    },
                    _ => Shape::Capsule {
                        radius: 0.03 + 0.05 * r(),
                        length: 0.1 + 0.3 * r(),
                    },
                };
                let p = Vector3::new(r(), r(), r()).map(|v| 2.0 * v - 1.0);
                let rpy = Vector3::new(r(), r(), r()).map(|v| 6.0 * v - 3.0);
                Obstacle::new(None, shape, p, rpy).unwrap()
            })
            .collect(),
    )
}

fn sweep(
    c: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    sdf: &dyn SignedDistance,
    pts: &[Vector3<f64>],
) {
    c.bench_function(name, |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for p in pts {
                let (d, g) = sdf.distance_gradient(black_box(p));
                acc += d + g.x;
            }
            acc
        })
    });
}

fn benches(c: &mut Criterion) {
    let pts = points(4096, 1.0);

    let mut g = c.benchmark_group("three_boxes");
    g.throughput(Throughput::Elements(pts.len() as u64));
    sweep(&mut g, "exact_distance_gradient", &three_boxes(), &pts);
    g.finish();

    let scene = Arc::new(thirty());
    let field = DistanceField::build(
        scene.clone(),
        Vector3::repeat(-1.0),
        Vector3::repeat(1.0),
        0.02,
        256 << 20,
    )
    .unwrap();
    eprintln!(
        "30-obstacle field: {:?} nodes, {:.1} MB, built in {:.1} ms",
        field.grid().counts(),
        field.memory_bytes() as f64 / 1e6,
        field.build_time().as_secs_f64() * 1e3
    );
    let mut g = c.benchmark_group("thirty_obstacles");
    g.throughput(Throughput::Elements(pts.len() as u64));
    sweep(&mut g, "exact_distance_gradient", scene.as_ref(), &pts);
    sweep(&mut g, "field_distance_gradient", &field, &pts);
    // A coarser field that fits a core's cache: interpolation cost without misses.
    let coarse = DistanceField::build(
        scene.clone(),
        Vector3::repeat(-1.0),
        Vector3::repeat(1.0),
        0.05,
        256 << 20,
    )
    .unwrap();
    sweep(&mut g, "field_5cm_distance_gradient", &coarse, &pts);
    g.finish();
}

criterion_group!(sdf, benches);
criterion_main!(sdf);
