//! Hostile numbers and sizes (issue 14): standard deviations whose squares under- or
//! overflow, event values that square to an infinite cost, and problems larger than the
//! memory budget are bad input naming the parameter, before any work.

mod common;

use std::sync::Arc;

use clamp_api::registry::{PluginSpec, Registry};
use clamp_api::{EventContext, Factor, InputKind, Likelihood, NoiseModel, PointBody, Scene};
use clamp_solvers::factors::{selection, LinearFactor};
use clamp_solvers::problem::assemble;
use nalgebra::DVector;

fn build_err(word: &str) -> clamp_api::Error {
    let spec = PluginSpec::parse_word(word, "--event").unwrap();
    Registry::global()
        .unwrap()
        .likelihood(&spec)
        .err()
        .unwrap_or_else(|| panic!("{word} must be refused"))
}

/// `via-point:sigma=1e-300` used to reach the solver and fail with "the quadratic part
/// of the problem is not positive definite (does the graph hold the prior's factors?)".
#[test]
fn every_noise_taking_event_refuses_a_sigma_whose_square_under_or_overflows() {
    for word in [
        "via-point:t=0.5,position=0;0;0,sigma=1e-300",
        "start:position=0;0;0,sigma=1e-300",
        "goal:position=0;0;0,sigma=1e-170",
        "collision-hinge:sigma=1e-300",
        "via-point:t=0.5,position=0;0;0,sigma=1e200",
        "goal:position=0;0;0,sigma=0",
    ] {
        let e = build_err(word);
        assert_eq!(e.input_kind(), Some(InputKind::InvalidValue), "{word}: {e}");
        let s = e.to_string();
        assert!(s.starts_with("--event: field `sigma`"), "{word}: {s}");
    }
}

#[test]
fn event_values_that_square_to_an_infinite_cost_are_refused() {
    for (word, field) in [
        ("goal:position=1e140;0;0,sigma=1e-20", "position"),
        (
            "start:position=0;0;0,velocity=0;1e100;0,sigma=1e-60",
            "velocity",
        ),
        ("via-point:t=0.5,position=0;0;1e150,sigma=1e-5", "position"),
        ("collision-hinge:epsilon=1e100,sigma=1e-60", "epsilon"),
    ] {
        let e = build_err(word);
        let s = e.to_string();
        assert!(
            s.starts_with(&format!("--event: field `{field}`")),
            "{word}: {s}"
        );
        assert!(s.contains("infinite cost"), "{word}: {s}");
    }
}

#[test]
fn the_arm_s_limit_sigma_and_qc_are_checked() {
    use clamp_solvers::problem::ArmParams;
    for (p, field) in [
        (
            ArmParams {
                limit_sigma: 1e-300,
                ..Default::default()
            },
            "limit_sigma",
        ),
        (
            ArmParams {
                qc: 1e-310,
                ..Default::default()
            },
            "qc",
        ),
    ] {
        let e = p.validate().unwrap_err();
        assert!(e.to_string().contains(&format!("field `{field}`")), "{e}");
    }
    assert!(ArmParams::default().validate().is_ok());
}

/// An event of another crate that does not check its σ.
struct Careless;

impl Likelihood for Careless {
    fn factors(&self, ctx: &EventContext<'_>) -> clamp_api::Result<Vec<Box<dyn Factor>>> {
        let d = ctx.names.len();
        Ok(vec![Box::new(LinearFactor::new(
            "careless",
            vec![0],
            vec![selection(d, 0, 2 * d)],
            DVector::zeros(d),
            NoiseModel::isotropic(1e-300),
        ))])
    }
}

/// The assembly refuses any factor whose σ the solvers cannot whiten with, naming its
/// kind, whichever crate made it.
#[test]
fn assembly_refuses_a_factor_whose_sigma_squares_to_zero() {
    let prior = common::constant_velocity(3, 10, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
    let events: Vec<Box<dyn Likelihood>> = vec![Box::new(Careless)];
    let e = assemble(
        &prior,
        Arc::new(Scene::empty()),
        Arc::new(PointBody::new(3, 0.0)),
        &events,
    )
    .err()
    .unwrap();
    assert!(e.is_bad_input(), "{e}");
    let s = e.to_string();
    assert!(s.contains("`careless`") && s.contains("underflows"), "{s}");
}
