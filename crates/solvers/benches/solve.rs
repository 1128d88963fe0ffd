//! Solve-time benches: task space (D = 6), three boxes, a start away from the prior's.
//! `gauss-newton` at N = 100 and 250, `clarabel-sqp` at N = 100, growth tables for
//! N = 50..800 (the default solver from the conditional mean, `damping=variance,
//! hinge_retry=true` likewise, and the default solver coarse to fine as `clamp
//! reproduce` runs it: coarse stage, interpolation and fine solve all timed), and the
//! parts of one Gauss-Newton iteration (factor evaluation and assembly vs numeric
//! factorisation and solve; the symbolic analysis on its own).

use std::hint::black_box;
use std::sync::Arc;

use clamp_api::certificate::{certify_clearance, DEFAULT_TOLERANCE};
use clamp_api::registry::{PluginSpec, Registry};
use clamp_api::EventContext;
use clamp_api::{
    Body, FactorGraph, GaussMarkovPrior, Likelihood, MapSolver, Obstacle, PointBody, Scene, Shape,
    SignedDistance, Transition,
};
use clamp_solvers::linear::NormalEquations;
use clamp_solvers::linearize::Linearization;
use clamp_solvers::problem::coarse::{self, Coarsening};
use clamp_solvers::problem::initial::conditional_mean;
use clamp_solvers::refine::{refine, RefineParams};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use nalgebra::{DMatrix, DVector, Vector3};

fn prior(n: usize) -> GaussMarkovPrior {
    let dt = 1.0 / n as f64;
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
    GaussMarkovPrior::new(
        "bench",
        vec!["x".into(), "y".into(), "z".into()],
        (0..=n).map(|i| i as f64 * dt).collect(),
        mean,
        DMatrix::identity(6, 6) * 1e-4,
        vec![tr; n],
    )
    .unwrap()
}

fn scene() -> Scene {
    let b = |c: [f64; 3], s: [f64; 3]| {
        Obstacle::new(
            None,
            Shape::Box { size: s },
            Vector3::from(c),
            Vector3::zeros(),
        )
        .unwrap()
    };
    Scene::new(vec![
        b([0.25, 0.0, 0.02], [0.1, 0.15, 0.15]),
        b([0.5, 0.08, 0.0], [0.15, 0.15, 0.2]),
        b([0.75, -0.05, 0.0], [0.1, 0.15, 0.15]),
    ])
}

/// The growth scene at N = `n`: what `clamp reproduce` assembles, and the graph with its
/// conditional mean.
struct Setup {
    prior: GaussMarkovPrior,
    sdf: Arc<dyn SignedDistance>,
    body: Arc<dyn Body>,
    events: Vec<Box<dyn Likelihood>>,
    graph: FactorGraph,
    x0: DMatrix<f64>,
}

fn setup(n: usize) -> Setup {
    setup_with(n, GROWTH)
}

/// The growth bench's events: start, goal and a stiff collision hinge.
const GROWTH: [&str; 3] = [
    "start:position=0.05;-0.1;0.05",
    "goal:position=1;0.05;0",
    "collision-hinge:epsilon=0.05,sigma=0.005,checks_between=1",
];

/// Issue 16's anchor problem: a start far from the prior's, a goal behind the boxes, a
/// soft hinge (ε = σ = 0.05).
const ANCHOR: [&str; 3] = [
    "start:position=0.70;-0.05;0.10",
    "goal:position=0;-0.69;0.07",
    "collision-hinge:epsilon=0.05,sigma=0.05,checks_between=1",
];

/// The anchor problem from a start between the boxes.
const ANCHOR_BETWEEN: [&str; 3] = [
    "start:position=0.45;-0.05;0.10",
    "goal:position=0;-0.69;0.07",
    "collision-hinge:epsilon=0.05,sigma=0.05,checks_between=1",
];

fn setup_with(n: usize, words: [&str; 3]) -> Setup {
    let r = Registry::global().unwrap();
    let ev = |w: &str| {
        r.likelihood(&PluginSpec::parse_word(w, "bench").unwrap())
            .unwrap()
    };
    let events: Vec<Box<dyn Likelihood>> = words.iter().map(|w| ev(w)).collect();
    let prior = prior(n);
    let sdf: Arc<dyn SignedDistance> = Arc::new(scene());
    let body: Arc<dyn Body> = Arc::new(PointBody::new(3, 0.0));
    let graph =
        clamp_solvers::problem::assemble(&prior, sdf.clone(), body.clone(), &events).unwrap();
    let x0 = conditional_mean(&graph).unwrap();
    Setup {
        prior,
        sdf,
        body,
        events,
        graph,
        x0,
    }
}

