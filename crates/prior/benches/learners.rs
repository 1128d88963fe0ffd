//! Learner and preprocessing benches. Targets: batch K = 10, N = 250, D = 6 ≤ 1 ms
//! (per-axis and full); one incremental assimilation N = 250, D = 6 ≤ 0.5 ms, D = 14 ≤
//! 3 ms; DTW of two 1000-sample 3-D demos ≤ 5 ms; batch time against K (linear).

use std::hint::black_box;

use clamp_api::nalgebra::DMatrix;
use clamp_api::{IncrementalLearner, PriorLearner, Trajectory};
use clamp_prior::{
    dtw, BatchLearner, BatchParams, Incremental, IncrementalLearnerPlugin, IncrementalParams,
    Structure,
};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

fn demos(k: usize, d: usize, n: usize, seed: u64) -> Vec<Trajectory> {
    let mut rng = StdRng::seed_from_u64(seed);
    let times: Vec<f64> = (0..=n).map(|i| i as f64 * 0.02).collect();
    let names: Vec<String> = (0..d).map(|j| format!("x{j}")).collect();
    (0..k)
        .map(|_| {
            let phase: f64 = rng.random_range(0.0..0.3);
            let s = DMatrix::from_fn(2 * d, n + 1, |r, c| {
                let t = times[c];
                let a = (r % d) as f64 + 1.0;
                let smooth = if r < d {
                    (a * t + phase).sin()
                } else {
                    a * (a * t + phase).cos()
                };
                smooth + 0.01 * rng.random_range(-1.0..1.0)
            });
            Trajectory::new(names.clone(), times.clone(), s).unwrap()
        })
        .collect()
}

fn batch(c: &mut Criterion) {
    let ds = demos(10, 3, 250, 1);
    let w = vec![vec![1.0; 251]; 10];
    for structure in [Structure::PerAxis, Structure::Full] {
        let l = BatchLearner::new(BatchParams {
            structure,
            ..Default::default()
        });
        c.bench_function(&format!("batch_k10_n250_d6_{}", structure.name()), |b| {
            b.iter(|| black_box(l.learn(black_box(&ds), &w).unwrap()))
        });
    }
    for k in [10, 100, 1000] {
        let ds = demos(k, 3, 250, 2);
        let w = vec![vec![1.0; 251]; k];
        let l = BatchLearner::default();
        c.bench_function(&format!("batch_per_axis_n250_d6_k{k}"), |b| {
            b.iter(|| black_box(l.learn(black_box(&ds), &w).unwrap()))
        });
    }
}

fn incremental(c: &mut Criterion) {
    for (d, structure) in [
        (3, Structure::PerAxis),
        (3, Structure::Full),
        (7, Structure::PerAxis),
        (7, Structure::Full),
    ] {
        let ds = demos(4, d, 250, 3);
        let w = vec![0.5; 251];
        let plugin = IncrementalLearnerPlugin::new(IncrementalParams {
            structure,
            ..Default::default()
        });
        let mut base: Incremental = plugin.start();
        for t in &ds[..3] {
            base.assimilate(t, &w).unwrap();
        }
        c.bench_function(
            &format!("incremental_one_demo_n250_d{}_{}", 2 * d, structure.name()),
            |b| {
                b.iter_batched(
                    || base.clone(),
                    |mut l| {
                        l.assimilate(black_box(&ds[3]), &w).unwrap();
                        l
                    },
                    BatchSize::SmallInput,
                )
            },
        );
    }
}

fn dtw_bench(c: &mut Criterion) {
    let a: Vec<f64> = (0..3000)
        .map(|i| ((i / 3) as f64 * 0.01 + (i % 3) as f64).sin())
        .collect();
    let b: Vec<f64> = (0..3000)
        .map(|i| ((i / 3) as f64 * 0.011 + (i % 3) as f64).sin())
        .collect();
    c.bench_function("dtw_1000x1000_3d", |bch| {
        bch.iter(|| black_box(dtw(black_box(&a), &b, 3, None)))
    });
    c.bench_function("dtw_1000x1000_3d_band100", |bch| {
        bch.iter(|| black_box(dtw(black_box(&a), &b, 3, Some(100))))
    });
}

criterion_group!(benches, batch, incremental, dtw_bench);
criterion_main!(benches);
