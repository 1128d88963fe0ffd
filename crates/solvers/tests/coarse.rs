//! Coarse-to-fine solves: the coarse grid's prior is the fine prior's exact marginal and
//! its interpolation the exact conditional mean (both against dense Gaussians), the
//! stride rule, and solves that end where the direct ones do.

mod common;

use std::sync::Arc;

use clamp_api::{
    Body, EventContext, Factor, FactorGraph, GaussMarkovPrior, InputKind, Likelihood, Location,
    MapSolver, PointBody, Result, Scene, SignedDistance, Solution, Transition,
};
use clamp_solvers::problem::coarse::{self, CoarseGrid, CoarseStage, Coarsening};
use clamp_solvers::problem::initial::conditional_mean;
use common::*;
use nalgebra::{DMatrix, DVector};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

/// A random linear time-varying prior: `d` coordinates, `n` steps.
fn random_prior(d: usize, n: usize, seed: u64) -> GaussMarkovPrior {
    let dd = 2 * d;
    let mut rng = StdRng::seed_from_u64(seed);
    let mut rnd = |s: f64| rng.random_range(-s..s);
    let transitions = (0..n)
        .map(|_| {
            let phi = DMatrix::identity(dd, dd) + DMatrix::from_fn(dd, dd, |_, _| rnd(0.15));
            let a = DMatrix::from_fn(dd, dd, |_, _| rnd(0.1));
            Transition {
                phi,
                u: DVector::from_fn(dd, |_, _| rnd(0.05)),
                q: &a * a.transpose() + DMatrix::identity(dd, dd) * 1e-3,
            }
        })
        .collect();
    let a = DMatrix::from_fn(dd, dd, |_, _| rnd(0.1));
    GaussMarkovPrior::new(
        "random prior",
        (0..d).map(|k| format!("x{k}")).collect(),
        (0..=n)
            .map(|i| 0.1 * i as f64 + 0.01 * (i * i) as f64)
            .collect(),
        DVector::from_fn(dd, |_, _| rnd(1.0)),
        &a * a.transpose() + DMatrix::identity(dd, dd) * 1e-2,
        transitions,
    )
    .unwrap()
}

/// The dense joint Gaussian of all states: mean `(N+1)D` and covariance.
fn joint(prior: &GaussMarkovPrior) -> (DVector<f64>, DMatrix<f64>) {
    let d = prior.state_dim();
    let k = prior.steps() + 1;
    let mut mean = DVector::zeros(k * d);
    let mut cov = DMatrix::zeros(k * d, k * d);
    mean.rows_mut(0, d).copy_from(prior.initial_mean());
    cov.view_mut((0, 0), (d, d)).copy_from(prior.initial_cov());
    for (i, t) in prior.transitions().iter().enumerate() {
        let m = &t.phi * mean.rows(i * d, d) + &t.u;
        mean.rows_mut((i + 1) * d, d).copy_from(&m);
        // Cov(x_{i+1}, x_j) = Φ Cov(x_i, x_j) for j ≤ i; the diagonal block adds Q.
        let rows = &t.phi * cov.view((i * d, 0), (d, (i + 1) * d));
        cov.view_mut(((i + 1) * d, 0), (d, (i + 1) * d))
            .copy_from(&rows);
        cov.view_mut((0, (i + 1) * d), ((i + 1) * d, d))
            .copy_from(&rows.transpose());
        let diag = rows.view((0, i * d), (d, d)) * t.phi.transpose() + &t.q;
        cov.view_mut(((i + 1) * d, (i + 1) * d), (d, d))
            .copy_from(&diag);
    }
    (mean, cov)
}

/// Rows (and columns) of the blocks of `states`.
fn block_rows(states: &[usize], d: usize) -> Vec<usize> {
    states.iter().flat_map(|&s| (s * d)..(s * d + d)).collect()
}

fn max_rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    let scale = b.amax().max(1.0);
    (a - b).amax() / scale
}

