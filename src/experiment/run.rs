//! Running an experiment in stages: check everything that can be checked before any
//! work (the data, the scenes, the output names and folder, every case of every variant
//! on the variant's grid), learn every variant, set every case up on its prior, reproduce
//! every case, and write the outputs over those of an earlier run.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use rayon::prelude::*;

use super::case::PreparedCase;
use super::config::{Experiment, Variant};
use super::data::Data;
use super::figures::{write_figures, Drawn};
use super::finished::FinishedCase;
use super::folder::Folder;
use super::layout::{Facts, Layout, WorkFiles};
use super::learn::{learn, preprocessed};
use super::outcome::{all_prior_metrics, CaseOutcome, VariantOutcome};
use super::outputs::write_outputs;
use super::pipeline::{check_case, reproduce, setup};
use super::records::{self, config_hash};
use super::summary::Summary;
use crate::api::io::{parse_json, read_text, remove_stale_temporaries, write_atomic, FilePlan};
use crate::api::registry::Registry;
use crate::api::{Error, InputKind, Location, Result, Scene, Trajectory};
use crate::body::ReproductionBody;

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

/// How to run an experiment.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Run only the cases of this shard.
    pub shard: Option<Shard>,
    /// Skip the pairs an earlier run of the same resolved configuration finished into
    /// the same folder (their records, module [`records`](super::records)); refuse a
    /// folder of another configuration.
    pub resume: bool,
    /// Return every solved case's [`CaseOutcome`] in [`RunOutcome::variants`] and
    /// `metrics.json` in [`RunOutcome::metrics`] (memory that grows with the number of
    /// pairs); without it each pair is dropped once its record is written, and the
    /// outputs are written from the records one pair at a time, as the command line
    /// does.
    pub keep_results: bool,
}

/// What a run produced.
pub struct RunOutcome {
    /// Per variant; its `cases` are those this run solved when
    /// [`RunOptions::keep_results`] (a resumed run skips the pairs found finished:
    /// `metrics` holds every case).
    pub variants: Vec<VariantOutcome>,
    /// `metrics.json` as written, when [`RunOptions::keep_results`].
    pub metrics: Option<serde_json::Value>,
    /// `summary.md` as written, with the pairs that are not valid.
    pub summary: Summary,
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

/// The first error of results computed in parallel, in their order (so that a run
/// reports the same error every time).
fn in_order<T>(results: Vec<Result<T>>) -> Result<Vec<T>> {
    results.into_iter().collect()
}

/// Every file the run reads: the experiment file, the data's files and the cases' scene
/// files.
fn inputs(exp: &Experiment, data: &Data) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = Path::new(&exp.origin)
        .is_file()
        .then(|| PathBuf::from(&exp.origin))
        .into_iter()
        .collect();
    files.extend(data.files.iter().cloned());
    for c in &exp.cases {
        files.extend(data.scene_file(c.scene.as_deref(), &exp.base));
    }
    files
}

/// Refuse an output of `layout` that is one of `inputs` (by any name).
pub(super) fn check_inputs(inputs: &[PathBuf], layout: &Layout) -> Result<()> {
    let mut plan = FilePlan::new();
    plan.inputs("file", inputs);
    for f in layout.files() {
        plan.output("--out", &f);
    }
    plan.check()
}

/// Everything of a run that is checked before any work: the data and every case's scene
/// loaded, the output layout (of every case, so a shard refuses what a merge would),
/// the outputs apart from the inputs, the output folder claimed, every variant's demos
/// preprocessed and every case of every variant checked on that grid.
struct Checked<'e> {
    data: Data,
    cases: Vec<PreparedCase<'e>>,
    layout: Layout,
    folder: Folder,
    inputs: Vec<PathBuf>,
    demos: Vec<Vec<Trajectory>>,
    bodies: Vec<ReproductionBody>,
}

/// The body of `variant`, for a prior over the coordinates of its demos `demos`: an
/// arm's URDF, meshes and spheres are read (and its spheres fitted) here, once per
/// variant, before any work.
fn variant_body(
    variant: &Variant,
    demos: &[Trajectory],
    registry: &Registry,
) -> Result<ReproductionBody> {
    let dim = demos.first().map_or(3, Trajectory::position_dim);
    ReproductionBody::resolve(&variant.choices.body, dim, registry)
}

