//! clarabel-sqp with the Lagrangian's curvature (`curvature=lagrangian`, default) and
//! without (`none`) reach the same solution of collision scenes — the same final cost
//! and clearance ≥ ε_hard − 1e-6 — and the curved subproblems need no more steps.

mod common;

use clamp_api::Scene;
use clamp_solvers::problem::initial::conditional_mean;
use common::*;

const EPS: f64 = 0.05;

fn scenes() -> Vec<(Scene, usize)> {
    vec![
        (boxes(&[([0.5, 0.03, 0.02], [0.2, 0.2, 0.2])]), 25),
        // A slalom: the straight line clips one box from above, the next from below.
        (
            boxes(&[
                ([0.3, 0.08, 0.0], [0.2, 0.2, 0.2]),
                ([0.7, -0.07, 0.02], [0.15, 0.2, 0.2]),
            ]),
            25,
        ),
        // The bench's three boxes (the path wraps round box edges).
        (
            boxes(&[
                ([0.25, 0.0, 0.02], [0.1, 0.15, 0.15]),
                ([0.5, 0.08, 0.0], [0.15, 0.15, 0.2]),
                ([0.75, -0.05, 0.0], [0.1, 0.15, 0.15]),
            ]),
            60,
        ),
    ]
}

#[test]
fn the_curved_subproblems_reach_the_same_solution_in_no_more_steps() {
    for (k, (scene, n)) in scenes().into_iter().enumerate() {
        let prior = constant_velocity(3, n, &[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], 1.0);
        let events = vec![
            event("start:position=0.05;-0.1;0.05"),
            event("goal:position=1;0.05;0"),
            event(&format!(
                "collision-hinge:epsilon={EPS},sigma=0.005,checks_between=1"
            )),
        ];
        let g = graph(&prior, scene.clone(), 0.0, &events);
        let x0 = conditional_mean(&g).unwrap();
        let run = |word: &str| {
            let s = solver(word).solve(&g, &x0).unwrap();
            assert!(s.report.converged, "scene {k}, {word}: {:?}", s.report);
            let c = min_clearance(&scene, &s.states, 3);
            assert!(c >= EPS - 1e-6, "scene {k}, {word}: clearance {c}");
            assert!(*s.report.constraint_violation.last().unwrap() <= 1e-7);
            s
        };
        let curved = run(&format!("clarabel-sqp:epsilon={EPS}"));
        let plain = run(&format!("clarabel-sqp:epsilon={EPS},curvature=none"));
        let (a, b) = (
            *curved.report.cost.last().unwrap(),
            *plain.report.cost.last().unwrap(),
        );
        assert!(
            (a - b).abs() <= 1e-6 * b,
            "scene {k}: costs {a} (curved) and {b} (plain)"
        );
        assert!(
            curved.report.iterations <= plain.report.iterations,
            "scene {k}: {} curved steps, {} plain",
            curved.report.iterations,
            plain.report.iterations
        );
        eprintln!(
            "scene {k}: curved {} steps, cost {a:.10}; plain {} steps, cost {b:.10}",
            curved.report.iterations, plain.report.iterations
        );
    }
}
