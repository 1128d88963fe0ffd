//! Every path a run writes, computed once from the experiment and the data, before any
//! work: the check that no two outputs share a file (after names are made file-system
//! safe, ignoring case), that no name is empty and that no file name grows beyond what
//! file systems accept ([`NAME_MAX`]) uses the same [`Layout`] the writers write to, so
//! the check and the files cannot disagree.
//!
//! ```text
//! OUT/
//!   .clamp-run.json   the marker: this folder is a clamp run's, and the files it wrote
//!   config.toml  metrics.json  summary.md
//!   <variant>/   prior.json, prior_after_NN.json (incremental), weights.csv,
//!                <case>.csv, <case>_ee.csv (whole arm)
//!   plots/       demos[_roomN], priors, reproduction_<case>, arm_<variant>_<case>,
//!                joints_<variant>_<case>, incremental_<variant>, weights_<variant>
//!                (each .svg and .png)
//! ```

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::config::Experiment;
use super::outputs::slug;
use crate::api::registry::Registry;
use crate::api::{Error, InputKind, Location, Result};

/// The longest file name, in bytes, that the common file systems accept (`NAME_MAX`).
pub const NAME_MAX: usize = 255;

/// The file that marks a folder as the output of `clamp run` (or `clamp merge`) and lists
/// the files it wrote, so that a rerun removes exactly those.
pub const MARKER: &str = ".clamp-run.json";

/// The files of one case of one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseFiles {
    /// The reproduced trajectory (joint space for a whole arm).
    pub trajectory: PathBuf,
    /// The end-effector path of a whole-arm reproduction.
    pub end_effector: Option<PathBuf>,
}

/// The files of one variant.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantFiles {
    /// Its folder.
    pub dir: PathBuf,
    /// The final prior.
    pub prior: PathBuf,
    /// The prior after each update (incremental learners with more than one demo).
    pub priors_after: Vec<PathBuf>,
    /// The weight of every state.
    pub weights: PathBuf,
    /// Per case of the run, in case order.
    pub cases: Vec<CaseFiles>,
}

/// The figure stems of one variant (each written as `<stem>.svg` and `<stem>.png`).
#[derive(Debug, Clone, PartialEq)]
pub struct VariantPlots {
    /// Per case of the run: the arm along the path and the joints over time (whole arm).
    pub arm: Vec<Option<(PathBuf, PathBuf)>>,
    /// The prior after each update (incremental learners with more than one demo).
    pub incremental: Option<PathBuf>,
    /// The weights along each demonstration.
    pub weights: PathBuf,
}

/// The figure stems of a run (each written as `<stem>.svg` and `<stem>.png`).
#[derive(Debug, Clone, PartialEq)]
pub struct PlotFiles {
    /// The `plots` folder.
    pub dir: PathBuf,
    /// The demonstrations, one figure per room they were recorded in.
    pub demos: Vec<PathBuf>,
    /// The priors of the variants side by side.
    pub priors: PathBuf,
    /// One per case of the run, in case order.
    pub reproductions: Vec<PathBuf>,
    /// Per variant.
    pub variants: Vec<VariantPlots>,
}

/// The records of a run's finished pairs ([`WORK_DIR`](super::records::WORK_DIR)).
#[derive(Debug, Clone, PartialEq)]
pub struct WorkFiles {
    /// The folder of the records.
    pub dir: PathBuf,
    /// The resolved configuration of the run that writes the records.
    pub config: PathBuf,
    /// Per variant, its folder and the record of each case of the run, in case order.
    pub variants: Vec<(PathBuf, Vec<PathBuf>)>,
}

/// What the layout needs of the data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Facts {
    /// Number of demonstrations.
    pub demos: usize,
    /// Number of rooms they were recorded in.
    pub rooms: usize,
}

/// Every path a run writes.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The output folder.
    pub root: PathBuf,
    /// `metrics.json`.
    pub metrics: PathBuf,
    /// `summary.md`.
    pub summary: PathBuf,
    /// `config.toml`, the resolved configuration.
    pub config: PathBuf,
    /// The marker ([`MARKER`]).
    pub marker: PathBuf,
    /// Indices (0-based) of the experiment's cases this run reproduces.
    pub cases: Vec<usize>,
    /// Per variant, in experiment order.
    pub variants: Vec<VariantFiles>,
    /// The figures, when the experiment writes plots.
    pub plots: Option<PlotFiles>,
    /// The records of finished pairs, for a run ([`Layout::with_work`]); `None` for a
    /// merge.
    pub work: Option<WorkFiles>,
}

