//! Every reproduction's safety numbers are certificates: on the built-in reaching
//! experiment (both solvers) and `examples/compare_solvers.toml`, every case's reported
//! clearance agrees with a dense check of its continuous path (2 000 points per
//! interval on the Hermite curve) to the certificate's tolerance, every case that
//! reports "no collision" is clear on that dense check, and every case inside an
//! obstacle is invalid with the certified penetration. The three cases
//! (`same-room-behind` of both, and the SQP from behind the boxes through the command's
//! own path) end certified collision-free or reported invalid with the penetration.

use std::sync::Arc;

use clamp::api::certificate::Reason;
use clamp::api::registry::PluginSpec;
use clamp::api::{Body, Likelihood, PointBody, Scene, Trajectory};
use clamp::experiment::{run, CaseOutcome, Experiment, RunOutcome, BUILTIN_REACHING};
use clamp::reproduction::{solve_task, Checks};
use clamp::solvers::problem::assemble;
use clamp::solvers::problem::coarse::Coarsening;
mod common;
use common::dense_clearance;

fn run_text(text: &str, origin: &str) -> (Experiment, RunOutcome) {
    let registry = clamp::registry().unwrap();
    let base = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples");
    let exp = Experiment::parse(text, origin, &base, registry).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let out = run(&exp, dir.path(), None, registry).unwrap();
    (exp, out)
}

/// Check every case of `out` against its dense path; the scene of case `k` from `exp`.
fn check_all(exp: &Experiment, out: &RunOutcome) {
    let data = clamp::experiment::Data::load(&exp.data).unwrap();
    let base = std::path::Path::new(".");
    for v in &out.variants {
        for c in &v.cases {
            let case = exp.cases.iter().find(|k| k.name == c.case).unwrap();
            let scene = data
                .scene(case.scene.as_deref(), base, "test", "scene")
                .unwrap();
            check_case(&v.name, c, &scene);
        }
    }
}

fn check_case(variant: &str, c: &CaseOutcome, scene: &Scene) {
    let label = format!("{variant}/{}", c.case);
    let a = &c.assessment;
    let Some(cert) = &a.clearance else {
        assert!(
            scene.is_empty(),
            "{label}: no certificate in a room with obstacles"
        );
        return;
    };
    let brute = dense_clearance(&c.trajectory, scene);
    let m = c.metrics.min_clearance.unwrap();
    assert!(
        m <= brute + 1e-4 && m >= brute - 1e-3,
        "{label}: reported clearance {m} against a dense {brute}"
    );
    assert_eq!(m, cert.closest.clearance, "{label}");
    assert_eq!(c.metrics.collision, !a.collision_free(), "{label}");
    if !c.metrics.collision {
        assert!(
            brute >= -1e-9,
            "{label}: says no collision, dense check {brute}"
        );
    }
    if brute < -1e-4 {
        assert!(!a.verdict.valid, "{label}");
        let pen = a.verdict.reasons.iter().find_map(|r| match r {
            Reason::Collision { lower_bound, .. } => Some(*lower_bound),
            _ => None,
        });
        let pen = pen.unwrap_or_else(|| panic!("{label}: no collision reason"));
        assert!(
            pen <= brute + 1e-9,
            "{label}: certified {pen} vs dense {brute}"
        );
    }
}