#[test]
fn the_coarse_prior_is_the_exact_marginal() {
    for (d, n, stride) in [
        (2, 12, 3),
        (2, 13, 4),
        (2, 17, 5),
        (2, 9, 9),
        (2, 10, 1),
        (7, 11, 4),
    ] {
        let fine = random_prior(d, n, n as u64);
        let grid = CoarseGrid::new(&fine, stride).unwrap();
        let knots = grid.knots().to_vec();
        assert_eq!(knots[0], 0);
        assert_eq!(*knots.last().unwrap(), n);
        assert!(knots
            .windows(2)
            .all(|w| w[1] > w[0] && w[1] - w[0] <= stride));
        let d = fine.state_dim();
        let (mean, cov) = joint(&fine);
        let (cmean, ccov) = joint(grid.prior());
        let rows = block_rows(&knots, d);
        let sub_mean = DMatrix::from_fn(rows.len(), 1, |r, _| mean[rows[r]]);
        let sub_cov = DMatrix::from_fn(rows.len(), rows.len(), |r, c| cov[(rows[r], rows[c])]);
        let cm = DMatrix::from_column_slice(cmean.len(), 1, cmean.as_slice());
        assert!(max_rel(&cm, &sub_mean) < 1e-12, "N = {n}, s = {stride}");
        assert!(max_rel(&ccov, &sub_cov) < 1e-12, "N = {n}, s = {stride}");
        let times: Vec<f64> = knots.iter().map(|&k| fine.times()[k]).collect();
        assert_eq!(grid.prior().times(), &times[..]);
    }
}

#[test]
fn interpolation_is_the_exact_conditional_mean() {
    let mut rng = StdRng::seed_from_u64(11);
    // (17, 5): a last interval of two steps, one state inside; d = 7: the arm's D = 14.
    for (d, n, stride) in [(2, 12, 3), (2, 13, 4), (2, 17, 5), (2, 9, 9), (7, 11, 4)] {
        let fine = random_prior(d, n, 100 + n as u64);
        let grid = CoarseGrid::new(&fine, stride).unwrap();
        let d = fine.state_dim();
        let knots = grid.knots().to_vec();
        let xk = DMatrix::from_fn(d, knots.len(), |_, _| rng.random_range(-1.0..1.0));
        let x = grid.interpolate(&xk).unwrap();
        // E[x_I | x_K] = μ_I + Σ_IK Σ_KK⁻¹ (x_K − μ_K).
        let (mean, cov) = joint(&fine);
        let kr = block_rows(&knots, d);
        let others: Vec<usize> = (0..=n).filter(|i| !knots.contains(i)).collect();
        let ir = block_rows(&others, d);
        let s_kk = DMatrix::from_fn(kr.len(), kr.len(), |r, c| cov[(kr[r], kr[c])]);
        let s_ik = DMatrix::from_fn(ir.len(), kr.len(), |r, c| cov[(ir[r], kr[c])]);
        let dev = DVector::from_fn(kr.len(), |r, _| xk[(r % d, r / d)] - mean[kr[r]]);
        let cond = s_ik * s_kk.cholesky().unwrap().solve(&dev);
        for (o, &i) in others.iter().enumerate() {
            for r in 0..d {
                let want = mean[i * d + r] + cond[o * d + r];
                assert!(
                    (x[(r, i)] - want).abs() < 1e-9 * want.abs().max(1.0),
                    "N = {n}, s = {stride}, state {i}: {} vs {want}",
                    x[(r, i)]
                );
            }
        }
        for (c, &k) in knots.iter().enumerate() {
            assert_eq!(x.column(k), xk.column(c), "knot {k} is kept as given");
        }
    }
}

#[test]
fn the_stride_rule_and_its_parser() {
    assert_eq!(Coarsening::default(), Coarsening::Auto);
    for (steps, want) in [
        (50, None),
        (199, None),
        (200, Some(8)),
        (250, Some(10)),
        (400, Some(16)),
        (800, Some(32)),
        (801, Some(33)),
    ] {
        assert_eq!(Coarsening::Auto.stride(steps), want, "{steps}");
    }
    assert_eq!(Coarsening::Off.stride(800), None);
    assert_eq!(Coarsening::Stride(1).stride(800), None);
    assert_eq!(Coarsening::Stride(4).stride(7), None);
    assert_eq!(Coarsening::Stride(4).stride(8), Some(4));
    assert_eq!(Coarsening::Stride(usize::MAX).stride(800), None);
    assert_eq!(
        Coarsening::Stride(usize::MAX / 2 + 1).stride(usize::MAX),
        None
    );
    let parse = |t: &str| Coarsening::parse(t, "--coarse", Location::Whole);
    for c in [Coarsening::Off, Coarsening::Auto, Coarsening::Stride(8)] {
        assert_eq!(parse(&c.to_string()).unwrap(), c);
    }
    assert_eq!(parse(" 8 ").unwrap(), Coarsening::Stride(8));
    for bad in ["0", "-2", "x", "2.5", ""] {
        let e = parse(bad).unwrap_err().to_string();
        assert!(e.contains("--coarse") && e.contains("expected"), "{e}");
    }
}