/// Who makes a path: the run itself, a variant, a case, or a case of a variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Owner {
    Run,
    Variant(usize),
    Case(usize),
    Pair(usize, usize),
}

/// One path of the layout, for the checks.
struct Entry {
    path: PathBuf,
    owner: Owner,
    what: &'static str,
    folder: bool,
}

fn svg_png(stem: &Path) -> [PathBuf; 2] {
    let with = |ext: &str| {
        let mut s = stem.as_os_str().to_owned();
        s.push(format!(".{ext}"));
        PathBuf::from(s)
    };
    [with("svg"), with("png")]
}

impl Layout {
    /// The layout of a run of `exp` reproducing the cases `cases` (0-based indices) into
    /// `root`, checked: every variant and case name non-empty once made file-system safe,
    /// no two outputs on one path (compared ignoring case), no file name longer than
    /// [`NAME_MAX`] bytes. Errors are bad input naming the experiment file, the field and
    /// the path.
    pub fn new(
        exp: &Experiment,
        facts: &Facts,
        cases: &[usize],
        root: &Path,
        registry: &Registry,
    ) -> Result<Layout> {
        check_names(exp)?;
        let mut variants = Vec::new();
        let mut plot_variants = Vec::new();
        for v in &exp.variants {
            let incremental = registry
                .learner(&v.choices.learner)?
                .incremental()
                .is_some();
            let updates = if incremental && facts.demos > 1 {
                facts.demos
            } else {
                0
            };
            let vs = slug(&v.name);
            let dir = root.join(&vs);
            let arm = v.whole_arm();
            let case_files = cases
                .iter()
                .map(|&c| {
                    let cs = slug(&exp.cases[c].name);
                    CaseFiles {
                        trajectory: dir.join(format!("{cs}.csv")),
                        end_effector: arm.then(|| dir.join(format!("{cs}_ee.csv"))),
                    }
                })
                .collect();
            variants.push(VariantFiles {
                prior: dir.join("prior.json"),
                priors_after: (1..=updates)
                    .map(|k| dir.join(format!("prior_after_{k:02}.json")))
                    .collect(),
                weights: dir.join("weights.csv"),
                cases: case_files,
                dir,
            });
            let plots = root.join("plots");
            plot_variants.push(VariantPlots {
                arm: cases
                    .iter()
                    .map(|&c| {
                        let stem = format!("{vs}_{}", slug(&exp.cases[c].name));
                        arm.then(|| {
                            (
                                plots.join(format!("arm_{stem}")),
                                plots.join(format!("joints_{stem}")),
                            )
                        })
                    })
                    .collect(),
                incremental: (updates > 0).then(|| plots.join(format!("incremental_{vs}"))),
                weights: plots.join(format!("weights_{vs}")),
            });
        }
        let plots = exp.outputs.plots.then(|| {
            let dir = root.join("plots");
            PlotFiles {
                demos: if facts.rooms <= 1 {
                    vec![dir.join("demos")]
                } else {
                    (1..=facts.rooms)
                        .map(|r| dir.join(format!("demos_room{r}")))
                        .collect()
                },
                priors: dir.join("priors"),
                reproductions: cases
                    .iter()
                    .map(|&c| dir.join(format!("reproduction_{}", slug(&exp.cases[c].name))))
                    .collect(),
                variants: plot_variants,
                dir,
            }
        });
        let layout = Layout {
            root: root.to_path_buf(),
            metrics: root.join("metrics.json"),
            summary: root.join("summary.md"),
            config: root.join("config.toml"),
            marker: root.join(MARKER),
            cases: cases.to_vec(),
            variants,
            plots,
            work: None,
        };
        layout.check(exp)?;
        Ok(layout)
    }

    /// The layout with the records of its finished pairs (a run's; module
    /// [`records`](super::records)): `<WORK_DIR>/<variant>/<case>.json`.
    pub fn with_work(mut self, exp: &Experiment) -> Layout {
        let dir = self.root.join(super::records::WORK_DIR);
        let variants = exp
            .variants
            .iter()
            .map(|v| {
                let vd = dir.join(slug(&v.name));
                let records = self
                    .cases
                    .iter()
                    .map(|&c| vd.join(format!("{}.json", slug(&exp.cases[c].name))))
                    .collect();
                (vd, records)
            })
            .collect();
        self.work = Some(WorkFiles {
            config: dir.join("config.toml"),
            dir,
            variants,
        });
        self
    }

