//! Bad input is a typed error naming what is wrong; not converging is a report outcome.

mod common;

use std::sync::Arc;

use clamp_api::registry::{PluginSpec, Registry};
use clamp_api::{InputKind, PointBody, Scene, Termination};
use clamp_solvers::problem::assemble;
use clamp_solvers::problem::initial::conditional_mean;
use common::*;
use nalgebra::DMatrix;

fn prior() -> clamp_api::GaussMarkovPrior {
    constant_velocity(3, 10, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0)
}

fn wall() -> Scene {
    boxes(&[([0.5, 0.0, 0.0], [0.2, 0.2, 0.2])])
}

fn assemble_err(scene: Scene, words: &[&str]) -> clamp_api::Error {
    let events: Vec<_> = words.iter().map(|w| event(w)).collect();
    let p = prior();
    assemble(
        &p,
        Arc::new(scene),
        Arc::new(PointBody::new(3, 0.0)),
        &events,
    )
    .err()
    .expect("assembly must fail")
}

#[test]
fn start_or_goal_inside_an_obstacle_is_refused() {
    let e = assemble_err(wall(), &["start:position=0.5;0;0", "goal:position=1;0;0"]);
    assert_eq!(e.input_kind(), Some(InputKind::InvalidValue), "{e}");
    assert!(
        e.to_string().contains("position") && e.to_string().contains("inside an obstacle"),
        "{e}"
    );
    let e = assemble_err(
        wall(),
        &["start:position=0;0;0", "goal:position=0.55;0.05;0"],
    );
    assert!(e.to_string().contains("inside an obstacle"), "{e}");
}

#[test]
fn a_body_sphere_that_touches_an_obstacle_at_the_start_is_refused() {
    let events = vec![event("start:position=0.35;0;0")];
    let p = prior();
    let e = assemble(
        &p,
        Arc::new(wall()),
        Arc::new(PointBody::new(3, 0.1)),
        &events,
    )
    .err()
    .unwrap();
    assert!(e.to_string().contains("inside an obstacle"), "{e}");
}

#[test]
fn dimensions_that_do_not_match_the_prior_are_named() {
    let e = assemble_err(Scene::empty(), &["goal:position=1;0"]);
    assert_eq!(e.input_kind(), Some(InputKind::DimensionMismatch), "{e}");
    assert!(e.to_string().contains("position"), "{e}");
    let e = assemble_err(Scene::empty(), &["start:position=0;0;0,velocity=1"]);
    assert!(e.to_string().contains("velocity"), "{e}");
    let e = assemble_err(Scene::empty(), &["via-point:t=0.5,position=1;2"]);
    assert_eq!(e.input_kind(), Some(InputKind::DimensionMismatch), "{e}");
    let p = prior();
    let e = assemble(
        &p,
        Arc::new(Scene::empty()),
        Arc::new(PointBody::new(2, 0.0)),
        &[],
    )
    .err()
    .unwrap();
    assert_eq!(e.input_kind(), Some(InputKind::DimensionMismatch), "{e}");
}

#[test]
fn a_via_point_outside_the_time_grid_is_refused() {
    let e = assemble_err(Scene::empty(), &["via-point:t=1.5,position=1;2;3"]);
    assert_eq!(e.input_kind(), Some(InputKind::InvalidValue), "{e}");
    assert!(
        e.to_string().contains("`t`") || e.to_string().contains("t`"),
        "{e}"
    );
}

#[test]
fn nan_is_refused_in_parameters_and_initial_guesses() {
    let r = Registry::global().unwrap();
    for word in [
        "start:position=NaN;0;0",
        "goal:position=1;inf;0",
        "collision-hinge:epsilon=NaN",
        "via-point:t=NaN,position=1;2;3",
    ] {
        let e = r
            .likelihood(&PluginSpec::parse_word(word, "--event").unwrap())
            .err()
            .unwrap_or_else(|| panic!("{word} must be refused"));
        assert!(e.is_bad_input(), "{e}");
    }
    for word in [
        "collision-hinge:sigma=0",
        "collision-hinge:checks_between=-1",
    ] {
        let e = r
            .likelihood(&PluginSpec::parse_word(word, "--event").unwrap())
            .err()
            .unwrap();
        assert_eq!(e.input_kind(), Some(InputKind::InvalidValue), "{e}");
    }
    let g = graph(
        &prior(),
        Scene::empty(),
        0.0,
        &[event("goal:position=1;0;0")],
    );
    let mut x = conditional_mean(&g).unwrap();
    x[(2, 3)] = f64::NAN;
    for s in ["gauss-newton", "clarabel-sqp"] {
        let e = solver(s).solve(&g, &x).err().unwrap();
        assert_eq!(e.input_kind(), Some(InputKind::NonFinite), "{e}");
    }
    let e = solver("gauss-newton")
        .solve(&g, &DMatrix::zeros(3, 11))
        .err()
        .unwrap();
    assert_eq!(e.input_kind(), Some(InputKind::WrongShape), "{e}");
}

