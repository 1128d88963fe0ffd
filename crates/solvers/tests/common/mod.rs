//! Shared test fixtures: constant-velocity priors, scenes, registry shortcuts, a dense
//! reference solve and finite-difference Jacobians.
#![allow(dead_code)]

use std::sync::Arc;

use clamp_api::registry::{PluginSpec, Registry};
use clamp_api::{
    ConstraintKind, Factor, FactorGraph, GaussMarkovPrior, Likelihood, MapSolver, Obstacle,
    PointBody, Scene, Shape, Transition,
};
use nalgebra::{DMatrix, DVector, Vector3};

/// A constant-velocity (white-noise-acceleration) prior over `n + 1` states in `d`
/// coordinates, from `p0` with velocity `v0`, total duration 1 s.
pub fn constant_velocity(d: usize, n: usize, p0: &[f64], v0: &[f64], qc: f64) -> GaussMarkovPrior {
    constant_velocity_from(d, n, p0, v0, qc, 1e-4)
}

/// [`constant_velocity`] with the initial state's variance `initial` (each coordinate).
pub fn constant_velocity_from(
    d: usize,
    n: usize,
    p0: &[f64],
    v0: &[f64],
    qc: f64,
    initial: f64,
) -> GaussMarkovPrior {
    let dt = 1.0 / n as f64;
    let dd = 2 * d;
    let mut phi = DMatrix::identity(dd, dd);
    let mut q = DMatrix::zeros(dd, dd);
    for k in 0..d {
        phi[(k, d + k)] = dt;
        q[(k, k)] = qc * dt.powi(3) / 3.0;
        q[(k, d + k)] = qc * dt.powi(2) / 2.0;
        q[(d + k, k)] = qc * dt.powi(2) / 2.0;
        q[(d + k, d + k)] = qc * dt;
    }
    let tr = Transition {
        phi,
        u: DVector::zeros(dd),
        q,
    };
    let mut mean = DVector::zeros(dd);
    for k in 0..d {
        mean[k] = p0[k];
        mean[d + k] = v0[k];
    }
    GaussMarkovPrior::new(
        "test prior",
        (0..d).map(|k| format!("x{k}")).collect(),
        (0..=n).map(|i| i as f64 * dt).collect(),
        mean,
        DMatrix::identity(dd, dd) * initial,
        vec![tr; n],
    )
    .unwrap()
}

/// The prior's mean rollout `μ_{i+1} = Φ μ_i + u` as `D × (N+1)` states.
pub fn mean_rollout(prior: &GaussMarkovPrior) -> DMatrix<f64> {
    let mut x = DMatrix::zeros(prior.state_dim(), prior.steps() + 1);
    x.set_column(0, prior.initial_mean());
    for (i, tr) in prior.transitions().iter().enumerate() {
        let next = &tr.phi * x.column(i) + &tr.u;
        x.set_column(i + 1, &next);
    }
    x
}

/// A likelihood from a command-line word.
pub fn event(word: &str) -> Box<dyn Likelihood> {
    Registry::global()
        .unwrap()
        .likelihood(&PluginSpec::parse_word(word, "--event").unwrap())
        .unwrap()
}

/// A solver from a command-line word.
pub fn solver(word: &str) -> Box<dyn MapSolver> {
    Registry::global()
        .unwrap()
        .solver(&PluginSpec::parse_word(word, "--solver").unwrap())
        .unwrap()
}

/// A list of floats as a `;`-separated parameter value.
pub fn list(v: &[f64]) -> String {
    v.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(";")
}

/// Axis-aligned boxes (centre, full size).
pub fn boxes(items: &[([f64; 3], [f64; 3])]) -> Scene {
    Scene::new(
        items
            .iter()
            .map(|(c, s)| {
                Obstacle::new(
                    None,
                    Shape::Box { size: *s },
                    Vector3::new(c[0], c[1], c[2]),
                    Vector3::zeros(),
                )
                .unwrap()
            })
            .collect(),
    )
}

/// Assemble a graph over `scene` with a point body of radius `radius`.
pub fn graph(
    prior: &GaussMarkovPrior,
    scene: Scene,
    radius: f64,
    events: &[Box<dyn Likelihood>],
) -> FactorGraph {
    clamp_solvers::problem::assemble(
        prior,
        Arc::new(scene),
        Arc::new(PointBody::new(prior.position_dim(), radius)),
        events,
    )
    .unwrap()
}

/// The dense reference: minimiser of the (affine) graph by a dense solve of the full
/// normal equations `(Σ JᵀWᵀWJ) x = −Σ JᵀWᵀW h(0)`.
pub fn dense_minimiser(graph: &FactorGraph) -> DMatrix<f64> {
    let (h, g) = dense_normal_equations(graph, |_| true);
    let x = h.cholesky().unwrap().solve(&(-g));
    DMatrix::from_column_slice(graph.state_dim, graph.num_states, x.as_slice())
}

/// Whether `f` is an equality factor ([`FactorRole::Equality`]).
fn is_equality(f: &dyn Factor) -> bool {
    f.structure().constraint_kind() == Some(ConstraintKind::Equality)
}

