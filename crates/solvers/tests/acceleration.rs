//! The `acceleration` setting of `gauss-newton`: `auto` leaves task-space hinge problems
//! to plain Levenberg-Marquardt steps, `on` bends them anyway and lands on the same
//! minimum, and the parameter accepts only its three words.

mod common;

use clamp_api::registry::{PluginSpec, Registry};
use clamp_solvers::problem::initial::conditional_mean;
use clamp_solvers::Acceleration;
use common::*;

#[test]
fn auto_skips_hinge_only_problems_and_on_reaches_the_same_minimum() {
    let prior = constant_velocity(3, 25, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
    let scene = boxes(&[
        ([0.3, 0.08, 0.0], [0.2, 0.2, 0.2]),
        ([0.7, -0.07, 0.02], [0.15, 0.2, 0.2]),
    ]);
    let events = vec![
        event("start:position=0;0;0"),
        event("goal:position=1;0;0"),
        event("collision-hinge:epsilon=0.05,sigma=0.005,checks_between=2"),
    ];
    let g = graph(&prior, scene.clone(), 0.0, &events);
    assert!(!Acceleration::Auto.applies_to(&g));
    assert!(Acceleration::On.applies_to(&g));
    let x0 = conditional_mean(&g).unwrap();
    let mut finals = Vec::new();
    for word in ["gauss-newton", "gauss-newton:acceleration=on"] {
        let s = solver(word).solve(&g, &x0).unwrap();
        assert!(s.report.converged, "{word}: {:?}", s.report);
        assert!(
            s.report.cost.windows(2).all(|w| w[1] <= w[0]),
            "{word}: {:?}",
            s.report.cost
        );
        assert!(min_clearance(&scene, &s.states, 3) > 0.0, "{word}");
        finals.push(*s.report.cost.last().unwrap());
    }
    assert!(
        (finals[0] - finals[1]).abs() <= 1e-3 * finals[0],
        "{finals:?}"
    );
}

#[test]
fn the_parameter_takes_auto_on_or_off() {
    let r = Registry::global().unwrap();
    for word in ["auto", "on", "off"] {
        let spec = PluginSpec::parse_word(&format!("gauss-newton:acceleration={word}"), "t");
        assert!(r.solver(&spec.unwrap()).is_ok(), "{word}");
    }
    let spec = PluginSpec::parse_word("gauss-newton:acceleration=sometimes", "t").unwrap();
    let err = r.solver(&spec).err().expect("refused").to_string();
    assert!(
        err.contains("acceleration") && err.contains("auto"),
        "{err}"
    );
}
