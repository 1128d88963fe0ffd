//! Scenes where the prior mean passes through obstacles: gauss-newton ends with positive
//! clearance, clarabel-sqp with clearance ≥ ε_hard − 1e-6, and their costs are close.

mod common;

use clamp_api::{FactorGraph, GaussMarkovPrior, Scene};
use clamp_solvers::linearize::total_cost;
use clamp_solvers::problem::initial::conditional_mean;
use common::*;

const EPS: f64 = 0.05;

fn problem(scene: Scene) -> (GaussMarkovPrior, FactorGraph) {
    let prior = constant_velocity(3, 25, &[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], 1.0);
    let events = vec![
        event("start:position=0;0;0"),
        event("goal:position=1;0;0"),
        event(&format!(
            "collision-hinge:epsilon={EPS},sigma=0.005,checks_between=2"
        )),
    ];
    let g = graph(&prior, scene.clone(), 0.0, &events);
    (prior, g)
}

fn scenes() -> Vec<Scene> {
    vec![
        boxes(&[([0.5, 0.03, 0.02], [0.2, 0.2, 0.2])]),
        // A slalom: the straight line clips one box from above, the next from below.
        boxes(&[
            ([0.3, 0.08, 0.0], [0.2, 0.2, 0.2]),
            ([0.7, -0.07, 0.02], [0.15, 0.2, 0.2]),
        ]),
    ]
}

#[test]
fn both_solvers_leave_the_obstacles_at_similar_cost() {
    for scene in scenes() {
        let (_, g) = problem(scene.clone());
        let x0 = conditional_mean(&g).unwrap();
        assert!(
            min_clearance(&scene, &x0, 3) < 0.0,
            "the prior mean must collide"
        );

        let gn = solver("gauss-newton").solve(&g, &x0).unwrap();
        assert!(gn.report.converged, "{:?}", gn.report);
        assert!(
            gn.report.cost.windows(2).all(|w| w[1] <= w[0]),
            "{:?}",
            gn.report.cost
        );
        let c_gn = min_clearance(&scene, &gn.states, 3);
        assert!(c_gn > 0.0, "gauss-newton clearance {c_gn}");
        // The other damping metric and the one-sided retry reach the same minimum.
        for word in [
            "gauss-newton:damping=variance",
            "gauss-newton:hinge_retry=true",
            "gauss-newton:damping=variance,hinge_retry=true",
        ] {
            let s = solver(word).solve(&g, &x0).unwrap();
            assert!(s.report.converged, "{word}: {:?}", s.report);
            assert!(
                s.report.cost.windows(2).all(|w| w[1] <= w[0]),
                "{word}: {:?}",
                s.report.cost
            );
            let c = min_clearance(&scene, &s.states, 3);
            assert!(c > 0.0, "{word}: clearance {c}");
            let (a, b) = (total_cost(&g, &gn.states), total_cost(&g, &s.states));
            assert!((a - b).abs() <= 0.01 * a, "{word}: cost {b} against {a}");
        }

        let sqp = solver(&format!("clarabel-sqp:epsilon={EPS}"))
            .solve(&g, &x0)
            .unwrap();
        assert!(sqp.report.converged, "{:?}", sqp.report);
        let c_sqp = min_clearance(&scene, &sqp.states, 3);
        assert!(c_sqp >= EPS - 1e-6, "clarabel-sqp clearance {c_sqp}");
        assert_eq!(sqp.report.constraint_violation.len(), sqp.report.cost.len());

        let (a, b) = (total_cost(&g, &gn.states), total_cost(&g, &sqp.states));
        assert!(
            (a - b).abs() <= 0.05 * a.max(b),
            "costs differ: gauss-newton {a}, clarabel-sqp {b}"
        );
    }
}

/// The growth bench's scene at N = 400 (three boxes, a start away from the prior's):
/// the prior-variance damping with the one-sided retry reaches the default's minimum in
/// fewer iterations (measured 13 against 24: Marquardt's damping of the smooth modes
/// grows with N, and long steps run into obstacles none of whose rows were on).
#[test]
fn variance_damping_with_retry_takes_fewer_iterations_at_large_n() {
    let n = 400;
    let prior = constant_velocity(3, n, &[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], 1.0);
    let scene = boxes(&[
        ([0.25, 0.0, 0.02], [0.1, 0.15, 0.15]),
        ([0.5, 0.08, 0.0], [0.15, 0.15, 0.2]),
        ([0.75, -0.05, 0.0], [0.1, 0.15, 0.15]),
    ]);
    let events = vec![
        event("start:position=0.05;-0.1;0.05"),
        event("goal:position=1;0.05;0"),
        event("collision-hinge:epsilon=0.05,sigma=0.005,checks_between=1"),
    ];
    let g = graph(&prior, scene.clone(), 0.0, &events);
    let x0 = conditional_mean(&g).unwrap();
    let default = solver("gauss-newton").solve(&g, &x0).unwrap();
    let flat = solver("gauss-newton:damping=variance,hinge_retry=true")
        .solve(&g, &x0)
        .unwrap();
    assert!(default.report.converged && flat.report.converged);
    assert!(
        flat.report.iterations < default.report.iterations,
        "{} against {}",
        flat.report.iterations,
        default.report.iterations
    );
    let (a, b) = (
        total_cost(&g, &default.states),
        total_cost(&g, &flat.states),
    );
    assert!((a - b).abs() <= 1e-3 * a, "cost {b} against {a}");
    assert!(min_clearance(&scene, &flat.states, 3) > 0.0);
}
