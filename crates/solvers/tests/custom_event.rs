//! A new event registered from outside the crate needs no change in the solvers: a
//! nonlinear "stay on a sphere" event at the middle state.

mod common;

use clamp_api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp_api::{
    EventContext, Factor, FactorRole, FactorStructure, Likelihood, NoiseModel, Result, Scene,
};
use common::*;
use nalgebra::DMatrix;

/// `h = ‖p_i‖ − radius` at the middle state.
struct OnSphere {
    keys: [usize; 1],
    radius: f64,
    noise: NoiseModel,
}

impl Factor for OnSphere {
    fn kind(&self) -> &str {
        "on-sphere"
    }
    fn keys(&self) -> &[usize] {
        &self.keys
    }
    fn dim(&self) -> usize {
        1
    }
    fn noise(&self) -> &NoiseModel {
        &self.noise
    }
    fn structure(&self) -> FactorStructure<'_> {
        FactorStructure::Smooth(FactorRole::Cost)
    }
    fn evaluate(&self, x: &DMatrix<f64>, r: &mut [f64], j: Option<&mut [DMatrix<f64>]>) {
        let p = x.column(self.keys[0]).rows(0, 3).into_owned();
        let n = p.norm();
        r[0] = n - self.radius;
        if let Some(j) = j {
            j[0].fill(0.0);
            for k in 0..3 {
                j[0][(0, k)] = p[k] / n.max(1e-12);
            }
        }
    }
}

struct OnSphereEvent(f64);

impl Likelihood for OnSphereEvent {
    fn factors(&self, ctx: &EventContext<'_>) -> Result<Vec<Box<dyn Factor>>> {
        Ok(vec![Box::new(OnSphere {
            keys: [ctx.times.len() / 2],
            radius: self.0,
            noise: NoiseModel::isotropic(1e-3),
        })])
    }
}

fn build(p: &Params) -> Result<Box<dyn Likelihood>> {
    Ok(Box::new(OnSphereEvent(p.positive("radius")?)))
}

inventory::submit! {
    Plugin::new(
        "test-on-sphere",
        "middle state on a sphere about the origin",
        &[ParamSpec::new("radius", ParamType::Float, ParamDefault::Float(1.0), "radius (m)")],
        Builder::Likelihood(build),
    )
}

/// [`OnSphere`] with its Jacobian negated: a plugin's bug.
struct Negated(OnSphere);
impl Factor for Negated {
    fn kind(&self) -> &str {
        "negated"
    }
    fn keys(&self) -> &[usize] {
        self.0.keys()
    }
    fn dim(&self) -> usize {
        1
    }
    fn noise(&self) -> &NoiseModel {
        self.0.noise()
    }
    fn structure(&self) -> FactorStructure<'_> {
        self.0.structure()
    }
    fn evaluate(&self, x: &DMatrix<f64>, r: &mut [f64], j: Option<&mut [DMatrix<f64>]>) {
        match j {
            Some(j) => {
                self.0.evaluate(x, r, Some(&mut *j));
                j[0] *= -1.0;
            }
            None => self.0.evaluate(x, r, None),
        }
    }
}

