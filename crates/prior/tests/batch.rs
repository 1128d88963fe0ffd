//! The batch learner against dense brute-force normal equations, zero weights against
//! dropped demos, and per-axis against a hand computation.

mod support;

use clamp_api::nalgebra::{DMatrix, DVector};
use clamp_api::{PriorLearner, Trajectory};
use clamp_prior::{BatchLearner, BatchParams, Floor, Structure};
use support::*;

fn tiny_floor() -> Floor {
    Floor {
        relative: 1e-30,
        absolute: 0.0,
    }
}

/// Brute force for one step over the given state indices: (Φ̃, Q).
fn brute(
    demos: &[Trajectory],
    w: &[Vec<f64>],
    i: usize,
    idx: &[usize],
    ridge: &[f64],
) -> (DMatrix<f64>, DMatrix<f64>) {
    let k = demos.len();
    let q = idx.len() + 1;
    let xt = DMatrix::from_fn(q, k, |r, c| {
        if r == 0 {
            1.0
        } else {
            demos[c].state(i)[idx[r - 1]]
        }
    });
    let x1 = DMatrix::from_fn(idx.len(), k, |r, c| demos[c].state(i + 1)[idx[r]]);
    let wm = DMatrix::from_diagonal(&DVector::from_fn(k, |c, _| w[c][i]));
    let g = &xt * &wm * xt.transpose() + DMatrix::from_diagonal(&DVector::from_column_slice(ridge));
    let phi = &x1 * &wm * xt.transpose() * g.lu().try_inverse().unwrap();
    let e = &x1 - &phi * &xt;
    let (s1, s2) = (wm.trace(), (&wm * &wm).trace());
    let z = (s1 * s1 - s2) / s1;
    (phi.clone(), &e * &wm * e.transpose() / z)
}

fn block_of(
    p: &clamp_api::GaussMarkovPrior,
    i: usize,
    idx: &[usize],
) -> (DMatrix<f64>, DMatrix<f64>) {
    let t = &p.transitions()[i];
    let n = idx.len();
    let phi = DMatrix::from_fn(n, n + 1, |r, c| {
        if c == 0 {
            t.u[idx[r]]
        } else {
            t.phi[(idx[r], idx[c - 1])]
        }
    });
    let q = DMatrix::from_fn(n, n, |r, c| t.q[(idx[r], idx[c])]);
    (phi, q)
}

#[test]
fn full_structure_matches_brute_force_normal_equations() {
    let (k, d, n) = (12, 2, 6);
    let demos = random_demos(k, d, n, 1);
    let w = random_weights(k, n, 2);
    for (bias, relative) in [(true, false), (false, false), (true, true)] {
        let params = BatchParams {
            lambda: 0.3,
            structure: Structure::Full,
            ridge_on_bias: bias,
            ridge_relative: relative,
            floor: tiny_floor(),
            ..BatchParams::paper()
        };
        let learned = BatchLearner::new(params).learn(&demos, &w).unwrap();
        let mut scale = clamp_prior::CoordinateScale::new(2 * d);
        for t in &demos {
            for i in 0..n {
                scale.add(t.state(i));
            }
        }
        let s2 = scale.variances();
        let idx: Vec<usize> = (0..2 * d).collect();
        let mut ridge = vec![if bias { 0.3 } else { 0.0 }];
        ridge.extend(
            idx.iter()
                .map(|&j| 0.3 * if relative { s2[j] } else { 1.0 }),
        );
        for i in 0..n - 1 {
            let (phi, q) = brute(&demos, &w, i, &idx, &ridge);
            let (gphi, gq) = block_of(&learned.prior, i, &idx);
            assert!(rel(&gphi, &phi) < 1e-10, "step {i}: {}", rel(&gphi, &phi));
            assert!(rel(&gq, &q) < 1e-10, "step {i}: {}", rel(&gq, &q));
        }
        assert!(
            learned.report.regularisations.is_empty(),
            "{:?}",
            learned.report
        );
    }
}

