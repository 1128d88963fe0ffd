//! Degenerate data is the normal case: every learner, in both structures, returns a prior
//! with finite entries and SPD covariances, and says how it regularised.

mod support;

use clamp_api::{Learned, PriorLearner, Trajectory};
use clamp_prior::report::what;
use clamp_prior::{
    BatchLearner, BatchParams, IncrementalLearnerPlugin, IncrementalParams, Structure,
};
use support::*;

fn learners() -> Vec<(String, Box<dyn PriorLearner>)> {
    let mut v: Vec<(String, Box<dyn PriorLearner>)> = vec![];
    for structure in [Structure::Full, Structure::PerAxis] {
        v.push((
            format!("batch {structure:?}"),
            Box::new(BatchLearner::new(BatchParams {
                structure,
                ..BatchParams::paper()
            })),
        ));
        v.push((
            format!("incremental {structure:?}"),
            Box::new(IncrementalLearnerPlugin::new(IncrementalParams {
                structure,
                ..IncrementalParams::paper()
            })),
        ));
    }
    v
}

/// The paper's learners on the data (their reports are checked by the tests), after the
/// default (constant-velocity) learners have given a finite, positive definite prior too.
fn all(demos: &[Trajectory], w: &[Vec<f64>]) -> Vec<(String, Learned)> {
    for structure in [Structure::Full, Structure::PerAxis] {
        let defaults: [(&str, Box<dyn PriorLearner>); 2] = [
            (
                "batch",
                Box::new(BatchLearner::new(BatchParams {
                    structure,
                    ..Default::default()
                })),
            ),
            (
                "incremental",
                Box::new(IncrementalLearnerPlugin::new(IncrementalParams {
                    structure,
                    ..Default::default()
                })),
            ),
        ];
        for (name, l) in defaults {
            let learned = l
                .learn(demos, w)
                .unwrap_or_else(|e| panic!("default {name} {structure:?}: {e}"));
            assert_spd(&learned.prior);
        }
    }
    learners()
        .into_iter()
        .map(|(name, l)| {
            let learned = l.learn(demos, w).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_spd(&learned.prior);
            (name, learned)
        })
        .collect()
}

fn has(l: &Learned, step: Option<usize>, kind: &str) -> bool {
    l.report
        .regularisations
        .iter()
        .any(|r| r.step == step && r.what == kind)
}

#[test]
fn a_single_demo() {
    let demos = random_demos(1, 3, 10, 1);
    for (name, l) in all(&demos, &[vec![1.0; 10]]) {
        assert!(has(&l, Some(4), what::FLOOR_Q), "{name}: {:?}", l.report);
        assert!(has(&l, None, what::FLOOR_SIGMA0), "{name}");
        if name.starts_with("batch") {
            assert!(has(&l, Some(0), what::SINGLE_Q), "{name}");
        }
    }
}

#[test]
fn fewer_demos_than_unknowns() {
    // Full structure with D = 6: D + 1 = 7 unknowns per row, K = 4 demos.
    let demos = random_demos(4, 3, 10, 2);
    for (name, l) in all(&demos, &vec![vec![1.0; 10]; 4]) {
        if name.contains("Full") {
            assert!(has(&l, Some(3), what::FLOOR_Q), "{name}: {:?}", l.report);
        }
    }
}

#[test]
fn all_but_one_weight_zero_at_a_step() {
    let demos = random_demos(5, 2, 8, 3);
    let mut w = vec![vec![1.0; 8]; 5];
    for wk in w.iter_mut().skip(1) {
        wk[2] = 0.0;
    }
    for (name, l) in all(&demos, &w) {
        if name.starts_with("batch") {
            assert!(
                has(&l, Some(2), what::UNWEIGHTED_Q),
                "{name}: {:?}",
                l.report
            );
        }
    }
}

