//! The default `gauss-newton` stop is exact (issue 16): solved as `clamp reproduce` solves
//! them (coarse to fine by default), the anchor problem from both starts and the growth
//! scene end within 1e-5 of the cost that tight tolerances reach, N = 50 … 800 (the
//! bench group `exact-stop` times the same problems).

mod common;

use std::sync::Arc;

use clamp_api::{Body, GaussMarkovPrior, Likelihood, MapSolver, PointBody, Scene, SignedDistance};
use clamp_solvers::problem::coarse::{self, Coarsening};
use clamp_solvers::problem::initial::conditional_mean;
use common::*;

fn three_boxes() -> Scene {
    boxes(&[
        ([0.25, 0.0, 0.02], [0.1, 0.15, 0.15]),
        ([0.5, 0.08, 0.0], [0.15, 0.15, 0.2]),
        ([0.75, -0.05, 0.0], [0.1, 0.15, 0.15]),
    ])
}

/// The cost the solve of `solver` ends at, coarse to fine as `coarsening` says.
fn final_cost(
    prior: &GaussMarkovPrior,
    events: &[Box<dyn Likelihood>],
    solver: &dyn MapSolver,
    coarsening: Coarsening,
) -> (f64, bool) {
    let scene = three_boxes();
    let g = graph(prior, scene.clone(), 0.0, events);
    let sdf: Arc<dyn SignedDistance> = Arc::new(scene);
    let body: Arc<dyn Body> = Arc::new(PointBody::new(prior.position_dim(), 0.0));
    let staged = coarse::solve(&g, prior, sdf, body, events, solver, coarsening).unwrap();
    let r = staged.solution.report;
    (*r.cost.last().unwrap(), r.converged)
}

#[test]
fn the_default_stop_ends_within_1e_5_of_the_tight_optimum() {
    let families: [(&str, [&str; 3]); 3] = [
        (
            "anchor",
            [
                "start:position=0.70;-0.05;0.10",
                "goal:position=0;-0.69;0.07",
                "collision-hinge:epsilon=0.05,sigma=0.05,checks_between=1",
            ],
        ),
        (
            "anchor from between the boxes",
            [
                "start:position=0.45;-0.05;0.10",
                "goal:position=0;-0.69;0.07",
                "collision-hinge:epsilon=0.05,sigma=0.05,checks_between=1",
            ],
        ),
        (
            "growth",
            [
                "start:position=0.05;-0.1;0.05",
                "goal:position=1;0.05;0",
                "collision-hinge:epsilon=0.05,sigma=0.005,checks_between=1",
            ],
        ),
    ];
    let default = solver("gauss-newton");
    let tight =
        solver("gauss-newton:max_iterations=1000,relative_tolerance=1e-14,step_tolerance=1e-16");
    for (name, words) in families {
        let events: Vec<Box<dyn Likelihood>> = words.iter().map(|w| event(w)).collect();
        for n in [50, 100, 200, 400, 800] {
            let prior = constant_velocity(3, n, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
            let (got, converged) = final_cost(&prior, &events, default.as_ref(), Coarsening::Auto);
            assert!(converged, "{name} N={n}");
            // The tight optimum: the lower of its coarse-to-fine and direct solves (a
            // non-convex problem: both must be local optima of the same basin here).
            let (c2f, _) = final_cost(&prior, &events, tight.as_ref(), Coarsening::Auto);
            let g = graph(&prior, three_boxes(), 0.0, &events);
            let direct = tight.solve(&g, &conditional_mean(&g).unwrap()).unwrap();
            let best = c2f.min(*direct.report.cost.last().unwrap());
            let gap = (got - best) / best;
            assert!(
                gap <= 1e-5,
                "{name} N={n}: {got} against {best} ({gap:.2e})"
            );
            // Not a different, lower basin either (which would hide a loose stop).
            assert!(gap > -1e-5, "{name} N={n}: {got} below the tight {best}");
        }
    }
}
