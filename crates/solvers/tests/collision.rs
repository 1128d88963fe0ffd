//! Scenes where the prior mean passes through obstacles: gauss-newton ends with positive
//! clearance, clarabel-sqp with clearance ≥ ε_hard − 1e-6, and their costs are close.

mod common;

use clamp_api::{FactorGraph, GaussMarkovPrior, Scene};
use clamp_solvers::initial::conditional_mean;
use clamp_solvers::linearize::total_cost;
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
