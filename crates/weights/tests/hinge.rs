//! The weight plugins: limits, monotonicity, the roles of ε and σ, parameter errors.

use clamp_api::nalgebra::Vector3;
use clamp_api::registry::{PluginSpec, Registry};
use clamp_api::{InputKind, Obstacle, PointBody, Scene, Shape, WeightContext, WeightFunction};
use clamp_weights::{ObstacleHinge, Uniform};
use proptest::prelude::*;

fn ball() -> Scene {
    Scene::new(vec![Obstacle::new(
        None,
        Shape::Sphere { radius: 0.2 },
        Vector3::zeros(),
        Vector3::zeros(),
    )
    .unwrap()])
}

/// Weight and clearance of the point `(x, 0, 0)` near a ball of radius 0.2 at the origin.
fn at(w: &dyn WeightFunction, x: f64) -> (f64, f64) {
    let scene = ball();
    let body = PointBody::new(3, 0.0);
    let ctx = WeightContext {
        sdf: &scene,
        body: &body,
    };
    let r = w.weight(&[x, 0.0, 0.0, 1.0, 1.0, 1.0], &ctx);
    (r.weight, r.clearance)
}

fn built(word: &str) -> clamp_api::Result<Box<dyn WeightFunction>> {
    let _ = (Uniform, ObstacleHinge::default()); // keep both plugin files linked
    Registry::global()?.weight(&PluginSpec::parse_word(word, "--weight")?)
}

#[test]
fn far_away_weighs_one_and_deep_inside_nearly_zero() {
    let h = ObstacleHinge::default();
    assert_eq!(at(&h, 5.0).0, 1.0);
    assert_eq!(at(&h, 0.2 + 0.3).0, 1.0);
    let (w, d) = at(&h, 0.05);
    assert!((d + 0.15).abs() < 1e-12);
    assert!((0.0..1e-12).contains(&w));
}

#[test]
fn epsilon_is_where_the_weight_starts_to_fall_and_sigma_how_fast() {
    let h = ObstacleHinge::new(0.1, 0.02).unwrap();
    // At d = ε the weight is 1, at d = ε − σ it is e^{-1/2}, at ε − 2σ e^{-2}.
    assert_eq!(at(&h, 0.3).0, 1.0);
    assert!((at(&h, 0.28).0 - (-0.5f64).exp()).abs() < 1e-12);
    assert!((at(&h, 0.26).0 - (-2.0f64).exp()).abs() < 1e-12);
    // A larger ε weighs the same point less; a larger σ more.
    let wide = ObstacleHinge::new(0.2, 0.02).unwrap();
    let soft = ObstacleHinge::new(0.1, 0.05).unwrap();
    assert!(at(&wide, 0.28).0 < at(&h, 0.28).0);
    assert!(at(&soft, 0.28).0 > at(&h, 0.28).0);
    // The authors' code: c²/2 divided by 0.001, i.e. σ = sqrt(0.001).
    let authors = ObstacleHinge::new(0.3, 0.001f64.sqrt()).unwrap();
    let c: f64 = 0.05;
    assert!((authors.weight_of_clearance(0.3 - c) - (-(c * c / 2.0) / 0.001).exp()).abs() < 1e-15);
}

#[test]
fn uniform_weighs_one_but_reports_clearance() {
    let (w, d) = at(&Uniform, 0.25);
    assert_eq!(w, 1.0);
    assert!((d - 0.05).abs() < 1e-12);
}

#[test]
fn plugins_build_from_words_with_defaults() {
    let w = built("obstacle-hinge").unwrap();
    assert_eq!(
        at(w.as_ref(), 0.49).0,
        at(&ObstacleHinge::default(), 0.49).0
    );
    let w = built("obstacle-hinge:epsilon=0.2,sigma=0.05").unwrap();
    let h = ObstacleHinge::new(0.2, 0.05).unwrap();
    for x in [0.1, 0.3, 0.35, 0.5] {
        assert_eq!(at(w.as_ref(), x), at(&h, x));
    }
    assert_eq!(at(built("uniform").unwrap().as_ref(), 0.0).0, 1.0);
}

#[test]
fn bad_parameters_are_clear_errors() {
    for (word, field) in [
        ("obstacle-hinge:sigma=0", "sigma"),
        ("obstacle-hinge:sigma=-0.1", "sigma"),
        ("obstacle-hinge:epsilon=-0.3", "epsilon"),
    ] {
        let e = built(word).err().unwrap();
        assert_eq!(e.input_kind(), Some(InputKind::InvalidValue), "{word}");
        let s = e.to_string();
        assert!(s.starts_with("--weight") && s.contains(field), "{s}");
    }
    let e = built("obstacle-hinge:sigma=abc").err().unwrap();
    assert_eq!(e.input_kind(), Some(InputKind::WrongType));
    let e = built("obstacle-hinge:radius=1").err().unwrap();
    assert_eq!(e.input_kind(), Some(InputKind::UnknownParameter));
    let e = built("uniform:epsilon=1").err().unwrap();
    assert_eq!(e.input_kind(), Some(InputKind::UnknownParameter));
    let e = built("hinge").err().unwrap();
    assert_eq!(e.input_kind(), Some(InputKind::UnknownPlugin));
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        rng_seed: proptest::test_runner::RngSeed::Fixed(7),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn weight_is_monotone_in_clearance_and_in_range(
        eps in 0.0f64..0.5, sigma in 1e-3f64..0.2,
        d1 in -1.0f64..1.0, d2 in -1.0f64..1.0,
    ) {
        let h = ObstacleHinge::new(eps, sigma).unwrap();
        let (lo, hi) = if d1 <= d2 { (d1, d2) } else { (d2, d1) };
        let (wl, wh) = (h.weight_of_clearance(lo), h.weight_of_clearance(hi));
        prop_assert!((0.0..=1.0).contains(&wl) && (0.0..=1.0).contains(&wh));
        prop_assert!(wl <= wh);
        prop_assert_eq!(h.weight_of_clearance(eps + d1.abs()), 1.0);
    }
}
