//! The sparse normal equations against a dense nalgebra assembly and solve, on a graph
//! with prior, affine events and collision factors, at random (seeded) states.

mod common;

use clamp_solvers::linear::NormalEquations;
use clamp_solvers::linearize::Linearization;
use common::*;
use nalgebra::{DMatrix, DVector};
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};

#[test]
fn sparse_assembly_and_damped_solve_match_dense() {
    let prior = constant_velocity(3, 12, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
    let scene = boxes(&[([0.5, 0.0, 0.0], [0.3, 0.3, 0.3])]);
    let events = vec![
        event("start:position=0;0;0"),
        event("goal:position=1;0;0,zero_velocity=true"),
        event("via-point:t=0.3,position=0.3;0.1;0"),
        event("collision-hinge:epsilon=0.2,sigma=0.05,checks_between=2"),
    ];
    let g = graph(&prior, scene, 0.0, &events);
    let d = g.state_dim;
    let n = d * g.num_states;
    let mut rng = StdRng::seed_from_u64(3);
    let x = DMatrix::from_fn(d, g.num_states, |_, _| rng.random_range(-0.2..1.0));

    let mut lin = Linearization::new(&g);
    lin.evaluate(&g, &x, None, true);
    let mut ne = NormalEquations::new(&g, vec![true; g.factors.len()]).unwrap();
    ne.assemble(&g, &lin);

    // Dense JᵀJ and Jᵀr from the same whitened blocks.
    let mut h = DMatrix::<f64>::zeros(n, n);
    let mut grad = DVector::<f64>::zeros(n);
    for (k, f) in g.factors.iter().enumerate() {
        let m = f.dim();
        let mut full = DMatrix::zeros(m, n);
        for (p, &key) in f.keys().iter().enumerate() {
            full.view_mut((0, key * d), (m, d))
                .copy_from_slice(lin.jacobian(k, p));
        }
        let r = DVector::from_column_slice(lin.residual(k));
        h += full.transpose() * &full;
        grad += full.transpose() * r;
    }
    let (col_ptr, row_idx) = ne.pattern();
    let mut sparse = DMatrix::<f64>::zeros(n, n);
    for c in 0..n {
        let range = col_ptr[c]..col_ptr[c + 1];
        for (&r, &v) in row_idx[range.clone()]
            .iter()
            .zip(&ne.hessian_values()[range])
        {
            assert!(r <= c, "upper triangle only");
            sparse[(r, c)] = v;
            sparse[(c, r)] = v;
        }
    }
    let scale = h.amax();
    assert!((&sparse - &h).amax() <= 1e-12 * scale, "JᵀJ differs");
    let g_sparse = DVector::from_column_slice(ne.gradient());
    assert!((&g_sparse - &grad).amax() <= 1e-12 * grad.amax().max(1.0));

    // Damped step (Marquardt): (H + λ diag(H)) Δ = −g.
    let lambda = 1e-3;
    assert!(ne.factor(lambda, 1e-12));
    let mut step = vec![0.0; n];
    ne.solve_step(&mut step);
    let mut damped = h.clone();
    for i in 0..n {
        damped[(i, i)] += lambda * h[(i, i)].max(1e-12);
    }
    let dense_step = damped.cholesky().unwrap().solve(&(-&grad));
    let err = (DVector::from_vec(step) - &dense_step).amax();
    assert!(
        err <= 1e-8 * dense_step.amax().max(1.0),
        "step differs by {err:e}"
    );
}