#[test]
fn all_weights_zero_at_a_step_and_at_the_start() {
    let demos = random_demos(5, 2, 8, 4);
    let mut w = random_weights(5, 8, 1);
    for wk in w.iter_mut() {
        wk[0] = 0.0;
        wk[5] = 0.0;
    }
    let uniform = BatchLearner::new(BatchParams::paper())
        .learn(&demos, &vec![vec![1.0; 8]; 5])
        .unwrap();
    for (name, l) in all(&demos, &w) {
        assert!(has(&l, Some(5), what::UNIFORM), "{name}: {:?}", l.report);
        assert!(has(&l, None, what::UNIFORM), "{name}: {:?}", l.report);
        if name == "batch PerAxis" {
            let (a, b) = (&l.prior.transitions()[5], &uniform.prior.transitions()[5]);
            assert!(rel(&a.phi, &b.phi) < 1e-12);
        }
    }
    // Every weight zero everywhere still works.
    all(&demos, &vec![vec![0.0; 8]; 5]);
}

#[test]
fn identical_demos() {
    let one = random_demos(1, 3, 10, 5);
    let demos = vec![one[0].clone(); 6];
    for (name, l) in all(&demos, &vec![vec![1.0; 10]; 6]) {
        assert!(has(&l, Some(0), what::FLOOR_Q), "{name}");
        // The mean rollout goes through the demo.
        let r = clamp_prior::rollout(&l.prior);
        let err = (0..10)
            .map(|i| (&r.means[i] - one[0].state_view(i)).amax())
            .fold(0.0, f64::max);
        assert!(err < 1e-4, "{name}: {err}");
    }
}

#[test]
fn coordinates_of_1e_minus_3_and_1e3_scale() {
    let demos = random_demos(6, 2, 8, 6);
    let w = random_weights(6, 8, 6);
    let base = all(&demos, &w);
    for c in [1e-3, 1e3] {
        let s = scaled(&demos, c);
        for ((name, l), (_, b)) in all(&s, &w).into_iter().zip(&base) {
            for (ta, tb) in l.prior.transitions().iter().zip(b.prior.transitions()) {
                if name.starts_with("batch") {
                    // The relative ridge and floor make batch learning unit-free.
                    assert!(
                        rel(&ta.phi, &tb.phi) < 1e-8,
                        "{name} {c}: {:e}",
                        rel(&ta.phi, &tb.phi)
                    );
                    assert!(rel(&(&ta.q / (c * c)), &tb.q) < 1e-8, "{name} {c}");
                }
            }
        }
    }
    // Mixed units in one demo: x in mm-scale numbers, y in km-scale numbers.
    let mixed: Vec<Trajectory> = demos
        .iter()
        .map(|t| {
            let mut s = t.states().clone();
            s.row_mut(0).scale_mut(1e-3);
            s.row_mut(2).scale_mut(1e-3);
            s.row_mut(1).scale_mut(1e3);
            s.row_mut(3).scale_mut(1e3);
            Trajectory::new(t.names().to_vec(), t.times().to_vec(), s).unwrap()
        })
        .collect();
    all(&mixed, &w);
}

#[test]
fn bad_weights_are_refused() {
    let demos = random_demos(2, 1, 4, 7);
    for (_, l) in learners() {
        let e = l
            .learn(&demos, &[vec![1.0; 4], vec![1.0, f64::NAN, 1.0, 1.0]])
            .unwrap_err();
        assert!(e.to_string().contains("weights[1][1]"), "{e}");
        let e = l.learn(&demos, &[vec![1.0; 4]]).unwrap_err();
        assert!(e.is_bad_input());
    }
}

#[test]
fn vanishing_but_nonzero_weights_do_not_inflate_q() {
    // Hinge weights like exp(−32) ≈ 1e-14: z ≈ 1e-14 would divide the ridge residual of
    // the heavy demo; fewer than 1.1 effective demos count as one instead.
    let demos = random_demos(4, 2, 6, 9);
    let mut w = vec![vec![1.0; 6]; 4];
    for wk in w.iter_mut().skip(1) {
        wk[3] = 1e-14;
    }
    for (name, l) in all(&demos, &w) {
        let q = &l.prior.transitions()[3].q;
        assert!(q.amax() < 10.0, "{name}: {q}");
        if name.starts_with("batch") {
            assert!(has(&l, Some(3), what::UNWEIGHTED_Q), "{name}");
        }
    }
}