fn check<'e>(
    exp: &'e Experiment,
    out: &Path,
    shard: Option<Shard>,
    registry: &Registry,
) -> Result<Checked<'e>> {
    let data = Data::load(&exp.data)?;
    let mut all = Vec::new();
    for (i, c) in exp.cases.iter().enumerate() {
        let field = format!("{}.scene", c.field);
        let scene = data.scene(c.scene.as_deref(), &exp.base, &exp.origin, &field)?;
        all.push(PreparedCase {
            index: i,
            case: c,
            scene,
        });
    }
    let facts = Facts {
        demos: data.demos.len(),
        rooms: data.rooms().len(),
    };
    let every: Vec<usize> = (0..exp.cases.len()).collect();
    Layout::new(exp, &facts, &every, out, registry)?;
    let mine: Vec<usize> = every
        .into_iter()
        .filter(|&i| shard.is_none_or(|s| s.holds(i)))
        .collect();
    let layout = Layout::new(exp, &facts, &mine, out, registry)?.with_work(exp);
    let inputs = inputs(exp, &data);
    check_inputs(&inputs, &layout)?;
    let folder = Folder::claim(out)?;
    let demos = in_order(
        exp.variants
            .par_iter()
            .map(|v| preprocessed(exp, &data, v))
            .collect(),
    )?;
    let bodies = exp
        .variants
        .iter()
        .zip(&demos)
        .map(|(v, d)| variant_body(v, d, registry))
        .collect::<Result<Vec<_>>>()?;
    for ((v, d), body) in exp.variants.iter().zip(&demos).zip(&bodies) {
        for pc in &all {
            check_case(exp, &data, v, body, d, pc, registry)?;
        }
    }
    let cases = all
        .into_iter()
        .filter(|pc| mine.contains(&pc.index))
        .collect();
    Ok(Checked {
        data,
        cases,
        layout,
        folder,
        inputs,
        demos,
        bodies,
    })
}

/// Run `exp` (the cases of `shard` only, when given) and write its outputs to `out`:
/// [`run_with`] without `--resume`, keeping every case's outcome.
pub fn run(
    exp: &Experiment,
    out: &Path,
    shard: Option<Shard>,
    registry: &Registry,
) -> Result<RunOutcome> {
    let options = RunOptions {
        shard,
        resume: false,
        keep_results: true,
    };
    run_with(exp, out, &options, registry)
}

/// Which pairs an earlier run left finished in the folder of `layout` (per variant, per
/// case of the run: a record of this configuration that reads), when resuming; none
/// otherwise.
fn resumed(exp: &Experiment, layout: &Layout, resume: bool, hash: &str) -> Result<Vec<Vec<bool>>> {
    let work = layout.work.as_ref().expect("a run's layout has records");
    if resume {
        records::check_resume(&work.config, &exp.resolved, hash)?;
        // A killed run may have left a record half-written beside its target.
        for (dir, _) in &work.variants {
            remove_stale_temporaries(dir);
        }
    }
    exp.variants
        .iter()
        .zip(&work.variants)
        .map(|(v, (_, paths))| {
            paths
                .iter()
                .zip(&layout.cases)
                .map(|(p, &c)| match resume {
                    true => {
                        Ok(records::read_record(p, hash, &v.name, &exp.cases[c].name)?.is_some())
                    }
                    false => Ok(false),
                })
                .collect()
        })
        .collect()
}

/// The finished pair of variant `k` and the `i`-th case of the run, read back from its
/// record.
fn recorded(
    exp: &Experiment,
    layout: &Layout,
    hash: &str,
    k: usize,
    i: usize,
) -> Result<FinishedCase> {
    let work = layout.work.as_ref().expect("a run's layout has records");
    let path = &work.variants[k].1[i];
    let (variant, case) = (&exp.variants[k].name, &exp.cases[layout.cases[i]].name);
    records::read_record(path, hash, variant, case)?.ok_or_else(|| {
        Error::Numerical(format!(
            "the record {} of the finished pair {variant} / {case} is gone or was replaced",
            path.display()
        ))
    })
}

/// Run `exp` as `options` say and write its outputs to `out`.
///
/// Nothing is learned, solved or written before every check passed: the experiment,
/// the data and the scenes, the output names and folder, every case of every variant
/// against the variant's grid, and with `--resume` the records of the pairs already
/// finished. Once every variant is learned, every case still to solve is set up on its
/// prior (events assembled, the arm's initial guess) before any is solved, and before
/// anything is written. Each pair's record is written the moment it is solved; once every
/// pair is finished, the outputs are written from the records, one pair at a time, over
/// those of an earlier run in `out` ([`Folder`]).
pub fn run_with(
    exp: &Experiment,
    out: &Path,
    options: &RunOptions,
    registry: &Registry,
) -> Result<RunOutcome> {
    let Checked {
        data,
        cases,
        layout,
        folder,
        inputs,
        demos,
        bodies,
    } = check(exp, out, options.shard, registry)?;
    let hash = config_hash(&exp.resolved);
    let earlier = resumed(exp, &layout, options.resume, &hash)?;
    let todo = earlier.iter().flatten().filter(|&&d| !d).count();
    if options.resume {
        eprintln!(
            "clamp run: resuming: {} of {} pairs finished earlier",
            earlier.iter().map(Vec::len).sum::<usize>() - todo,
            earlier.iter().map(Vec::len).sum::<usize>()
        );
    }
    let work = layout.work.as_ref().expect("a run's layout has records");
    let begin = || {
        folder.begin(&layout)?;
        write_atomic(&work.config, exp.resolved.as_bytes())
    };
    let progress = Progress::new(exp.variants.len() + todo);
    let w = Work {
        exp,
        data: &data,
        bodies: &bodies,
        cases: &cases,
        registry,
        records: work,
        hash: &hash,
        keep_results: options.keep_results,
    };
    let done = learn_and_reproduce(&w, demos, &earlier, begin, &progress);
    progress.finish();
    let variants = done?;
    let pair = |k: usize, i: usize| recorded(exp, &layout, &hash, k, i);
    let mut summary = None;
    folder.finish(&layout, &inputs, || {
        summary = Some(write_outputs(
            &layout,
            &exp.resolved,
            (&exp.name, options.shard.map(|s| (s.index, s.count))),
            &variants,
            &mut |k, i| pair(k, i),
        )?);
        match &layout.plots {
            Some(files) => {
                let finished = (0..variants.len())
                    .map(|k| (0..cases.len()).map(|i| pair(k, i)).collect())
                    .collect::<Result<Vec<Vec<FinishedCase>>>>()?;
                let drawn: Vec<Drawn<'_>> = variants
                    .iter()
                    .zip(&finished)
                    .map(|(v, f)| Drawn::of(v, f))
                    .collect();
                let scenes: Vec<(&str, &Scene)> = cases
                    .iter()
                    .map(|pc| (pc.case.name.as_str(), pc.scene.as_ref()))
                    .collect();
                write_figures(files, &exp.name, &data, &drawn, &scenes)
            }
            None => Ok(()),
        }
    })?;
    let metrics = match options.keep_results {
        true => Some(parse_json(
            &read_text(&layout.metrics)?,
            &layout.metrics.display().to_string(),
        )?),
        false => None,
    };
    let summary = summary.expect("written");
    Ok(RunOutcome {
        variants,
        metrics,
        summary,
    })
}