/// The dense normal equations `(H, g)` of the (affine) factors of `graph` that `keep`
/// selects, linearised at zero.
fn dense_normal_equations(
    graph: &FactorGraph,
    keep: impl Fn(&dyn Factor) -> bool,
) -> (DMatrix<f64>, DVector<f64>) {
    let d = graph.state_dim;
    let n = d * graph.num_states;
    let mut h = DMatrix::zeros(n, n);
    let mut g = DVector::zeros(n);
    let zero = DMatrix::zeros(d, graph.num_states);
    for f in graph.factors.iter().filter(|f| keep(f.as_ref())) {
        let (full_j, r) = whitened_dense(f.as_ref(), &zero, n, d);
        h += full_j.transpose() * &full_j;
        g += full_j.transpose() * r;
    }
    (h, g)
}

/// The dense reference with the equality factors ([`FactorRole::Equality`]) held at zero:
/// the KKT system `[H Cᵀ; C 0] [x; λ] = [−g; −c(0)]` of the other factors' normal
/// equations and the equality factors' (unwhitened) affine rows, solved by LU.
pub fn dense_constrained_minimiser(graph: &FactorGraph) -> DMatrix<f64> {
    let d = graph.state_dim;
    let n = d * graph.num_states;
    let zero = DMatrix::zeros(d, graph.num_states);
    let (h, g) = dense_normal_equations(graph, |f| !is_equality(f));
    let mut rows: Vec<(DMatrix<f64>, DVector<f64>)> = Vec::new();
    for f in graph.factors.iter().filter(|f| is_equality(f.as_ref())) {
        let m = f.dim();
        let mut r = vec![0.0; m];
        let mut jac = vec![DMatrix::zeros(m, d); f.keys().len()];
        f.evaluate(&zero, &mut r, Some(&mut jac));
        let mut full = DMatrix::zeros(m, n);
        for (j, &k) in jac.iter().zip(f.keys()) {
            full.view_mut((0, k * d), (m, d)).copy_from(j);
        }
        rows.push((full, DVector::from_vec(r)));
    }
    let m: usize = rows.iter().map(|(c, _)| c.nrows()).sum();
    let mut kkt = DMatrix::zeros(n + m, n + m);
    let mut rhs = DVector::zeros(n + m);
    kkt.view_mut((0, 0), (n, n)).copy_from(&h);
    rhs.rows_mut(0, n).copy_from(&(-g));
    let mut at = n;
    for (c, r) in &rows {
        kkt.view_mut((at, 0), (c.nrows(), n)).copy_from(c);
        kkt.view_mut((0, at), (n, c.nrows()))
            .copy_from(&c.transpose());
        rhs.rows_mut(at, c.nrows()).copy_from(&(-r));
        at += c.nrows();
    }
    let x = kkt.lu().solve(&rhs).expect("a regular KKT system");
    DMatrix::from_column_slice(d, n / d, &x.as_slice()[..n])
}

fn whitened_dense(
    f: &dyn Factor,
    x: &DMatrix<f64>,
    n: usize,
    d: usize,
) -> (DMatrix<f64>, DVector<f64>) {
    let m = f.dim();
    let mut r = vec![0.0; m];
    let mut jac = vec![DMatrix::zeros(m, d); f.keys().len()];
    f.evaluate(x, &mut r, Some(&mut jac));
    f.noise().whiten(&mut r);
    let mut full = DMatrix::zeros(m, n);
    for (j, &k) in jac.iter_mut().zip(f.keys()) {
        f.noise().whiten_jacobian(j);
        full.view_mut((0, k * d), (m, d)).copy_from(j);
    }
    (full, DVector::from_vec(r))
}

/// Central finite differences of `eval` (residual of `dim` rows) w.r.t. state `key`.
pub fn numeric_jacobian(
    eval: &dyn Fn(&DMatrix<f64>, &mut [f64]),
    x: &DMatrix<f64>,
    key: usize,
    dim: usize,
    step: f64,
) -> DMatrix<f64> {
    let d = x.nrows();
    let mut out = DMatrix::zeros(dim, d);
    let (mut rp, mut rm) = (vec![0.0; dim], vec![0.0; dim]);
    for c in 0..d {
        let mut xp = x.clone();
        let mut xm = x.clone();
        xp[(c, key)] += step;
        xm[(c, key)] -= step;
        eval(&xp, &mut rp);
        eval(&xm, &mut rm);
        for i in 0..dim {
            out[(i, c)] = (rp[i] - rm[i]) / (2.0 * step);
        }
    }
    out
}

/// Smallest clearance of the states' positions (point body) in `scene`.
pub fn min_clearance(scene: &Scene, states: &DMatrix<f64>, d: usize) -> f64 {
    use clamp_api::SignedDistance;
    (0..states.ncols())
        .map(|i| scene.distance(&PointBody::point(&states.column(i).as_slice()[..d])))
        .fold(f64::INFINITY, f64::min)
}