#[test]
fn an_outside_event_is_solved_by_both_solvers() {
    let prior = constant_velocity(3, 20, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
    let events = vec![
        event("start:position=0;0;0"),
        event("goal:position=1;0;0"),
        event("test-on-sphere:radius=0.8"),
    ];
    let g = graph(&prior, Scene::empty(), 0.0, &events);
    let x0 = clamp_solvers::problem::initial::conditional_mean(&g).unwrap();
    for s in ["gauss-newton", "clarabel-sqp"] {
        let sol = solver(s).solve(&g, &x0).unwrap();
        assert!(sol.report.converged, "{s}: {:?}", sol.report);
        let mid = sol.states.column(10).rows(0, 3).norm();
        assert!((mid - 0.8).abs() < 1e-2, "{s}: |p_10| = {mid}");
    }
}

/// The public Jacobian check passes the event's factor and catches one whose Jacobian has
/// the wrong sign, naming the entry.
#[test]
fn the_jacobian_check_passes_the_factor_and_catches_a_wrong_one() {
    use clamp_api::jacobian_check::{check_jacobians, JacobianCheck};
    let x = DMatrix::from_fn(6, 5, |r, c| 0.1 * (r + 1) as f64 + 0.05 * c as f64);
    let good = OnSphere {
        keys: [2],
        radius: 0.8,
        noise: NoiseModel::isotropic(1e-3),
    };
    let worst = check_jacobians(&good, &x, &JacobianCheck::default()).unwrap();
    assert!(worst < 1e-7, "{worst}");
    let bad = Negated(good);
    let e = check_jacobians(&bad, &x, &JacobianCheck::default()).unwrap_err();
    assert_eq!(e.key, (0, 2));
    assert!(e.entry.1 < 3, "a position coordinate: {e}");
    assert!(
        (e.analytic + e.numeric).abs() < 1e-6 && e.error > 1.0,
        "{e}"
    );
    assert!(e.to_string().contains("`negated` factor"), "{e}");
}

/// A factor whose Jacobian has the wrong sign promises descent that never comes: the
/// damping shrinks every step to nothing, and `gauss-newton` says it is stuck
/// (`DampingLimit`, not converged) instead of reporting a small step as convergence.
#[test]
fn a_wrong_jacobian_ends_at_the_damping_limit_not_converged() {
    use clamp_api::Termination;
    let prior = constant_velocity(3, 20, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
    let events = vec![event("start:position=0;0;0"), event("goal:position=1;0;0")];
    let mut g = graph(&prior, Scene::empty(), 0.0, &events);
    g.factors.push(Box::new(Negated(OnSphere {
        keys: [10],
        radius: 0.8,
        noise: NoiseModel::isotropic(1e-3),
    })));
    let x0 = clamp_solvers::problem::initial::conditional_mean(&g).unwrap();
    let sol = solver("gauss-newton").solve(&g, &x0).unwrap();
    assert_eq!(
        sol.report.termination,
        Termination::DampingLimit,
        "{:?}",
        sol.report
    );
    assert!(!sol.report.converged);
    // The same problem with the right Jacobian converges.
    g.factors.pop();
    g.factors.push(Box::new(OnSphere {
        keys: [10],
        radius: 0.8,
        noise: NoiseModel::isotropic(1e-3),
    }));
    let sol = solver("gauss-newton").solve(&g, &x0).unwrap();
    assert!(sol.report.converged, "{:?}", sol.report);
}

/// A plugin whose factor reads a state the prior does not have, or whose noise model has
/// another dimension than its residual, is bad input naming the factor's kind (exit 2 in
/// the CLI), not a numerical failure.
#[test]
fn a_malformed_plugin_factor_is_bad_input_naming_its_kind() {
    struct Bad(usize, NoiseModel);
    impl Likelihood for Bad {
        fn factors(&self, _ctx: &EventContext<'_>) -> Result<Vec<Box<dyn Factor>>> {
            Ok(vec![Box::new(OnSphere {
                keys: [self.0],
                radius: 0.5,
                noise: self.1.clone(),
            })])
        }
    }
    let prior = constant_velocity(3, 20, &[0.0; 3], &[1.0, 0.0, 0.0], 1.0);
    for (key, noise, what) in [
        (
            21,
            NoiseModel::isotropic(1e-3),
            "reads state [21], the prior has 21 states",
        ),
        (
            3,
            NoiseModel::Diagonal {
                sigmas: vec![1e-3, 1e-3],
            },
            "does not match its dimension 1",
        ),
    ] {
        let events: Vec<Box<dyn Likelihood>> = vec![Box::new(Bad(key, noise))];
        let e = clamp_solvers::problem::assemble(
            &prior,
            std::sync::Arc::new(Scene::empty()),
            std::sync::Arc::new(clamp_api::PointBody::new(3, 0.0)),
            &events,
        )
        .err()
        .expect("refused");
        assert!(e.is_bad_input(), "{e}");
        let msg = e.to_string();
        assert!(msg.contains("on-sphere") && msg.contains(what), "{msg}");
    }
}
