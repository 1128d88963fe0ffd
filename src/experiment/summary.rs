//! `summary.md`: the prior of each variant, then a table of variants × cases and why the
//! invalid ones are not valid. Built a case at a time ([`Summary`]), so that a run writes
//! it from its pair records one at a time; [`summary_md`] builds it from a whole
//! `metrics.json` (`clamp merge`).

use std::fmt::Write as _;

use serde_json::{json, Value};

fn num(v: &Value, digits: usize) -> String {
    match v.as_f64() {
        Some(x) if x.abs() >= 1e4 || (x != 0.0 && x.abs() < 10f64.powi(-(digits as i32))) => {
            format!("{x:.2e}")
        }
        Some(x) => format!("{x:.digits$}"),
        None => "–".into(),
    }
}

/// `summary.md` in the making: the priors table, then the rows of the cases added.
pub struct Summary {
    text: String,
    /// `- variant / case: why` of every case that is not valid.
    why: Vec<String>,
    /// `variant/case` of every case that is not valid.
    invalid: Vec<String>,
}

impl Summary {
    /// The summary of experiment `experiment` with the prior metrics (the `priors` list of
    /// `metrics.json`) of every variant, `(name, priors)`, and no case yet.
    pub fn new<'a>(
        experiment: &str,
        priors: impl IntoIterator<Item = (&'a str, &'a Value)>,
    ) -> Summary {
        let mut s = String::new();
        let _ = writeln!(s, "# {experiment}\n");
        let _ = writeln!(
            s,
            "## Priors (mean path against the straight line between its ends)\n"
        );
        let _ = writeln!(s, "| variant | demos | deviation mean (m) | deviation max (m) | height max (m) | length ratio |");
        let _ = writeln!(s, "|---|---:|---:|---:|---:|---:|");
        for (name, list) in priors {
            for p in list.as_array().into_iter().flatten() {
                let m = &p["mean_path"];
                let _ = writeln!(
                    s,
                    "| {name} | {} | {} | {} | {} | {} |",
                    p["demos"],
                    num(&m["deviation_mean"], 4),
                    num(&m["deviation_max"], 4),
                    num(&m["height_max"], 4),
                    num(&m["length_ratio"], 3)
                );
            }
        }
        let _ = writeln!(s, "\n## Reproductions\n");
        let _ = writeln!(s, "| variant | case | valid | converged | iterations | solve (ms) | deviation max (m) | length ratio | min clearance (m) | collision | goal error (m) | mean sq. jerk |");
        let _ = writeln!(
            s,
            "|---|---|---|---|---:|---:|---:|---:|---:|---|---:|---:|"
        );
        Summary {
            text: s,
            why: Vec::new(),
            invalid: Vec::new(),
        }
    }

    /// Add the row of a case of variant `variant`, its `metrics.json` entry `c`.
    pub fn case(&mut self, variant: &str, c: &Value) {
        let (m, r) = (&c["metrics"], &c["report"]);
        let verdict = &c["assessment"]["verdict"];
        let valid = verdict["valid"].as_bool() == Some(true);
        let case = c["case"].as_str().unwrap_or("");
        if !valid {
            let why: Vec<&str> = verdict["why"]
                .as_array()
                .into_iter()
                .flatten()
                .filter_map(|w| w.as_str())
                .collect();
            self.why
                .push(format!("- {variant} / {case}: {}", why.join("; ")));
            self.invalid.push(format!("{variant}/{case}"));
        }
        let _ = writeln!(
            self.text,
            "| {variant} | {case} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            if valid { "yes" } else { "**no**" },
            if r["converged"].as_bool() == Some(true) {
                "yes"
            } else {
                "**no**"
            },
            r["iterations"],
            num(&json!(r["seconds"].as_f64().unwrap_or(0.0) * 1e3), 2),
            num(&m["deviation_max"], 4),
            num(&m["length_ratio"], 3),
            num(&m["min_clearance"], 4),
            if m["collision"].as_bool() == Some(true) {
                "**yes**"
            } else {
                "no"
            },
            num(&m["goal_error"], 4),
            num(&m["mean_squared_jerk"], 3)
        );
    }

    /// The pairs added that are not valid, as `variant/case`.
    pub fn invalid(&self) -> &[String] {
        &self.invalid
    }

    /// The text of `summary.md`.
    pub fn text(&self) -> String {
        let mut s = self.text.clone();
        let _ = writeln!(
            s,
            "\nClearances are certified along the continuous path (the cubic Hermite curve \
             between states) to 1e-4 m; `valid` is the verdict on it, the motion and the events."
        );
        if !self.why.is_empty() {
            let _ = writeln!(s, "\n### Why not valid\n");
            for line in &self.why {
                let _ = writeln!(s, "{line}");
            }
        }
        s
    }
}

/// `summary.md` of a whole `metrics.json`.
pub fn summary_md(metrics: &Value) -> String {
    let variants = metrics["variants"]
        .as_array()
        .map_or(&[][..], Vec::as_slice);
    let name = |v: &Value| v["name"].as_str().unwrap_or("").to_string();
    let names: Vec<String> = variants.iter().map(name).collect();
    let mut s = Summary::new(
        metrics["experiment"].as_str().unwrap_or("experiment"),
        names
            .iter()
            .map(String::as_str)
            .zip(variants.iter().map(|v| &v["priors"])),
    );
    for (v, n) in variants.iter().zip(&names) {
        for c in v["cases"].as_array().into_iter().flatten() {
            s.case(n, c);
        }
    }
    s.text()
}