    /// Every path with its owner, the run's own first (so that a collision blames the
    /// name that came later).
    fn entries(&self) -> Vec<Entry> {
        let mut e = Vec::new();
        let mut add = |path: &Path, owner: Owner, what: &'static str, folder: bool| {
            e.push(Entry {
                path: path.to_path_buf(),
                owner,
                what,
                folder,
            })
        };
        add(&self.metrics, Owner::Run, "the run's metrics", false);
        add(&self.summary, Owner::Run, "the run's summary", false);
        add(
            &self.config,
            Owner::Run,
            "the run's resolved configuration",
            false,
        );
        add(&self.marker, Owner::Run, "the run's list of outputs", false);
        // The plots folder is reserved even when no plots are written.
        add(
            &self.root.join("plots"),
            Owner::Run,
            "the plots folder",
            true,
        );
        if let Some(p) = &self.plots {
            for stem in p.demos.iter().chain([&p.priors]) {
                for f in svg_png(stem) {
                    add(&f, Owner::Run, "a figure of the run", false);
                }
            }
        }
        for (k, v) in self.variants.iter().enumerate() {
            let o = Owner::Variant(k);
            add(&v.dir, o, "its folder", true);
            add(&v.prior, o, "its prior", false);
            for p in &v.priors_after {
                add(p, o, "its prior after an update", false);
            }
            add(&v.weights, o, "its weights", false);
            if let Some(p) = &self.plots {
                let vp = &p.variants[k];
                for stem in vp.incremental.iter().chain([&vp.weights]) {
                    for f in svg_png(stem) {
                        add(&f, o, "its figure", false);
                    }
                }
            }
        }
        if let Some(w) = &self.work {
            add(&w.config, Owner::Run, "the records' configuration", false);
            for (k, (_, records)) in w.variants.iter().enumerate() {
                for (r, &c) in records.iter().zip(&self.cases) {
                    add(r, Owner::Pair(k, c), "its record", false);
                }
            }
        }
        for (i, &c) in self.cases.iter().enumerate() {
            if let Some(p) = &self.plots {
                for f in svg_png(&p.reproductions[i]) {
                    add(&f, Owner::Case(c), "its reproduction figure", false);
                }
            }
            for (k, v) in self.variants.iter().enumerate() {
                let o = Owner::Pair(k, c);
                let cf = &v.cases[i];
                add(&cf.trajectory, o, "its trajectory", false);
                if let Some(ee) = &cf.end_effector {
                    add(ee, o, "its end-effector path", false);
                }
                if let Some((arm, joints)) = self
                    .plots
                    .as_ref()
                    .and_then(|p| p.variants[k].arm[i].as_ref())
                {
                    for f in svg_png(arm).into_iter().chain(svg_png(joints)) {
                        add(&f, o, "its arm figure", false);
                    }
                }
            }
        }
        e
    }

    /// Refuse two outputs on one path and file names beyond [`NAME_MAX`].
    fn check(&self, exp: &Experiment) -> Result<()> {
        let mut seen: HashMap<String, (Owner, &'static str)> = HashMap::new();
        for e in self.entries() {
            let rel = e.path.strip_prefix(&self.root).unwrap_or(&e.path);
            if let Some(long) = rel.iter().find(|c| c.as_encoded_bytes().len() > NAME_MAX) {
                let n = long.as_encoded_bytes().len();
                return Err(blame(
                    exp,
                    e.owner,
                    format!(
                        "{} would write `{}`, whose file name `{}` has {n} bytes; file \
                         systems accept at most {NAME_MAX}: shorten the name by at least {} \
                         bytes",
                        describe(exp, e.owner),
                        e.path.display(),
                        long.to_string_lossy(),
                        n - NAME_MAX
                    ),
                ));
            }
            let key = rel.to_string_lossy().to_lowercase();
            if let Some((other, what)) = seen.get(&key) {
                return Err(blame(
                    exp,
                    e.owner,
                    format!(
                        "{} would write {} to `{}`, where {} writes {what}; names become \
                         file names with every character other than A-Z, a-z, 0-9, `-` and \
                         `_` replaced by `_`, compared ignoring case: expected names that \
                         stay apart",
                        describe(exp, e.owner),
                        e.what,
                        e.path.display(),
                        describe(exp, *other),
                    ),
                ));
            }
            seen.insert(key, (e.owner, e.what));
        }
        Ok(())
    }

    /// Every file of the layout (figures as their `.svg` and `.png`), the marker
    /// included.
    pub fn files(&self) -> Vec<PathBuf> {
        self.entries()
            .into_iter()
            .filter(|e| !e.folder)
            .map(|e| e.path)
            .collect()
    }

    /// Every folder of the layout below the root: the variants' folders and `plots` (when
    /// plots are written), parents before children.
    pub fn folders(&self) -> Vec<PathBuf> {
        let mut f: Vec<PathBuf> = self.variants.iter().map(|v| v.dir.clone()).collect();
        if let Some(p) = &self.plots {
            f.push(p.dir.clone());
        }
        if let Some(w) = &self.work {
            f.push(w.dir.clone());
            f.extend(w.variants.iter().map(|(d, _)| d.clone()));
        }
        f
    }
}

