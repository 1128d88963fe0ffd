//! The paper's reaching findings (§VI, Figs. 4–5) on the built-in reaching experiment, with
//! the default seed and two others, both solvers:
//! - the weighted prior's mean deviates from the intended straight path by at most half as
//!   much as the unweighted one's;
//! - reproduced from the open side in the room without obstacles, the weighted path is
//!   within 10% of the straight-line length and shorter than the unweighted one;
//! - with the obstacles displaced, every reproduction is collision-free.

use clamp::experiment::{run, Experiment, RunOutcome, VariantOutcome, BUILTIN_REACHING};

fn run_seed(seed: u64) -> RunOutcome {
    let registry = clamp::registry().unwrap();
    let text = BUILTIN_REACHING.replace("seed = 1\n", &format!("seed = {seed}\n"))
        + "\n[[variant]]\nname = \"weighted-sqp\"\nsolver = \"clarabel-sqp\"\n\
           \n[[variant]]\nname = \"unweighted-sqp\"\nweight = \"uniform\"\nsolver = \"clarabel-sqp\"\n";
    let exp =
        Experiment::parse(&text, "reaching.toml", std::path::Path::new("."), registry).unwrap();
    assert_eq!(exp.variants.len(), 4);
    let dir = tempfile::tempdir().unwrap();
    run(&exp, dir.path(), None, registry).unwrap()
}

fn variant<'a>(o: &'a RunOutcome, name: &str) -> &'a VariantOutcome {
    o.variants.iter().find(|v| v.name == name).unwrap()
}

fn check_seed(seed: u64) {
    let o = run_seed(seed);
    let (w, u) = (variant(&o, "weighted"), variant(&o, "unweighted"));
    let (pw, pu) = (
        &w.prior_metrics.last().unwrap().mean_path,
        &u.prior_metrics.last().unwrap().mean_path,
    );
    assert!(
        pw.deviation_mean <= 0.5 * pu.deviation_mean && pw.deviation_max <= 0.5 * pu.deviation_max,
        "seed {seed}: prior deviation weighted {:.4}/{:.4} vs unweighted {:.4}/{:.4}",
        pw.deviation_mean,
        pw.deviation_max,
        pu.deviation_mean,
        pu.deviation_max
    );
    for (wn, un) in [
        ("weighted", "unweighted"),
        ("weighted-sqp", "unweighted-sqp"),
    ] {
        let case = |v: &VariantOutcome| {
            v.cases
                .iter()
                .find(|c| c.case == "empty-room-open")
                .unwrap()
                .metrics
                .length_ratio
        };
        let (lw, lu) = (case(variant(&o, wn)), case(variant(&o, un)));
        assert!(
            lw <= 1.10 && lw < lu,
            "seed {seed}, {wn}: empty room, open start: length ratio {lw:.4} vs {un} {lu:.4}"
        );
    }
    for v in &o.variants {
        for c in v.cases.iter().filter(|c| c.case.starts_with("displaced")) {
            assert!(
                !c.metrics.collision && c.metrics.min_clearance.unwrap() > 0.0,
                "seed {seed}, {}/{}: collides (clearance {:?})",
                v.name,
                c.case,
                c.metrics.min_clearance
            );
            assert!(
                c.report.solve.converged,
                "seed {seed}, {}/{}: not converged",
                v.name, c.case
            );
            assert!(
                c.metrics.goal_error < 0.01,
                "seed {seed}, {}/{}: misses the goal",
                v.name,
                c.case
            );
        }
    }
}

#[test]
fn reaching_default_seed() {
    check_seed(1);
}

#[test]
fn reaching_seed_2() {
    check_seed(2);
}

#[test]
fn reaching_seed_3() {
    check_seed(3);
}
