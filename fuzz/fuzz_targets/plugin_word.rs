//! Plugin words and tables (`clamp_api::registry::PluginSpec::parse_word` / `from_toml`,
//! then `Registry::check` and the builders, as `--weight`, `--event`, `--solver`,
//! `--learner`, `--body` and experiment files use them), with every plugin clamp links.
//!
//! Input: a word such as `obstacle-hinge:epsilon=0.3`, or, when it starts with `{`, a
//! TOML inline table `{ name = "...", key = value }`. Never panics; a checked spec is
//! written back (`spec_word`) to a word that checks to the same parameters; a built
//! weight gives weights in [0, 1]; a built learner learns a finite prior from three tiny
//! demos; a built event or solver reproduces a tiny prior without NaN.
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "common/mod.rs"]
mod common;

use std::sync::{Arc, OnceLock};

use clamp::reproduction::{solve_task, Checks};
use clamp_api::io::parse_scene;
use clamp_api::nalgebra::DMatrix;
use clamp_api::registry::{spec_word, ParamValue, Params, PluginKind, PluginSpec, Registry};
use clamp_api::{Body, BodyContext, GaussMarkovPrior, Likelihood, PointBody, Scene, Trajectory};
use clamp_solvers::problem::assemble;
use clamp_solvers::problem::coarse::Coarsening;
use clamp_solvers::refine::RefineParams;

const ORIGIN: &str = "--fuzz";

struct Fixture {
    /// Three demos, 3-D, 6 states each, and their (uniform) weights.
    demos: Vec<Trajectory>,
    weights: Vec<Vec<f64>>,
    /// A 7-D (joint-space) trajectory for arm weights.
    joints: Trajectory,
    scene: Arc<Scene>,
    prior: GaussMarkovPrior,
}

fn fixture() -> &'static Fixture {
    static F: OnceLock<Fixture> = OnceLock::new();
    F.get_or_init(|| {
        let names: Vec<String> = ["x", "y", "z"].iter().map(|s| s.to_string()).collect();
        let times: Vec<f64> = (0..6).map(|i| 0.2 * i as f64).collect();
        let demos: Vec<Trajectory> = (0..3)
            .map(|k| {
                let states = DMatrix::from_fn(6, 6, |r, c| {
                    let s = c as f64 / 5.0;
                    match r {
                        0 => s,
                        1 => 0.1 * k as f64 * s * (1.0 - s),
                        2 => 0.2 + 0.05 * k as f64,
                        3 => 1.0,
                        4 => 0.1 * k as f64 * (1.0 - 2.0 * s),
                        _ => 0.0,
                    }
                });
                Trajectory::new(names.clone(), times.clone(), states).unwrap()
            })
            .collect();
        let weights = vec![vec![1.0; 6]; 3];
        let jn: Vec<String> = (1..=7).map(|i| format!("q{i}")).collect();
        let home = clamp_jaco2::JACO2_HOME;
        let joints = Trajectory::new(
            jn,
            times.clone(),
            DMatrix::from_fn(14, 6, |r, c| if r < 7 { home[r] + 0.01 * c as f64 } else { 0.05 }),
        )
        .unwrap();
        let scene = Arc::new(
            parse_scene(
                "[[obstacle]]\nshape = \"box\"\nsize = [0.2, 0.2, 0.2]\nposition = [0.5, 0.05, 0.2]\n",
                "room.toml",
            )
            .unwrap(),
        );
        let registry = clamp::registry().unwrap();
        let learner = registry.learner(&PluginSpec::named("batch", "fixture")).unwrap();
        let prior = learner.learn(&demos, &weights).unwrap().prior;
        Fixture {
            demos,
            weights,
            joints,
            scene,
            prior,
        }
    })
}

/// Whether `spec_word` can spell these parameters (its docs: not a string with `,` or
/// surrounding blanks, not an empty list, not a list of strings with an empty one or
/// one holding `;`).
fn spellable(params: &Params) -> bool {
    params.values().iter().all(|(_, v)| match v {
        Some(ParamValue::Str(s)) => !s.contains(',') && s.trim() == s,
        Some(ParamValue::FloatList(l)) => !l.is_empty(),
        Some(ParamValue::StrList(l)) => l
            .iter()
            .all(|s| !s.is_empty() && !s.contains([',', ';']) && s.trim() == s),
        _ => true,
    })
}

/// `spec` with the integer parameter `key` lowered to `max` where `params` (its checked
/// values) exceed it: a bound on the work of one execution, not on what is valid.
fn capped(spec: &PluginSpec, params: &Params, key: &str, max: i64) -> PluginSpec {
    let mut capped = spec.clone();
    if params.i64(key).is_ok_and(|n| n > max) {
        let v = if capped.textual {
            toml::Value::String(max.to_string())
        } else {
            toml::Value::Integer(max)
        };
        capped.table.insert(key.into(), v);
    }
    capped
}

