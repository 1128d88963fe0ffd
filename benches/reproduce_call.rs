//! The Rust side of the Python bindings' calling overhead (issue 18): the reproduction
//! that `python/benches/reproduce_overhead.py` times through `clamp.reproduce`, done
//! through the library as that call does it — the same prior (the batch learner on the
//! same six closed-form demos, N = 100, computed with the same floating-point operations
//! as the script's numpy, so the same bits), the same two obstacles, start, goal, default
//! `collision-hinge` event, refinement and `gauss-newton` solver. Benched: the setup and
//! solve a Rust caller pays (`Setup::new` + `Setup::solve`), and the same plus the report
//! JSON that the Python call also builds. Before timing, one line prints the solution's
//! cost and iterations, to be compared with the script's.
//!
//! `cargo bench --bench reproduce_call -- --warm-up-time 1 --measurement-time 5`

use std::hint::black_box;
use std::path::Path;
use std::sync::Arc;

use clamp::api::nalgebra::{DMatrix, Vector3};
use clamp::api::registry::{PluginSpec, Registry};
use clamp::api::{Demonstration, GaussMarkovPrior, Obstacle, Scene, Shape};
use clamp::body::ReproductionBody;
use clamp::prior::Preprocessing;
use clamp::reproduction::{report_value, Checks, End, ReportInfo, Reproduction, Request, Setup};
use criterion::{criterion_group, criterion_main, Criterion};

/// The script's demos: `t = 0.02 i`, `i = 0..=100`; demo `k = 0..6` at
/// `(0.5 − 0.25 t + 0.01 (k mod 3) t (2 − t), −0.3 t + 0.004 (k − 2.5) (2 − t) t,
/// 0.2 + 0.025 t + 0.01 k t (2 − t))`: one start and one end, spread between.
fn demos() -> Vec<Demonstration> {
    let t: Vec<f64> = (0..=100).map(|i| 0.02 * i as f64).collect();
    (0..6)
        .map(|k: usize| {
            let m = (k % 3) as f64;
            let k = k as f64;
            let mut x = DMatrix::zeros(3, t.len());
            for (i, &t) in t.iter().enumerate() {
                x[(0, i)] = 0.5 - 0.25 * t + 0.01 * m * t * (2.0 - t);
                x[(1, i)] = -0.3 * t + 0.004 * (k - 2.5) * (2.0 - t) * t;
                x[(2, i)] = 0.2 + 0.025 * t + 0.01 * k * t * (2.0 - t);
            }
            let names = ["x", "y", "z"].map(String::from).to_vec();
            Demonstration::new(format!("demos[{k}]"), names, t.clone(), x, None).unwrap()
        })
        .collect()
}

/// `clamp.learn(demos, steps=100)`: the batch learner, uniform weights.
fn prior(registry: &Registry) -> GaussMarkovPrior {
    let demos = demos();
    let opts = Preprocessing {
        steps: Some(100),
        ..Preprocessing::default()
    };
    let trajectories = clamp::prior::preprocess(&demos, &opts).unwrap();
    let weight = registry
        .weight(&PluginSpec::named("uniform", "weight"))
        .unwrap();
    let weights =
        clamp::weights::weigh_preprocessed(weight.as_ref(), &demos, &trajectories, &Scene::empty())
            .unwrap();
    let learner = registry
        .learner(&PluginSpec::named("batch", "learner"))
        .unwrap();
    learner.learn(&trajectories, &weights).unwrap().prior
}

/// The script's scene: a 0.1 m box at (0.25, −0.3, 0.14) and a 0.05 m sphere at
/// (0.12, −0.45, 0.3), both close enough to the demos that the collision hinge acts.
fn scene() -> Arc<Scene> {
    let place = |shape, p: [f64; 3]| Obstacle::new(None, shape, Vector3::from(p), Vector3::zeros());
    Arc::new(Scene::new(vec![
        place(Shape::Box { size: [0.1; 3] }, [0.25, -0.3, 0.14]).unwrap(),
        place(Shape::Sphere { radius: 0.05 }, [0.12, -0.45, 0.3]).unwrap(),
    ]))
}

/// What one `clamp.reproduce` call solves, up to the report.
struct Call {
    prior: GaussMarkovPrior,
    scene: Arc<Scene>,
    body: ReproductionBody,
    registry: &'static Registry,
}

impl Call {
    fn new() -> Call {
        let registry = clamp::registry().unwrap();
        let prior = prior(registry);
        let mut point = PluginSpec::named("point", "radius");
        point.textual = false;
        point.table.insert("radius".into(), toml::Value::Float(0.0));
        let body = ReproductionBody::resolve(&point, prior.position_dim(), registry).unwrap();
        Call {
            prior,
            scene: scene(),
            body,
            registry,
        }
    }

    /// Check the prior, set up and solve, as the call does (the last two inside
    /// `py.detach`).
    fn solve(&self) -> Reproduction {
        let start = End::position(vec![0.5, 0.0, 0.2], "start", "");
        let goal = End::position(vec![0.0, -0.6, 0.25], "goal", "");
        let mut request = Request::new(Some(start), Some(goal));
        let hinge = PluginSpec::named("collision-hinge", "event");
        request.events = vec![self.registry.likelihood(&hinge).unwrap()];
        let solver = self
            .registry
            .solver(&PluginSpec::named("gauss-newton", "solver"))
            .unwrap();
        clamp::prior::check_rollout(&self.prior).unwrap();
        let mut setup = Setup::new(&self.prior, self.scene.clone(), &self.body, request).unwrap();
        setup.solve(solver.as_ref(), &Checks::default()).unwrap()
    }

    /// The report the call builds (as a JSON value; the dict is made when asked for).
    fn report(&self, done: &Reproduction) -> serde_json::Value {
        let info = ReportInfo {
            body: &self.body,
            qc: None,
            trajectory: Path::new(""),
            end_effector: None,
            seconds: vec![done.report.solve.seconds],
        };
        report_value(done, &info)
    }
}

fn reproduce_call(c: &mut Criterion) {
    let call = Call::new();
    let done = call.solve();
    eprintln!(
        "reproduce_call: N = {}, cost {:?}, {} iterations, valid {}",
        call.prior.steps(),
        done.total_cost(),
        done.report.solve.iterations,
        done.assessment.verdict.valid
    );
    let mut group = c.benchmark_group("reproduce_call/N=100");
    group.bench_function("setup+solve", |b| b.iter(|| black_box(call.solve())));
    group.bench_function("setup+solve+report", |b| {
        b.iter(|| {
            let done = call.solve();
            black_box(call.report(&done))
        })
    });
    group.finish();
}

criterion_group!(benches, reproduce_call);
criterion_main!(benches);