/// What the work of a run needs: the experiment, its data, every variant's body, the
/// cases of this run, the registry, and where the records of finished pairs go.
struct Work<'w, 'e> {
    exp: &'e Experiment,
    data: &'w Data,
    bodies: &'w [ReproductionBody],
    cases: &'w [PreparedCase<'e>],
    registry: &'w Registry,
    /// Where each finished pair's record goes.
    records: &'w WorkFiles,
    /// The hash of the resolved configuration, in every record.
    hash: &'w str,
    /// Keep each solved case's outcome for the caller.
    keep_results: bool,
}

/// Learn every variant, set every case still to solve up on its prior, call `begin`
/// (the first write to the output folder), then solve those cases, writing each one's
/// record as it finishes; the pairs `earlier` marks finished (per variant, per case of
/// the run) are skipped. Returns the variants, with the cases this run solved when the
/// caller keeps them (each pair is otherwise dropped once its record is written).
fn learn_and_reproduce(
    w: &Work<'_, '_>,
    demos: Vec<Vec<Trajectory>>,
    earlier: &[Vec<bool>],
    begin: impl FnOnce() -> Result<()>,
    progress: &Progress,
) -> Result<Vec<VariantOutcome>> {
    let (exp, data, cases, registry) = (w.exp, w.data, w.cases, w.registry);
    let learned = in_order(
        exp.variants
            .par_iter()
            .zip(demos)
            .map(|(v, d)| {
                let l = learn(data, v, d, registry)?;
                progress.step(&format!(
                    "{}: learned ({} demos)",
                    v.name,
                    l.trajectories.len()
                ));
                Ok(l)
            })
            .collect(),
    )?;
    let pairs: Vec<(usize, usize)> = (0..exp.variants.len())
        .flat_map(|k| (0..cases.len()).map(move |i| (k, i)))
        .filter(|&(k, i)| !earlier[k][i])
        .collect();
    let prior = |k: usize| learned[k].priors.last().expect("at least one prior");
    in_order(
        pairs
            .par_iter()
            .map(|&(k, i)| {
                let v = &exp.variants[k];
                setup(exp, data, v, &w.bodies[k], prior(k), &cases[i], registry).map(drop)
            })
            .collect(),
    )?;
    begin()?;
    let solved = in_order(
        pairs
            .par_iter()
            .map(|&(k, i)| {
                let (v, pc) = (&exp.variants[k], &cases[i]);
                let c = reproduce(exp, data, v, &w.bodies[k], prior(k), pc, registry)?;
                let done = FinishedCase::solved(pc.index, &c);
                let path = &w.records.variants[k].1[i];
                records::write_record(path, w.hash, &v.name, &pc.case.name, &done)?;
                progress.step(&format!("{}: case {}", v.name, pc.case.name));
                Ok(w.keep_results.then_some(c))
            })
            .collect(),
    )?;
    let mut outcomes: Vec<Vec<CaseOutcome>> = vec![Vec::new(); exp.variants.len()];
    for (&(k, _), c) in pairs.iter().zip(solved) {
        outcomes[k].extend(c);
    }
    let variants = exp
        .variants
        .iter()
        .zip(learned)
        .zip(w.bodies)
        .zip(outcomes)
        .map(|(((v, l), body), cases)| VariantOutcome {
            name: v.name.clone(),
            robot: body.robot().map(|r| r.arm.robot().clone()),
            prior_metrics: all_prior_metrics(&l.priors, l.trajectories.len()),
            trajectories: l.trajectories,
            weights: l.weights,
            priors: l.priors,
            report: l.report,
            cases,
        })
        .collect();
    Ok(variants)
}