fn event(registry: &Registry, word: &str) -> Box<dyn Likelihood> {
    registry
        .likelihood(&PluginSpec::parse_word(word, "fixture").unwrap())
        .unwrap()
}

/// Reproduce the fixture's prior with `events` and `solver`; on Ok, no NaN.
fn reproduce(events: &[Box<dyn Likelihood>], solver: &dyn clamp_api::MapSolver) {
    let f = fixture();
    let body: Arc<dyn Body> = Arc::new(PointBody::new(3, 0.0));
    let Ok(graph) = assemble(&f.prior, f.scene.clone(), body.clone(), events) else {
        return;
    };
    let checks = Checks {
        refine: RefineParams {
            passes: 1,
            ..Default::default()
        },
        ..Default::default()
    };
    if let Ok(r) = solve_task(
        graph,
        &f.prior,
        f.scene.clone(),
        body,
        events,
        solver,
        Coarsening::Off,
        &checks,
    ) {
        common::finite_matrix("solution", &r.solution.states);
        if let Some(c) = &r.assessment.clearance {
            assert!(!c.closest.clearance.is_nan(), "certified clearance is NaN");
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Some(text) = common::text(data) else {
        return;
    };
    let spec = if text.trim_start().starts_with('{') {
        let Ok(t) = toml::from_str::<toml::Table>(&format!("p = {text}")) else {
            return;
        };
        let Some(v) = t.get("p") else { return };
        match PluginSpec::from_toml(v, "fuzz.toml", "p") {
            Ok(s) => s,
            Err(_) => return,
        }
    } else {
        match PluginSpec::parse_word(text, ORIGIN) {
            Ok(s) => s,
            Err(_) => return,
        }
    };
    let registry = clamp::registry().expect("registry");
    for kind in PluginKind::ALL {
        let Ok(params) = registry.check(kind, &spec) else {
            continue;
        };
        for (k, v) in params.values() {
            match v {
                Some(ParamValue::Float(x)) => assert!(x.is_finite(), "{k} = {x}"),
                Some(ParamValue::FloatList(l)) => common::finite(k, l.iter().copied()),
                _ => {}
            }
        }
        if spellable(&params) {
            let word = spec_word(&params);
            let back = PluginSpec::parse_word(&word, ORIGIN)
                .unwrap_or_else(|e| panic!("`{word}` does not parse: {e}"));
            let p2 = registry
                .check(kind, &back)
                .unwrap_or_else(|e| panic!("`{word}` does not check: {e}"));
            assert_eq!(
                p2.values(),
                params.values(),
                "`{word}` reads back otherwise"
            );
            assert_eq!(spec_word(&p2), word);
        }
        let f = fixture();
        match kind {
            PluginKind::Learner => {
                if let Ok(l) = registry.learner(&spec) {
                    if let Ok(learned) = l.learn(&f.demos, &f.weights) {
                        common::finite_prior(&learned.prior);
                    }
                }
            }
            PluginKind::Weight => {
                if let Ok(w) = registry.weight(&spec) {
                    for t in [&f.demos[1], &f.joints] {
                        if let Ok(ws) = clamp::weights::weigh_trajectory(w.as_ref(), t, &f.scene) {
                            for x in ws {
                                assert!(
                                    (0.0..=1.0).contains(&x.weight),
                                    "weight {} (clearance {}) of `{text}`",
                                    x.weight,
                                    x.clearance
                                );
                                assert!(!x.clearance.is_nan(), "clearance NaN of `{text}`");
                            }
                        }
                    }
                }
            }
            PluginKind::Likelihood => {
                // At most 1000 checks between states: more is valid and only slow (the
                // fixture's 5 intervals at 300 000 checks each take 11 s).
                let capped = capped(&spec, &params, "checks_between", 1000);
                if let Ok(e) = registry.likelihood(&capped) {
                    let solver = registry
                        .solver(
                            &PluginSpec::parse_word("gauss-newton:max_iterations=15", "fixture")
                                .unwrap(),
                        )
                        .unwrap();
                    let events = vec![event(registry, "start:position=0;0;0.2"), e];
                    reproduce(&events, solver.as_ref());
                }
            }
            PluginKind::Solver => {
                // At most 15 iterations, so that an execution stays short.
                let capped = capped(&spec, &params, "max_iterations", 15);
                if let Ok(s) = registry.solver(&capped) {
                    let events = vec![
                        event(registry, "start:position=0;0;0.2"),
                        event(registry, "goal:position=1;0;0.2"),
                        event(registry, "collision-hinge"),
                    ];
                    reproduce(&events, s.as_ref());
                }
            }
            PluginKind::Body => {
                let _ = registry.body(&spec, &BodyContext { position_dim: 3 });
            }
        }
    }
});