/// Refuse a variant or case name that is empty once made file-system safe.
fn check_names(exp: &Experiment) -> Result<()> {
    let empty = |field: String, who: String| {
        Error::input(
            exp.origin.clone(),
            Location::Field(field),
            InputKind::InvalidValue,
            format!(
                "{who} has an empty name, which would write into the output folder itself; \
                 expected at least one character"
            ),
        )
    };
    for v in &exp.variants {
        if slug(&v.name).is_empty() {
            return Err(empty(v.field("name"), v.label()));
        }
    }
    for c in &exp.cases {
        if slug(&c.name).is_empty() {
            return Err(empty(format!("{}.name", c.field), c.field.clone()));
        }
    }
    Ok(())
}

fn case_label(exp: &Experiment, c: usize) -> String {
    format!("{} `{}`", exp.cases[c].field, exp.cases[c].name)
}

fn describe(exp: &Experiment, owner: Owner) -> String {
    match owner {
        Owner::Run => "clamp run itself".into(),
        Owner::Variant(k) => exp.variants[k].label(),
        Owner::Case(c) => case_label(exp, c),
        Owner::Pair(k, c) => format!("{} of {}", case_label(exp, c), exp.variants[k].label()),
    }
}

/// A bad-input error at the name field of `owner`.
fn blame(exp: &Experiment, owner: Owner, msg: String) -> Error {
    let field = match owner {
        Owner::Variant(k) => exp.variants[k].field("name"),
        Owner::Case(c) | Owner::Pair(_, c) => format!("{}.name", exp.cases[c].field),
        Owner::Run => "name".into(),
    };
    Error::input(
        exp.origin.clone(),
        Location::Field(field),
        InputKind::InvalidValue,
        msg,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXP: &str = r#"
name = "layout"
[data]
scenario = "reaching"
demos = 2
[[case]]
name = "a b"
[[case]]
name = "c"
[[variant]]
name = "w"
[[variant]]
name = "arm"
body = "jaco2"
[[variant]]
name = "inc"
learner = "incremental"
"#;

    fn layout(text: &str, cases: &[usize]) -> Result<Layout> {
        let registry = crate::registry().unwrap();
        let exp = Experiment::parse(text, "exp.toml", Path::new("."), registry).unwrap();
        let facts = Facts { demos: 2, rooms: 1 };
        Layout::new(&exp, &facts, cases, Path::new("out"), registry)
    }

    #[test]
    fn every_output_has_one_path() {
        let l = layout(EXP, &[0, 1]).unwrap();
        let files = l.files();
        let mut unique = files.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), files.len());
        for f in [
            "out/w/a_b.csv",
            "out/arm/c_ee.csv",
            "out/inc/prior_after_02.json",
        ] {
            assert!(files.contains(&PathBuf::from(f)), "{f}: {files:?}");
        }
        for f in [
            "out/plots/arm_arm_c.png",
            "out/plots/incremental_inc.svg",
            "out/.clamp-run.json",
        ] {
            assert!(files.contains(&PathBuf::from(f)), "{f}");
        }
        assert!(!files.iter().any(|f| f.ends_with("w/a_b_ee.csv")));
        assert_eq!(l.folders().len(), 4);
        // A shard's layout holds its cases only.
        let one = layout(EXP, &[1]).unwrap();
        assert_eq!(one.variants[0].cases.len(), 1);
        assert_eq!(
            one.variants[0].cases[0].trajectory,
            PathBuf::from("out/w/c.csv")
        );
    }

    #[test]
    fn collisions_blame_the_later_name() {
        let text = EXP.replace("name = \"c\"", "name = \"A_B\"");
        let e = layout(&text, &[0, 1]).unwrap_err().to_string();
        assert!(e.starts_with("exp.toml: field `case[2].name`"), "{e}");
        assert!(e.contains("case[1] `a b`"), "{e}");
        let text = EXP.replace("name = \"inc\"", "name = \"plots\"");
        let e = layout(&text, &[]).unwrap_err().to_string();
        assert!(
            e.contains("`variant[3].name`") && e.contains("plots folder"),
            "{e}"
        );
    }
}