#[test]
fn the_built_in_experiment_reports_certified_clearances() {
    let sqp = "\n[[variant]]\nname = \"weighted-sqp\"\nsolver = \"clarabel-sqp\"\n";
    // The default (constant-velocity) prior: both solvers are certified clear from
    // behind the boxes.
    let (exp, out) = run_text(&(BUILTIN_REACHING.to_string() + sqp), "reaching.toml");
    check_all(&exp, &out);
    for v in ["weighted", "weighted-sqp"] {
        let c = out.variants.iter().find(|x| x.name == v).unwrap();
        let c = c
            .cases
            .iter()
            .find(|c| c.case == "same-room-behind")
            .unwrap();
        assert!(
            c.assessment.verdict.valid,
            "{v}: {:?}",
            c.assessment.verdict
        );
        assert!(c.assessment.collision_free(), "{v}");
    }
    // The paper's prior (the case the certificate was built for).
    let paper = BUILTIN_REACHING.replacen(
        "learner = \"batch\"",
        "learner = { name = \"batch\", prior = \"paper\" }",
        1,
    );
    assert_ne!(paper, BUILTIN_REACHING);
    let (exp, out) = run_text(&(paper + sqp), "reaching.toml");
    check_all(&exp, &out);
    // The first case, as the README states it: weighted with the paper's prior,
    // from behind the boxes in the recording room, gauss-newton ends inside box 3 and
    // says so; clarabel-sqp is certified clear.
    let case = |v: &str| {
        out.variants
            .iter()
            .find(|x| x.name == v)
            .unwrap()
            .cases
            .iter()
            .find(|c| c.case == "same-room-behind")
            .unwrap()
    };
    let gn = &case("weighted").assessment;
    assert!(
        !gn.verdict.valid && !gn.collision_free(),
        "{:?}",
        gn.verdict
    );
    let pen = gn.clearance.as_ref().unwrap().closest.clone();
    assert!(pen.clearance > -0.03 && pen.clearance < -0.015, "{pen:?}");
    assert_eq!(pen.obstacle_label, "box3");
    let sqp = &case("weighted-sqp").assessment;
    assert!(sqp.verdict.valid, "{:?}", sqp.verdict);
    assert!(sqp.clearance.as_ref().unwrap().lower_bound > 0.04);
}

#[test]
fn compare_solvers_reports_certified_clearances() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/compare_solvers.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let (exp, out) = run_text(&text, "compare_solvers.toml");
    check_all(&exp, &out);
    // From behind the boxes both solvers' first paths cut into box 3 between checked
    // points; one refinement pass each clears them (README, compare_solvers.toml).
    for v in &out.variants {
        let c = v
            .cases
            .iter()
            .find(|c| c.case == "same-room-behind")
            .unwrap();
        assert!(c.refine.passes >= 1, "{}: {:?}", v.name, c.refine);
        assert!(
            c.assessment.verdict.valid,
            "{}: {:?}",
            v.name, c.assessment.verdict
        );
        let lower = c.assessment.clearance.as_ref().unwrap().lower_bound;
        assert!(lower > 0.02, "{}: {lower}", v.name);
    }
}

#[test]
fn the_sqp_from_behind_the_boxes_is_certified_or_invalid() {
    // The command of the issue, through the path `clamp reproduce` takes: the weighted
    // prior of the built-in experiment, the recording room, the SQP with the hinge.
    let (exp, out) = run_text(BUILTIN_REACHING, "reaching.toml");
    let registry = clamp::registry().unwrap();
    let data = clamp::experiment::Data::load(&exp.data).unwrap();
    let scene = data
        .scene(Some("room"), std::path::Path::new("."), "test", "scene")
        .unwrap();
    let prior = out.variants[0].priors.last().unwrap().clone();
    let ev = |w: &str| {
        registry
            .likelihood(&PluginSpec::parse_word(w, "--event").unwrap())
            .unwrap()
    };
    let events: Vec<Box<dyn Likelihood>> = vec![
        ev("start:position=0.42;-0.12;0.08"),
        ev("goal:position=0;-0.69;0.07"),
        ev("collision-hinge"),
    ];
    let body: Arc<dyn Body> = Arc::new(PointBody::new(3, 0.0));
    let solver = registry
        .solver(&PluginSpec::parse_word("clarabel-sqp", "--solver").unwrap())
        .unwrap();
    let graph = assemble(&prior, scene.clone(), body.clone(), &events).unwrap();
    let done = solve_task(
        graph,
        &prior,
        scene.clone(),
        body,
        &events,
        solver.as_ref(),
        Coarsening::Auto,
        &Checks::default(),
    )
    .unwrap();
    let t = Trajectory::new(
        prior.names().to_vec(),
        prior.times().to_vec(),
        done.solution.states.clone(),
    )
    .unwrap();
    let brute = dense_clearance(&t, &scene);
    let cert = done.assessment.clearance.as_ref().unwrap();
    assert!(
        cert.closest.clearance <= brute + 1e-4,
        "{cert:?} vs {brute}"
    );
    // The issue saw this path 22.5 mm inside a box with "min clearance 0.0500 m"
    // reported; now it is certified clear, and the dense check agrees.
    assert!(
        done.assessment.verdict.valid,
        "{:?}",
        done.assessment.verdict
    );
    assert!(
        cert.lower_bound > 0.0 && brute >= cert.lower_bound,
        "{cert:?} vs {brute}"
    );
}
