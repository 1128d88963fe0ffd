//! The paper's placing finding (§VI, Figs. 7–8) on the built-in placing experiment,
//! learned incrementally: three demonstrations lift the object over a crate, then three are
//! recorded without it. After the three clean ones, the weighted prior's height above the
//! intended straight path is at most 30% of what it was after the first three; the
//! unweighted prior keeps at least 60% of it after all of them.

use clamp::experiment::{run, Experiment};

fn check_seed(seed: u64) {
    let registry = clamp::registry().unwrap();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/placing.toml"
    ))
    .unwrap()
    .replace("seed = 1\n", &format!("seed = {seed}\n"));
    let exp =
        Experiment::parse(&text, "placing.toml", std::path::Path::new("."), registry).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let o = run(&exp, dir.path(), None, registry).unwrap();
    let height = |name: &str, after: usize| {
        let v = o.variants.iter().find(|v| v.name == name).unwrap();
        assert_eq!(v.priors.len(), 6, "one prior after every update");
        let p = &v.prior_metrics[after - 1];
        assert_eq!(p.demos, after);
        p.mean_path.height_max
    };
    let (w3, w6) = (height("weighted", 3), height("weighted", 6));
    let (u3, u6) = (height("unweighted", 3), height("unweighted", 6));
    assert!(
        w3 > 0.15 && u3 > 0.15,
        "seed {seed}: the first priors lift over the crate: {w3:.3}, {u3:.3}"
    );
    assert!(w6 <= 0.3 * w3, "seed {seed}: weighted {w3:.3} -> {w6:.3}");
    assert!(u6 >= 0.6 * u3, "seed {seed}: unweighted {u3:.3} -> {u6:.3}");
    for v in &o.variants {
        for c in &v.cases {
            assert!(
                c.report.solve.converged && c.metrics.goal_error < 0.01,
                "seed {seed}: {}/{}",
                v.name,
                c.case
            );
        }
    }
}

#[test]
fn placing_default_seed() {
    check_seed(1);
}

#[test]
fn placing_seed_2() {
    check_seed(2);
}

#[test]
fn placing_seed_3() {
    check_seed(3);
}
