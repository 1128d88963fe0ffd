//! Whole-arm reproductions of the reaching skill (N = 50) on 100 random reachable tasks
//! among the reaching room's three boxes, for the JACO2 and for the UR5 of
//! `examples/ur5.urdf` (spheres fitted to its collision cylinders) (issue 17; targets
//! ≥ 95 % valid, median ≤ 30 ms): each task solved once, its validity and time printed
//! with the reasons of the failures; then criterion times the first five tasks.

use std::hint::black_box;

use clamp::arm_tasks::{random_tasks, reaching_prior, run_task, summary};
use clamp::jaco2::collision::FitOptions;
use clamp::jaco2::{load_arm, ArmBody, ArmSpec};
use criterion::{criterion_group, criterion_main, Criterion};

fn arms() -> Vec<(&'static str, ArmBody)> {
    let ur5 = ArmSpec {
        robot: concat!(env!("CARGO_MANIFEST_DIR"), "/examples/ur5.urdf").into(),
        fit: FitOptions::default(),
        ..ArmSpec::default()
    };
    vec![
        ("jaco2", ArmBody::jaco2()),
        ("ur5", load_arm(&ur5, "bench").unwrap()),
    ]
}

fn tasks(c: &mut Criterion) {
    let (prior, room) = reaching_prior(50).unwrap();
    let tasks_per_arm: usize = std::env::var("ARM_TASKS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(100);
    for (name, body) in arms() {
        let tasks = random_tasks(&body, &room, tasks_per_arm, 7);
        let outcomes: Vec<_> = tasks
            .iter()
            .map(|t| run_task(&body, &prior, &room, t).unwrap())
            .collect();
        let (valid, median, p90) = summary(&outcomes);
        eprintln!(
            "arm_tasks {name}: {:.0} % valid of {}, median {:.1} ms, p90 {:.1} ms, median iterations {}",
            100.0 * valid,
            outcomes.len(),
            1e3 * median,
            1e3 * p90,
            {
                let mut it: Vec<usize> = outcomes.iter().map(|o| o.iterations).collect();
                it.sort();
                it[it.len() / 2]
            }
        );
        let retried = outcomes.iter().filter(|o| o.attempts > 1).count();
        let alternative = outcomes.iter().filter(|o| o.endpoints > 0).count();
        eprintln!(
            "  retried {retried} (of them solved between other start and goal configurations: {alternative})"
        );
        for (k, o) in outcomes.iter().enumerate().filter(|(_, o)| !o.valid) {
            eprintln!(
                "  task {k} {:?}: {}",
                tasks[k],
                o.why.as_deref().unwrap_or("")
            );
        }
        let mut group = c.benchmark_group(format!("arm_tasks_{name}"));
        group.sample_size(10);
        group.bench_function("first_five_tasks_n50", |b| {
            b.iter(|| {
                for t in &tasks[..5] {
                    black_box(run_task(&body, &prior, &room, t).unwrap());
                }
            })
        });
        group.finish();
    }
}

criterion_group!(benches, tasks);
criterion_main!(benches);
