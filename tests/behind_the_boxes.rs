//! The built-in reaching experiment with the default, constant-velocity prior (issue 15): from the
//! starts behind the boxes, which the weighted demos barely cover, the weighted
//! reproductions are valid and no jerkier than twice the unweighted ones, while the
//! paper's findings of `tests/paper_reaching.rs` still hold for the weighted prior.

use clamp::experiment::{run, Experiment, VariantOutcome, BUILTIN_REACHING};

#[test]
fn weighted_reproductions_behind_the_boxes_are_smooth_with_the_default_prior() {
    let registry = clamp::registry().unwrap();
    // The built-in experiment as `clamp run` runs it: its learner is `batch` with the
    // default prior, constant velocity.
    assert!(BUILTIN_REACHING.contains("learner = \"batch\""));
    let exp = Experiment::parse(
        BUILTIN_REACHING,
        "reaching.toml",
        std::path::Path::new("."),
        registry,
    )
    .unwrap();
    assert_eq!(
        exp.variants[0].choices.learner.table.get("prior"),
        None,
        "the built-in experiment uses the default prior"
    );
    let dir = tempfile::tempdir().unwrap();
    let o = run(&exp, dir.path(), None, registry).unwrap();
    let variant =
        |name: &str| -> &VariantOutcome { o.variants.iter().find(|v| v.name == name).unwrap() };
    let (w, u) = (variant("weighted"), variant("unweighted"));
    let case =
        |v: &VariantOutcome, name: &str| v.cases.iter().find(|c| c.case == name).unwrap().clone();
    for name in ["same-room-behind", "empty-room-behind", "displaced-behind"] {
        let (cw, cu) = (case(w, name), case(u, name));
        assert!(
            cw.assessment.verdict.valid,
            "{name}: {:?}",
            cw.assessment.verdict
        );
        let (jw, ju) = (cw.metrics.mean_squared_jerk, cu.metrics.mean_squared_jerk);
        assert!(
            jw <= 2.0 * ju,
            "{name}: mean squared jerk {jw:.1} vs unweighted {ju:.1}"
        );
    }
    // The paper's findings.
    let (pw, pu) = (
        &w.prior_metrics.last().unwrap().mean_path,
        &u.prior_metrics.last().unwrap().mean_path,
    );
    assert!(pw.deviation_mean <= 0.5 * pu.deviation_mean);
    assert!(pw.deviation_max <= 0.5 * pu.deviation_max);
    let (lw, lu) = (
        case(w, "empty-room-open").metrics.length_ratio,
        case(u, "empty-room-open").metrics.length_ratio,
    );
    assert!(
        lw <= 1.10 && lw < lu,
        "open start, empty room: {lw:.4} vs {lu:.4}"
    );
    for v in [w, u] {
        for c in v.cases.iter().filter(|c| c.case.starts_with("displaced")) {
            assert!(c.assessment.collision_free(), "{} {}", v.name, c.case);
        }
    }
}