fn problem(n: usize) -> (FactorGraph, DMatrix<f64>) {
    let s = setup(n);
    (s.graph, s.x0)
}

fn solver(word: &str) -> Box<dyn MapSolver> {
    Registry::global()
        .unwrap()
        .solver(&PluginSpec::parse_word(word, "bench").unwrap())
        .unwrap()
}

fn solves(c: &mut Criterion) {
    let gn = solver("gauss-newton");
    let sqp = solver("clarabel-sqp:epsilon=0.05");
    for (name, s, n) in [
        ("gauss-newton", &gn, 100),
        ("gauss-newton", &gn, 250),
        ("clarabel-sqp", &sqp, 100),
    ] {
        let (g, x0) = problem(n);
        let r = s.solve(&g, &x0).unwrap().report;
        eprintln!(
            "{name} N={n}: {} iterations, {:?}, cost {:.4}",
            r.iterations,
            r.termination,
            r.cost.last().unwrap()
        );
        c.bench_function(&format!("{name}/N={n}"), |b| {
            b.iter(|| black_box(s.solve(&g, &x0).unwrap()))
        });
    }
}

fn growth(c: &mut Criterion) {
    // The default solver, and the damping metric and hinge retry that keep the
    // iteration count nearly flat in N.
    for (group_name, word) in [
        ("gauss-newton-growth", "gauss-newton"),
        (
            "gauss-newton-growth-variance-retry",
            "gauss-newton:damping=variance,hinge_retry=true",
        ),
    ] {
        let gn = solver(word);
        let mut group = c.benchmark_group(group_name);
        for n in [50, 100, 200, 400, 800] {
            let (g, x0) = problem(n);
            let r = gn.solve(&g, &x0).unwrap().report;
            eprintln!(
                "{group_name} N={n}: {} iterations, {:?}, cost {:.4}",
                r.iterations,
                r.termination,
                r.cost.last().unwrap()
            );
            group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
                b.iter(|| black_box(gn.solve(&g, &x0).unwrap()))
            });
        }
        group.finish();
    }
    let gn = solver("gauss-newton");
    let mut group = c.benchmark_group("coarse-to-fine-growth");
    for n in [50, 100, 200, 250, 400, 800] {
        let s = setup(n);
        let run = || {
            coarse::solve(
                &s.graph,
                &s.prior,
                s.sdf.clone(),
                s.body.clone(),
                &s.events,
                gn.as_ref(),
                Coarsening::Auto,
            )
            .unwrap()
        };
        let staged = run();
        let r = staged.solution.report;
        let stage = staged.stage.as_ref().and_then(|c| c.report.as_ref());
        eprintln!(
            "coarse-to-fine-growth N={n}: coarse {} iterations, fine {} iterations, {:?}, cost {:.4}",
            stage.map_or(0, |c| c.iterations),
            r.iterations,
            r.termination,
            r.cost.last().unwrap()
        );
        group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| black_box(run()))
        });
    }
    group.finish();
}

/// The solve as `clamp reproduce` runs it (coarse to fine by default).
fn reproduce(s: &Setup, solver: &dyn MapSolver) -> clamp_solvers::problem::coarse::Staged {
    coarse::solve(
        &s.graph,
        &s.prior,
        s.sdf.clone(),
        s.body.clone(),
        &s.events,
        solver,
        Coarsening::Auto,
    )
    .unwrap()
}

/// Issue 16 item 5: the default stop against the tight optimum, on the anchor problem from
/// both starts and on the growth scene, N = 50..800, each solved as `clamp reproduce`
/// solves it. Prints the relative gap to the tight optimum (`relative_tolerance = 1e-14`,
/// the lower of its coarse-to-fine and direct solves); times the default.
fn exact_stop(c: &mut Criterion) {
    let gn = solver("gauss-newton");
    let tight =
        solver("gauss-newton:max_iterations=1000,relative_tolerance=1e-14,step_tolerance=1e-16");
    for (family, words) in [
        ("anchor", ANCHOR),
        ("anchor-between", ANCHOR_BETWEEN),
        ("growth", GROWTH),
    ] {
        let mut group = c.benchmark_group(format!("exact-stop/{family}"));
        for n in [50, 100, 200, 400, 800] {
            let s = setup_with(n, words);
            let cost = |r: &clamp_api::SolveReport| *r.cost.last().unwrap();
            let staged = reproduce(&s, gn.as_ref());
            let best = cost(&reproduce(&s, tight.as_ref()).solution.report)
                .min(cost(&tight.solve(&s.graph, &s.x0).unwrap().report));
            let got = cost(&staged.solution.report);
            let stage = staged.stage.as_ref().and_then(|c| c.report.as_ref());
            eprintln!(
                "exact-stop/{family} N={n}: coarse {} + fine {} iterations, {:?}, cost {got:.9}, relative gap {:.2e}",
                stage.map_or(0, |c| c.iterations),
                staged.solution.report.iterations,
                staged.solution.report.termination,
                (got - best) / best.abs(),
            );
            group.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
                b.iter(|| black_box(reproduce(&s, gn.as_ref())))
            });
        }
        group.finish();
    }
}

