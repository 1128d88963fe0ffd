//! Whole-arm reproduction bench (issue 6): the JACO2 sweep scenario — N = 50 states
//! (51 with the start), 4 Hermite checks between states, three boxes — solved by
//! `gauss-newton` from the IK of the prior's mean end-effector path (target ≤ 50 ms),
//! the same followed by the no-tunnelling refinement (graph assembly included), the
//! certified clearance of its 35 spheres (target ≤ 2 ms); and, on its own, one
//! linearisation of the whole graph.

#[path = "../tests/support/arm.rs"]
mod arm;

use std::hint::black_box;

use arm::Sweep;
use clamp_api::certificate::{certify_clearance, DEFAULT_TOLERANCE};
use clamp_api::registry::{PluginSpec, Registry};
use clamp_api::{Likelihood, MapSolver};
use clamp_jaco2::{mean_path_ik, Endpoint, IkOptions, JACO2_HOME};
use clamp_solvers::linearize::Linearization;
use clamp_solvers::refine::{refine, RefineParams};
use clamp_solvers::{GaussNewton, GaussNewtonParams};
use criterion::{criterion_group, criterion_main, Criterion};

fn event(word: &str) -> Box<dyn Likelihood> {
    Registry::global()
        .unwrap()
        .likelihood(&PluginSpec::parse_word(word, "--event").unwrap())
        .unwrap()
}

fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(";")
}

fn reproduce(c: &mut Criterion) {
    let sweep = Sweep::new(51, true);
    let events = vec![
        event(&format!("start:position={}", list(&JACO2_HOME))),
        event(&format!(
            "goal:position={}",
            list(sweep.goal_tip.as_slice())
        )),
        event("collision-hinge:epsilon=0.03,sigma=0.005,checks_between=4"),
    ];
    let graph = sweep.graph(&events);
    let initial = mean_path_ik(
        &sweep.robot,
        &sweep.prior,
        Some(&Endpoint::Configuration(JACO2_HOME.to_vec())),
        Some(&Endpoint::Position(sweep.goal_tip)),
        &JACO2_HOME,
        IkOptions::default(),
    )
    .unwrap();
    let solver = GaussNewton::default();
    let s = solver.solve(&graph, &initial).unwrap();
    eprintln!(
        "whole-arm N = 50: {:?} after {} iterations ({} accepted), cost {:.4} -> {:.4}",
        s.report.termination,
        s.report.iterations,
        s.report.cost.len() - 1,
        s.report.cost[0],
        s.report.cost.last().unwrap()
    );
    let mut group = c.benchmark_group("whole_arm");
    group.sample_size(10);
    group.bench_function("gauss_newton_n50_checks4_three_boxes", |b| {
        b.iter(|| black_box(solver.solve(&graph, black_box(&initial)).unwrap()))
    });
    let loose = GaussNewton {
        params: GaussNewtonParams {
            relative_tolerance: 1e-2,
            ..GaussNewtonParams::default()
        },
    };
    let s = loose.solve(&graph, &initial).unwrap();
    eprintln!(
        "relative_tolerance 1e-2: {:?} after {} iterations",
        s.report.termination, s.report.iterations
    );
    group.bench_function("gauss_newton_rel1e-2_n50_checks4_three_boxes", |b| {
        b.iter(|| black_box(loose.solve(&graph, black_box(&initial)).unwrap()))
    });
    // The certificate of the solution and the no-tunnelling refinement after the solve.
    let ctx = clamp_api::EventContext {
        times: sweep.prior.times(),
        names: &(1..=7).map(|k| format!("q{k}")).collect::<Vec<_>>(),
        state_dim: 14,
        sdf: sweep.scene.clone(),
        body: sweep.body.clone(),
    };
    let solved = solver.solve(&graph, &initial).unwrap();
    let cert = certify_clearance(
        &sweep.scene,
        sweep.body.as_ref(),
        &solved.states,
        sweep.prior.times(),
        DEFAULT_TOLERANCE,
    )
    .unwrap()
    .unwrap();
    eprintln!(
        "certificate: min clearance {:.5} m (sphere {}, t = {:.3} s), {} evaluations",
        cert.closest.clearance, cert.closest.sphere, cert.closest.time, cert.evaluations
    );
    group.bench_function("certify_clearance_n50_35_spheres_three_boxes", |b| {
        b.iter(|| {
            black_box(
                certify_clearance(
                    &sweep.scene,
                    sweep.body.as_ref(),
                    black_box(&solved.states),
                    sweep.prior.times(),
                    DEFAULT_TOLERANCE,
                )
                .unwrap(),
            )
        })
    });
    let mut refined_graph = sweep.graph(&events);
    let (r, report) = refine(
        &mut refined_graph,
        solved.clone(),
        &solver,
        &sweep.scene,
        &ctx,
        &events,
        &RefineParams::default(),
    )
    .unwrap();
    eprintln!(
        "refined: {} passes, {} checks, {} iterations in all",
        report.passes,
        report.checks.len(),
        r.report.iterations
    );
    group.bench_function("gauss_newton_refined_n50_checks4_three_boxes", |b| {
        b.iter(|| {
            let mut g = sweep.graph(&events);
            let s = solver.solve(&g, black_box(&initial)).unwrap();
            black_box(
                refine(
                    &mut g,
                    s,
                    &solver,
                    &sweep.scene,
                    &ctx,
                    &events,
                    &RefineParams::default(),
                )
                .unwrap(),
            )
        })
    });
    let mut lin = Linearization::new(&graph);
    group.bench_function("linearize_n50_checks4_three_boxes", |b| {
        b.iter(|| black_box(lin.evaluate(&graph, black_box(&initial), None, true)))
    });
    group.finish();
}

criterion_group!(benches, reproduce);
criterion_main!(benches);