#[test]
fn a_solver_that_runs_out_of_iterations_says_so() {
    let g = graph(
        &prior(),
        wall(),
        0.0,
        &[
            event("start:position=0;0;0"),
            event("goal:position=1;0;0"),
            event("collision-hinge:epsilon=0.05,sigma=0.005"),
        ],
    );
    let x0 = conditional_mean(&g).unwrap();
    for s in [
        "gauss-newton:max_iterations=1",
        "clarabel-sqp:max_iterations=1",
    ] {
        let sol = solver(s).solve(&g, &x0).unwrap();
        assert!(!sol.report.converged, "{s}: {:?}", sol.report);
        assert_eq!(sol.report.termination, Termination::MaxIterations);
        assert!(sol.states.iter().all(|v| v.is_finite()));
    }
}

#[test]
fn solver_parameters_are_checked() {
    let r = Registry::global().unwrap();
    for word in [
        "gauss-newton:damping_factor=1",
        "gauss-newton:max_iterations=-2",
        "clarabel-sqp:damping_factor=1",
        "clarabel-sqp:initial_damping=-1",
    ] {
        let e = r
            .solver(&PluginSpec::parse_word(word, "--solver").unwrap())
            .err()
            .unwrap_or_else(|| panic!("{word} must be refused"));
        assert_eq!(
            e.input_kind(),
            Some(clamp_api::InputKind::InvalidValue),
            "{word}: {e}"
        );
    }
    // A choice outside its list is an invalid value, named by the registry.
    let e = r
        .solver(&PluginSpec::parse_word("clarabel-sqp:endpoints=maybe", "--solver").unwrap())
        .err()
        .unwrap();
    assert_eq!(
        e.input_kind(),
        Some(clamp_api::InputKind::InvalidValue),
        "{e}"
    );
}

/// The solvers' parameters are written once: the registry's tables (what words are
/// checked against and `clamp plugins` lists) say what the structs' `Default` says.
#[test]
fn the_parameter_tables_are_the_structs_defaults() {
    use clamp_api::registry::default_mismatches;
    use clamp_solvers::{gauss_newton, sqp, GaussNewtonParams, SqpParams};
    let gn = default_mismatches(gauss_newton::PARAMS, &GaussNewtonParams::default());
    assert!(gn.is_empty(), "{gn:?}");
    let sqp = default_mismatches(sqp::PARAMS, &SqpParams::default());
    assert!(sqp.is_empty(), "{sqp:?}");
    // Every declared choice builds (the struct's enums know each of them).
    use clamp_api::registry::ParamType;
    for (plugin, table) in [
        ("gauss-newton", gauss_newton::PARAMS),
        ("clarabel-sqp", sqp::PARAMS),
    ] {
        for spec in table {
            if let ParamType::Choice(choices) = spec.ty {
                for c in choices {
                    let word = format!("{plugin}:{}={c}", spec.name);
                    let spec = PluginSpec::parse_word(&word, "test").unwrap();
                    assert!(Registry::global().unwrap().solver(&spec).is_ok(), "{word}");
                }
            }
        }
    }
}

/// Parameters made in code are checked as words are: a solve with a damping factor
/// of 1 or a negative tolerance is bad input naming the field, before any work.
#[test]
fn parameters_made_in_code_are_validated_by_the_solve() {
    use clamp_api::MapSolver;
    use clamp_solvers::{ClarabelSqp, GaussNewton, GaussNewtonParams, SqpParams};
    let prior = constant_velocity(2, 10, &[0.0; 2], &[1.0, 0.0], 1.0);
    let g = graph(&prior, Scene::empty(), 0.0, &[event("goal:position=1;0")]);
    let x0 = conditional_mean(&g).unwrap();
    let gn = GaussNewton {
        params: GaussNewtonParams {
            damping_factor: 1.0,
            ..Default::default()
        },
    };
    let sqp = ClarabelSqp {
        params: SqpParams {
            relative_tolerance: -1e-9,
            ..Default::default()
        },
    };
    for (s, field) in [
        (&gn as &dyn MapSolver, "damping_factor"),
        (&sqp, "relative_tolerance"),
    ] {
        let e = s.solve(&g, &x0).expect_err("refused");
        assert!(e.is_bad_input(), "{e}");
        assert!(e.to_string().contains(field), "{e}");
    }
    // In TOML: unknown fields are refused, missing ones take their default.
    let p: GaussNewtonParams =
        toml::from_str("max_iterations = 7\nacceleration = \"off\"").unwrap();
    assert_eq!(p.max_iterations, 7);
    assert_eq!(p.acceleration, clamp_solvers::Acceleration::Off);
    assert_eq!(
        p.damping_factor,
        GaussNewtonParams::default().damping_factor
    );
    assert!(toml::from_str::<GaussNewtonParams>("max_iteration = 7").is_err());
    assert!(toml::from_str::<SqpParams>("warm_start = \"maybe\"").is_err());
}