fn parts(c: &mut Criterion) {
    let (g, x0) = problem(100);
    let mask = vec![true; g.factors.len()];
    let mut group = c.benchmark_group("gauss-newton-parts/N=100");
    group.bench_function("symbolic-analysis", |b| {
        b.iter(|| black_box(NormalEquations::new(&g, mask.clone()).unwrap()))
    });
    let mut ne = NormalEquations::new(&g, mask.clone()).unwrap();
    let mut lin = Linearization::new(&g);
    group.bench_function("evaluate-factors+jacobians", |b| {
        b.iter(|| black_box(lin.evaluate(&g, &x0, None, true)))
    });
    lin.evaluate(&g, &x0, None, true);
    group.bench_function("assemble-normal-equations", |b| {
        b.iter(|| ne.assemble(&g, &lin))
    });
    ne.assemble(&g, &lin);
    let mut step = vec![0.0; ne.size()];
    group.bench_function("numeric-cholesky+solve", |b| {
        b.iter(|| {
            assert!(ne.factor(1e-6, 1e-12));
            ne.solve_step(&mut step);
            black_box(step[0])
        })
    });
    group.bench_function("evaluate-cost-only", |b| {
        b.iter(|| black_box(lin.evaluate(&g, &x0, None, false)))
    });
    group.finish();
}

fn certified(c: &mut Criterion) {
    let gn = solver("gauss-newton");
    let s = setup(100);
    let exact = scene();
    let solved = gn.solve(&s.graph, &s.x0).unwrap();
    let times = s.prior.times();
    let cert = certify_clearance(
        &exact,
        s.body.as_ref(),
        &solved.states,
        times,
        DEFAULT_TOLERANCE,
    )
    .unwrap()
    .unwrap();
    eprintln!(
        "certificate N=100: min clearance {:.5} m at t = {:.4} s, {} evaluations",
        cert.closest.clearance, cert.closest.time, cert.evaluations
    );
    let mut group = c.benchmark_group("certified/N=100");
    group.bench_function("certify-clearance", |b| {
        b.iter(|| {
            black_box(
                certify_clearance(
                    &exact,
                    s.body.as_ref(),
                    black_box(&solved.states),
                    times,
                    DEFAULT_TOLERANCE,
                )
                .unwrap(),
            )
        })
    });
    let ctx = EventContext {
        times,
        names: s.prior.names(),
        state_dim: 6,
        sdf: s.sdf.clone(),
        body: s.body.clone(),
    };
    let run = || {
        let mut g =
            clamp_solvers::problem::assemble(&s.prior, s.sdf.clone(), s.body.clone(), &s.events)
                .unwrap();
        let solved = gn.solve(&g, &s.x0).unwrap();
        refine(
            &mut g,
            solved,
            gn.as_ref(),
            &exact,
            &ctx,
            &s.events,
            &RefineParams::default(),
        )
        .unwrap()
    };
    let (r, report) = run();
    eprintln!(
        "gauss-newton refined N=100: {} passes, {} checks, {} iterations",
        report.passes,
        report.checks.len(),
        r.report.iterations
    );
    group.bench_function("gauss-newton+refine", |b| b.iter(|| black_box(run())));
    group.bench_function("gauss-newton (assembly included)", |b| {
        b.iter(|| {
            let g = clamp_solvers::problem::assemble(
                &s.prior,
                s.sdf.clone(),
                s.body.clone(),
                &s.events,
            )
            .unwrap();
            black_box(gn.solve(&g, &s.x0).unwrap())
        })
    });
    group.finish();
}

criterion_group!(benches, solves, growth, exact_stop, parts, certified);
criterion_main!(benches);
