//! The incremental learner: equal to batch with λ = 1/α, the expected Q scaling, and a
//! saved and resumed state giving the same prior as learning in one go.

mod support;

use clamp_api::nalgebra::DMatrix;
use clamp_api::PriorLearner;
use clamp_prior::{
    BatchLearner, BatchParams, Floor, IncrementalLearnerPlugin, IncrementalParams, Structure,
};
use support::*;

const TINY: Floor = Floor {
    relative: 1e-30,
    absolute: 0.0,
};

#[test]
fn all_weights_one_gives_batch_with_lambda_one_over_alpha() {
    let (k, d, n) = (10, 2, 5);
    let demos = random_demos(k, d, n, 21);
    let ones = vec![vec![1.0; n]; k];
    for structure in [Structure::Full, Structure::PerAxis] {
        for alpha in [1e10, 1e2] {
            let inc = IncrementalLearnerPlugin::new(IncrementalParams {
                alpha,
                beta: 1e10,
                structure,
                floor: TINY,
                ..IncrementalParams::paper()
            })
            .learn(&demos, &ones)
            .unwrap()
            .prior;
            let bat = BatchLearner::new(BatchParams {
                lambda: 1.0 / alpha,
                structure,
                ridge_on_bias: true,
                ridge_relative: false,
                floor: TINY,
                ..BatchParams::paper()
            })
            .learn(&demos, &ones)
            .unwrap()
            .prior;
            for (a, b) in inc.transitions().iter().zip(bat.transitions()) {
                assert!(rel(&a.phi, &b.phi) < 1e-10, "{:e}", rel(&a.phi, &b.phi));
                assert!((&a.u - &b.u).amax() < 1e-10);
            }
            assert!((inc.initial_mean() - bat.initial_mean()).amax() < 1e-12);
            assert!(rel(inc.initial_cov(), bat.initial_cov()) < 1e-10);
        }
    }
}

#[test]
fn q_is_the_residual_scatter_over_nu_plus_p_plus_one() {
    // V^K = V⁰ + E Eᵀ + M R⁰ Mᵀ with E the residuals of the final M (all weights 1), so
    // Q_inc = (I/β + (K−1) Q_batch + M Mᵀ/α) / (K + 1/β + p + 1).
    let (k, d, n) = (9, 2, 4);
    let demos = random_demos(k, d, n, 8);
    let ones = vec![vec![1.0; n]; k];
    let structure = Structure::Full;
    // The paper's α = 1e10 too: R⁰ is then 1e10 times smaller than the data's R.
    for (alpha, beta) in [(1e3, 1e2), (1e10, 1e2)] {
        let inc = IncrementalLearnerPlugin::new(IncrementalParams {
            alpha,
            beta,
            structure,
            floor: TINY,
            ..IncrementalParams::paper()
        })
        .learn(&demos, &ones)
        .unwrap()
        .prior;
        let bat = BatchLearner::new(BatchParams {
            lambda: 1.0 / alpha,
            structure,
            ridge_on_bias: true,
            ridge_relative: false,
            floor: TINY,
            ..BatchParams::paper()
        })
        .learn(&demos, &ones)
        .unwrap()
        .prior;
        let p = 2 * d;
        for (a, b) in inc.transitions().iter().zip(bat.transitions()) {
            let mut m = DMatrix::zeros(p, p + 1);
            m.column_mut(0).copy_from(&b.u);
            m.columns_mut(1, p).copy_from(&b.phi);
            let v = DMatrix::<f64>::identity(p, p) / beta
                + &b.q * (k as f64 - 1.0)
                + &m * m.transpose() / alpha;
            let want = v / (k as f64 + 1.0 / beta + p as f64 + 1.0);
            assert!(rel(&a.q, &want) < 1e-10, "{:e}", rel(&a.q, &want));
        }
    }
}

#[test]
fn saved_and_resumed_state_gives_the_one_go_prior() {
    let (k, d, n) = (7, 3, 8);
    let demos = random_demos(k, d, n, 4);
    let mut w = random_weights(k, n, 9);
    w[2] = vec![1.0; n];
    w[0][3] = 0.0;
    w[1][3] = 0.0;
    // Weak weights: tiny for every demo at step 5, for the saved demos only at step 6.
    for (c, wk) in w.iter_mut().enumerate() {
        wk[5] = 1e-120;
        if c < 3 {
            wk[6] = 1e-150;
        }
    }
    for structure in [Structure::Full, Structure::PerAxis] {
        let plugin = IncrementalLearnerPlugin::new(IncrementalParams {
            structure,
            ..IncrementalParams::paper()
        });
        let one_go = plugin.learn(&demos, &w).unwrap();
        let mut first = plugin.incremental().unwrap();
        for c in 0..3 {
            first.assimilate(&demos[c], &w[c]).unwrap();
        }
        let text = serde_json::to_string(&first.state()).unwrap();
        let value = clamp_api::io::parse_json(&text, "state.json").unwrap();
        let mut resumed = plugin.resume(&value, "state.json").unwrap().unwrap();
        assert_eq!(resumed.count(), 3);
        for c in 3..k {
            resumed.assimilate(&demos[c], &w[c]).unwrap();
        }
        let again = resumed.prior().unwrap();
        let weak = |s: usize| {
            again
                .report
                .regularisations
                .iter()
                .any(|r| r.step == Some(s) && r.what == clamp_prior::report::what::WEAK)
        };
        assert!(weak(5) && !weak(6));
        let (a, b) = (&again.prior, &one_go.prior);
        assert!(rel(a.initial_cov(), b.initial_cov()) < 1e-12);
        for (ta, tb) in a.transitions().iter().zip(b.transitions()) {
            assert!(rel(&ta.phi, &tb.phi) < 1e-12, "{:e}", rel(&ta.phi, &tb.phi));
            assert!((&ta.u - &tb.u).amax() <= 1e-12 * tb.u.amax());
            assert!(rel(&ta.q, &tb.q) < 1e-12);
        }
        assert_eq!(again.report, one_go.report);
    }
}

#[test]
fn state_with_wrong_format_or_version_is_refused() {
    let plugin = IncrementalLearnerPlugin::default();
    let mut l = plugin.incremental().unwrap();
    let demos = random_demos(1, 1, 4, 1);
    l.assimilate(&demos[0], &[1.0; 4]).unwrap();
    let mut s = l.state();
    s["version"] = serde_json::json!(7);
    let e = plugin.resume(&s, "s.json").unwrap().err().unwrap();
    assert_eq!(
        e.input_kind(),
        Some(clamp_api::InputKind::UnsupportedVersion)
    );
    s["version"] = serde_json::json!(1);
    s["posterior"]["steps"][0]["blocks"][0]["v"] = serde_json::json!([[1.0]]);
    let e = plugin.resume(&s, "s.json").unwrap().err().unwrap();
    assert!(
        e.to_string().contains("posterior.steps[0].blocks[0].v"),
        "{e}"
    );
}

#[test]
fn a_demo_on_another_grid_is_refused() {
    let plugin = IncrementalLearnerPlugin::default();
    let mut l = plugin.incremental().unwrap();
    l.assimilate(&random_demos(1, 1, 5, 1)[0], &[1.0; 5])
        .unwrap();
    let e = l
        .assimilate(&random_demos(1, 1, 6, 1)[0], &[1.0; 6])
        .unwrap_err();
    assert_eq!(
        e.input_kind(),
        Some(clamp_api::InputKind::DimensionMismatch)
    );
}