#[test]
fn interpolate_refuses_the_wrong_shape() {
    let fine = random_prior(1, 8, 5);
    let grid = CoarseGrid::new(&fine, 2).unwrap();
    assert!(grid.interpolate(&DMatrix::zeros(2, 4)).is_err());
    assert!(grid.interpolate(&DMatrix::zeros(3, 5)).is_err());
    assert!(CoarseGrid::new(&fine, 0).is_err());
    assert!(CoarseGrid::new(&fine, 9).is_err());
}

/// `coarse::solve` of `graph`, the problem of `prior` and `events` in `scene` for a
/// point body.
fn solve_c2f(
    graph: &FactorGraph,
    prior: &GaussMarkovPrior,
    scene: &Scene,
    events: &[Box<dyn Likelihood>],
    solver: &dyn MapSolver,
    coarsening: Coarsening,
) -> (Solution, Option<CoarseStage>) {
    let sdf: Arc<dyn SignedDistance> = Arc::new(scene.clone());
    let body: Arc<dyn Body> = Arc::new(PointBody::new(prior.position_dim(), 0.0));
    let staged = coarse::solve(graph, prior, sdf, body, events, solver, coarsening).unwrap();
    (staged.solution, staged.stage)
}

/// A problem whose hinges stay off everywhere is quadratic: the coarse-to-fine solve
/// must still land on the dense closed form.
#[test]
fn a_problem_clear_of_obstacles_ends_at_the_closed_form() {
    let prior = constant_velocity(3, 60, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
    let events = linear_and_hinge();
    let scene = boxes(&[([0.5, 0.0, 3.0], [0.2, 0.2, 0.2])]);
    let g = graph(&prior, scene.clone(), 0.0, &events);
    let linear: Vec<Box<dyn Likelihood>> = linear_and_hinge().into_iter().take(3).collect();
    let want = dense_minimiser(&graph(&prior, scene.clone(), 0.0, &linear));
    // Gauss-Newton's default tolerances stop within a micrometre, tight ones reach the
    // closed form; the SQP (end points soft: the dense reference's problem) reaches it.
    for (word, tol) in [
        ("gauss-newton", 1e-5),
        ("gauss-newton:relative_tolerance=1e-14", 1e-8),
        ("clarabel-sqp:endpoints=soft", 1e-8),
    ] {
        let s = solver(word);
        let (sol, stage) = solve_c2f(
            &g,
            &prior,
            &scene,
            &events,
            s.as_ref(),
            Coarsening::Stride(4),
        );
        let stage = stage.expect("a coarse stage ran");
        assert_eq!((stage.stride, stage.states), (4, 16), "{word}");
        assert!(stage.report.as_ref().unwrap().converged, "{word}");
        assert!(sol.report.converged, "{word}: {:?}", sol.report);
        let err = (&sol.states - &want).amax();
        assert!(err < tol, "{word}: {err}");
    }
}

/// Start, goal, a via-point and the collision hinge.
fn linear_and_hinge() -> Vec<Box<dyn Likelihood>> {
    vec![
        event("start:position=0.1;0.2;0"),
        event("goal:position=1;-0.1;0.1"),
        event("via-point:t=0.37,position=0.5;0.3;0.1,sigma=0.01"),
        event("collision-hinge:epsilon=0.05,sigma=0.01,checks_between=1"),
    ]
}

/// The growth bench's scene (three boxes the prior mean runs through).
fn three_boxes() -> Scene {
    boxes(&[
        ([0.25, 0.0, 0.02], [0.1, 0.15, 0.15]),
        ([0.5, 0.08, 0.0], [0.15, 0.15, 0.2]),
        ([0.75, -0.05, 0.0], [0.1, 0.15, 0.15]),
    ])
}

fn growth_events() -> Vec<Box<dyn Likelihood>> {
    vec![
        event("start:position=0.05;-0.1;0.05"),
        event("goal:position=1;0.05;0"),
        event("collision-hinge:epsilon=0.05,sigma=0.005,checks_between=1"),
    ]
}

#[test]
fn coarse_to_fine_reaches_the_direct_minimum_in_fewer_fine_iterations() {
    let prior = constant_velocity(3, 400, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
    let events = growth_events();
    let scene = three_boxes();
    let g = graph(&prior, scene.clone(), 0.0, &events);
    let gn = solver("gauss-newton");
    let x0 = conditional_mean(&g).unwrap();
    assert!(
        min_clearance(&scene, &x0, 3) < 0.0,
        "the prior mean must collide"
    );
    let direct = gn.solve(&g, &x0).unwrap();
    let (sol, stage) = solve_c2f(&g, &prior, &scene, &events, gn.as_ref(), Coarsening::Auto);
    let r = &sol.report;
    assert!(r.converged, "{r:?}");
    assert!(r.cost.windows(2).all(|w| w[1] <= w[0]), "{:?}", r.cost);
    let stage = stage.unwrap();
    assert_eq!((stage.stride, stage.states), (16, 26));
    assert!(stage.report.as_ref().unwrap().converged);
    assert!(stage.seconds <= r.seconds);
    assert!(min_clearance(&scene, &sol.states, 3) > 0.0);
    let (c, cd) = (*r.cost.last().unwrap(), *direct.report.cost.last().unwrap());
    assert!(
        (c - cd).abs() < 0.01 * cd,
        "coarse-to-fine {c} vs direct {cd}"
    );
    assert!(
        r.iterations < direct.report.iterations,
        "fine iterations {} vs direct {}",
        r.iterations,
        direct.report.iterations
    );
}

#[test]
fn the_sqp_solves_coarse_to_fine_with_hard_clearance() {
    let prior = constant_velocity(3, 100, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
    let events = growth_events();
    let scene = three_boxes();
    let g = graph(&prior, scene.clone(), 0.0, &events);
    let sqp = solver("clarabel-sqp:epsilon=0.05");
    let (sol, stage) = solve_c2f(
        &g,
        &prior,
        &scene,
        &events,
        sqp.as_ref(),
        Coarsening::Stride(2),
    );
    assert!(sol.report.converged, "{:?}", sol.report);
    assert_eq!(stage.unwrap().states, 51);
    let c = min_clearance(&scene, &sol.states, 3);
    assert!(c >= 0.05 - 1e-6, "clearance {c}");
}

/// A test event that only accepts the fine grid: its coarse problem cannot be built.
struct FineOnly(usize);

impl Likelihood for FineOnly {
    fn factors(&self, ctx: &EventContext<'_>) -> Result<Vec<Box<dyn Factor>>> {
        if ctx.times.len() != self.0 {
            return Err(clamp_api::Error::input(
                "fine-only",
                Location::Whole,
                InputKind::InvalidValue,
                "this event wants the fine grid",
            ));
        }
        Ok(Vec::new())
    }
}

#[test]
fn a_coarse_stage_that_cannot_be_built_falls_back_to_the_direct_solve() {
    let prior = constant_velocity(3, 200, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
    let mut events = growth_events();
    events.push(Box::new(FineOnly(201)));
    let scene = three_boxes();
    let g = graph(&prior, scene.clone(), 0.0, &events);
    let gn = solver("gauss-newton");
    let direct = gn.solve(&g, &conditional_mean(&g).unwrap()).unwrap();
    let (sol, stage) = solve_c2f(&g, &prior, &scene, &events, gn.as_ref(), Coarsening::Auto);
    let stage = stage.unwrap();
    assert!(stage.report.is_none());
    assert_eq!((stage.stride, stage.states), (8, 26));
    let why = stage.skipped.as_deref().unwrap();
    assert!(why.contains("fine grid"), "{why}");
    assert_eq!(sol.states, direct.states);
    // Off, and a problem too small to coarsen, report no stage at all.
    for (c, n) in [(Coarsening::Off, 200), (Coarsening::Auto, 150)] {
        let p = constant_velocity(3, n, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
        let ev = growth_events();
        let g = graph(&p, three_boxes(), 0.0, &ev);
        let (s, stage) = solve_c2f(&g, &p, &three_boxes(), &ev, gn.as_ref(), c);
        assert!(stage.is_none());
        assert!(s.report.converged);
    }
}