#[test]
fn per_axis_matches_a_hand_computation() {
    // d = 2, K = 4, one step, λ = 0: each axis is its own 2×3 least-squares problem.
    let times = vec![0.0, 1.0];
    let states = [
        [[0.0, 1.0, 0.5, -1.0], [1.0, 0.0, 0.5, -0.5]],
        [[1.0, 0.0, 1.0, 0.0], [2.0, 1.0, 1.5, 0.5]],
        [[0.5, 2.0, 0.0, 1.0], [0.5, 3.0, 0.0, 1.5]],
        [[2.0, 1.0, -0.5, 0.5], [1.0, 1.0, -1.0, 0.0]],
    ];
    let demos: Vec<Trajectory> = states
        .iter()
        .map(|s| {
            let m = DMatrix::from_fn(4, 2, |r, c| s[c][r]);
            Trajectory::new(names(2), times.clone(), m).unwrap()
        })
        .collect();
    let w = vec![vec![1.0, 1.0]; 4];
    let params = BatchParams {
        lambda: 0.0,
        structure: Structure::PerAxis,
        ridge_on_bias: false,
        ridge_relative: false,
        floor: tiny_floor(),
        ..BatchParams::paper()
    };
    let learned = BatchLearner::new(params).learn(&demos, &w).unwrap();
    let t = &learned.prior.transitions()[0];
    for (axis, idx) in [[0usize, 2usize], [1, 3]].iter().enumerate() {
        // Hand computation: least squares y = A [1; p; v] via the 3×3 normal equations.
        let mut g = DMatrix::<f64>::zeros(3, 3);
        let mut c = DMatrix::<f64>::zeros(2, 3);
        let mut rows = vec![];
        for s in &states {
            let xt = [1.0, s[0][idx[0]], s[0][idx[1]]];
            let y = [s[1][idx[0]], s[1][idx[1]]];
            for a in 0..3 {
                for b in 0..3 {
                    g[(a, b)] += xt[a] * xt[b];
                }
                for r in 0..2 {
                    c[(r, a)] += y[r] * xt[a];
                }
            }
            rows.push((xt, y));
        }
        let phi = &c * g.try_inverse().unwrap();
        let mut sse = DMatrix::<f64>::zeros(2, 2);
        for (xt, y) in rows {
            let e = DVector::from_column_slice(&y) - &phi * DVector::from_column_slice(&xt);
            sse += &e * e.transpose();
        }
        let qh = sse / 3.0; // z = K − 1
        for r in 0..2 {
            assert!((t.u[idx[r]] - phi[(r, 0)]).abs() < 1e-12, "axis {axis}");
            for cc in 0..2 {
                assert!((t.phi[(idx[r], idx[cc])] - phi[(r, cc + 1)]).abs() < 1e-12);
                // Rank-one Q (K − 3 = 1 residual dof): the conditioning guard adds 1e-10 relative.
                assert!((t.q[(idx[r], idx[cc])] - qh[(r, cc)]).abs() < 1e-9 * qh.amax());
            }
        }
    }
    // No coupling across axes.
    for (a, b) in [(0, 1), (0, 3), (2, 1), (2, 3)] {
        assert_eq!(t.phi[(a, b)], 0.0);
        assert_eq!(t.phi[(b, a)], 0.0);
        assert_eq!(t.q[(a, b)], 0.0);
    }
}

#[test]
fn zero_weights_equal_dropping_those_demos() {
    let (k, d, n) = (12, 2, 5);
    let demos = random_demos(k, d, n, 5);
    let keep: Vec<bool> = (0..k).map(|c| c % 3 != 1).collect();
    let w: Vec<Vec<f64>> = keep
        .iter()
        .map(|&kp| vec![if kp { 1.0 } else { 0.0 }; n])
        .collect();
    let kept: Vec<Trajectory> = demos
        .iter()
        .zip(&keep)
        .filter(|(_, &kp)| kp)
        .map(|(t, _)| t.clone())
        .collect();
    let ones = vec![vec![1.0; n]; kept.len()];
    for structure in [Structure::Full, Structure::PerAxis] {
        let params = BatchParams {
            lambda: 1e-3,
            structure,
            ridge_on_bias: true,
            ridge_relative: false,
            floor: tiny_floor(),
            ..BatchParams::paper()
        };
        let a = BatchLearner::new(params).learn(&demos, &w).unwrap().prior;
        let b = BatchLearner::new(params).learn(&kept, &ones).unwrap().prior;
        assert!((a.initial_mean() - b.initial_mean()).amax() < 1e-12);
        assert!(rel(a.initial_cov(), b.initial_cov()) < 1e-10);
        for (ta, tb) in a.transitions().iter().zip(b.transitions()) {
            assert!(rel(&ta.phi, &tb.phi) < 1e-10);
            assert!((&ta.u - &tb.u).amax() < 1e-10);
            assert!(rel(&ta.q, &tb.q) < 1e-10);
        }
    }
}
