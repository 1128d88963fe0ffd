//! Running an experiment: load the data, prepare the cases (every scene read before any
//! work starts), run the variants in parallel, write the outputs.

use std::io::IsTerminal;
use std::path::Path;
use std::sync::Mutex;

use rayon::prelude::*;

use super::config::Experiment;
use super::data::Data;
use super::outputs::{metrics_json, write_outputs};
use super::pipeline::{run_variant, PreparedCase, VariantOutcome};
use crate::api::registry::Registry;
use crate::api::{Error, InputKind, Location, Result};

/// Which share of the cases to run: `index`-th (1-based) of `count` shards.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard index.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// Parse `K/N` (1 ≤ K ≤ N).
    pub fn parse(s: &str) -> Result<Shard> {
        let bad = || {
            Error::input(
                "--shard",
                Location::Whole,
                InputKind::InvalidValue,
                format!("`{s}`, expected K/N with 1 ≤ K ≤ N"),
            )
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { index: k, count: n })
    }

    /// Whether case `i` (0-based) belongs to this shard: every `count`-th case.
    pub fn holds(&self, i: usize) -> bool {
        i % self.count == self.index - 1
    }
}

/// What a run produced.
pub struct RunOutcome {
    /// Per variant.
    pub variants: Vec<VariantOutcome>,
    /// `metrics.json` as written.
    pub metrics: serde_json::Value,
}

/// Progress reporting: a bar on a terminal, plain lines otherwise.
struct Progress {
    bar: Option<indicatif::ProgressBar>,
    lines: Mutex<()>,
}

impl Progress {
    fn new(total: usize) -> Progress {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(total as u64);
            b.set_style(
                indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {msg}")
                    .expect("a valid template"),
            );
            b
        });
        Progress {
            bar,
            lines: Mutex::new(()),
        }
    }

    fn step(&self, msg: &str) {
        match &self.bar {
            Some(b) => {
                b.inc(1);
                b.set_message(msg.to_string());
            }
            None => {
                let _guard = self.lines.lock();
                eprintln!("clamp run: {msg}");
            }
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}

/// Run `exp` (the cases of `shard` only, when given) and write its outputs to `out`.
pub fn run(
    exp: &Experiment,
    out: &Path,
    shard: Option<Shard>,
    registry: &Registry,
) -> Result<RunOutcome> {
    let data = Data::load(&exp.data)?;
    let mut prepared = Vec::new();
    for (i, c) in exp.cases.iter().enumerate() {
        let scene = data.scene(
            c.scene.as_deref(),
            &exp.base,
            &exp.origin,
            &format!("case[{}].scene", i + 1),
        )?;
        if shard.is_none_or(|s| s.holds(i)) {
            prepared.push(PreparedCase {
                index: i,
                case: c,
                scene,
            });
        }
    }
    let progress = Progress::new(exp.variants.len() * (1 + prepared.len()));
    let step = |m: &str| progress.step(m);
    let variants = exp
        .variants
        .par_iter()
        .map(|v| run_variant(exp, &data, v, &prepared, registry, &step))
        .collect::<Result<Vec<_>>>();
    progress.finish();
    let variants = variants?;
    let index: Vec<usize> = prepared.iter().map(|p| p.index).collect();
    let metrics = metrics_json(
        &exp.name,
        shard.map(|s| (s.index, s.count)),
        &variants,
        &index,
    );
    write_outputs(out, &exp.resolved, &metrics, &variants)?;
    if exp.outputs.plots {
        super::figures::write_figures(out, &exp.name, &data, &variants, &prepared)?;
    }
    Ok(RunOutcome { variants, metrics })
}
