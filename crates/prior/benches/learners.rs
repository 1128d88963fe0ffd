//! Learner and preprocessing benches. Targets: batch K = 10, N = 250, D = 6 ≤ 1 ms
//! (per-axis and full); one incremental assimilation N = 250, D = 6 ≤ 0.5 ms, D = 14 ≤
//! 3 ms; DTW of two 1000-sample 3-D demos ≤ 5 ms; batch time against K (linear).
//!
//! `CLAMP_BENCH_CPU=1 cargo bench -p clamp-prior` measures the thread's CPU time instead of
//! wall time (bench names get a `_cpu` suffix), for numbers that hold on a loaded machine.

mod support;

use std::hint::black_box;

use clamp_api::nalgebra::DMatrix;
use clamp_api::{IncrementalLearner, PriorLearner, Trajectory};
use clamp_prior::floor::{apply_floor_with, FloorScratch};
use clamp_prior::{
    conjugate::DynamicsPrior, dtw, BatchLearner, BatchParams, Incremental,
    IncrementalLearnerPlugin, IncrementalParams, Structure,
};
use criterion::measurement::Measurement;
use criterion::{criterion_group, BatchSize, Criterion};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use support::cpu_time::CpuTime;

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

fn batch<M: Measurement + 'static>(c: &mut Criterion<M>) {
    let ds = demos(10, 3, 250, 1);
    let w = vec![vec![1.0; 251]; 10];
    let cv = DynamicsPrior::ConstantVelocity {
        kappa: clamp_prior::options::DEFAULT_KAPPA,
    };
    for structure in [Structure::PerAxis, Structure::Full] {
        for (suffix, prior) in [("", DynamicsPrior::Paper), ("_cv", cv)] {
            let l = BatchLearner::new(BatchParams {
                structure,
                prior,
                ..Default::default()
            });
            c.bench_function(
                &named(format!("batch_k10_n250_d6_{}{suffix}", structure.name())),
                |b| b.iter(|| black_box(l.learn(black_box(&ds), &w).unwrap())),
            );
        }
    }
    for k in [10, 100, 1000] {
        let ds = demos(k, 3, 250, 2);
        let w = vec![vec![1.0; 251]; k];
        let l = BatchLearner::default();
        c.bench_function(&named(format!("batch_per_axis_n250_d6_k{k}")), |b| {
            b.iter(|| black_box(l.learn(black_box(&ds), &w).unwrap()))
        });
    }
}

fn incremental<M: Measurement + 'static>(c: &mut Criterion<M>) {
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
            &named(format!(
                "incremental_one_demo_n250_d{}_{}",
                2 * d,
                structure.name()
            )),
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

fn dtw_bench<M: Measurement + 'static>(c: &mut Criterion<M>) {
    let a: Vec<f64> = (0..3000)
        .map(|i| ((i / 3) as f64 * 0.01 + (i % 3) as f64).sin())
        .collect();
    let b: Vec<f64> = (0..3000)
        .map(|i| ((i / 3) as f64 * 0.011 + (i % 3) as f64).sin())
        .collect();
    c.bench_function(&named("dtw_1000x1000_3d".into()), |bch| {
        bch.iter(|| black_box(dtw(black_box(&a), &b, 3, None)))
    });
    c.bench_function(&named("dtw_1000x1000_3d_band100".into()), |bch| {
        bch.iter(|| black_box(dtw(black_box(&a), &b, 3, Some(100))))
    });
}

/// The floor of a rank-deficient 6×6 covariance (full structure, K = 10 demos: every step
/// takes the eigen path) and of a full-rank one (the Cholesky fast path).
fn floor_bench<M: Measurement + 'static>(c: &mut Criterion<M>) {
    let mut rng = StdRng::seed_from_u64(4);
    let b = DMatrix::from_fn(6, 3, |_, _| rng.random_range(-1.0..1.0));
    let low = &b * b.transpose() * 1e-4;
    let full = &low + DMatrix::identity(6, 6) * 1e-4;
    let f = vec![1e-8; 6];
    let mut scratch = FloorScratch::new(6);
    for (name, m) in [("rank3", low), ("full_rank", full)] {
        c.bench_function(&named(format!("floor_6x6_{name}")), |bch| {
            bch.iter(|| {
                let mut q = m.clone();
                black_box(apply_floor_with(black_box(&mut q), &f, &mut scratch));
                q
            })
        });
    }
}

fn cpu_mode() -> bool {
    std::env::var_os("CLAMP_BENCH_CPU").is_some_and(|v| v != "0")
}

/// The bench name, with `_cpu` when CPU time is measured.
fn named(base: String) -> String {
    if cpu_mode() {
        base + "_cpu"
    } else {
        base
    }
}

criterion_group!(benches, batch, incremental, dtw_bench, floor_bench);
criterion_group! {
    name = cpu_benches;
    config = Criterion::default().with_measurement(CpuTime);
    targets = batch, incremental, dtw_bench, floor_bench
}

fn main() {
    if cpu_mode() {
        cpu_benches();
    } else {
        benches();
    }
    Criterion::default().configure_from_args().final_summary();
}
