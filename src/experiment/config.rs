//! The experiment file: what data, how to learn, where to reproduce, and `[[variant]]`
//! tables that override any of the learning and reproduction choices.
//!
//! ```toml
//! name = "reaching"
//! [data]
//! scenario = "reaching"            # built-in (reaching | placing), or manifest / files
//! seed = 1
//! demos = 8
//! [preprocess]
//! align = "dtw"
//! velocity = "spline"
//! steps = 100
//! learner = "batch"
//! weight = { name = "obstacle-hinge", epsilon = 0.3, sigma = 0.01 }
//! solver = "gauss-newton"
//! coarse = "auto"                  # a coarser grid first: auto | off | a stride
//! verdict = { max_event_sigmas = 3 } # thresholds of the verdict (keys of Thresholds)
//! refine = { passes = 3 }           # checks added where the path tunnels (RefineParams)
//! events = ["collision-hinge:epsilon=0.05,sigma=0.05"]
//! [[case]]
//! name = "displaced"
//! scene = "room_displaced"          # a scene of the data, or a TOML path
//! start = [0.4, -0.1, 0.2]
//! [[variant]]
//! name = "unweighted"
//! weight = "uniform"
//! ```

use std::path::{Path, PathBuf};

use crate::api::io::{deny_unknown, parse_toml, read_text, string, table};
use crate::api::registry::{PluginSpec, Registry};
use crate::api::{Error, InputKind, Location, Result};
use crate::prior::Preprocessing;
use crate::reproduction::Checks;
use crate::solvers::problem::coarse::Coarsening;

/// Keys accepted at the top of an experiment file.
pub const TOP_KEYS: &[&str] = &[
    "name",
    "data",
    "preprocess",
    "learner",
    "weight",
    "solver",
    "coarse",
    "verdict",
    "refine",
    "events",
    "body",
    "case",
    "outputs",
    "variant",
    "sweep",
    "case_grid",
];

/// Keys a `[[variant]]` may override (besides its `name`).
pub const VARIANT_KEYS: &[&str] = &[
    "preprocess",
    "learner",
    "weight",
    "solver",
    "coarse",
    "verdict",
    "refine",
    "events",
    "body",
];

/// Where an experiment's demonstrations come from.
#[derive(Debug, Clone, PartialEq)]
pub enum DataSource {
    /// A built-in scenario.
    Scenario {
        /// `reaching` or `placing`.
        name: String,
        /// Random seed.
        seed: u64,
        /// Number of demonstrations (placing: recorded with the obstacle; as many without).
        demos: Option<usize>,
    },
    /// A manifest as written by `clamp synth` (`[[demo]] file, scene`).
    Manifest(PathBuf),
    /// Demo files all recorded in one scene (`None`: a room without obstacles).
    Files {
        /// Demonstration CSVs, in recording order.
        files: Vec<PathBuf>,
        /// The scene they were recorded in.
        scene: Option<PathBuf>,
    },
}

/// A choice of learning and reproduction plugins: the part a variant may override.
#[derive(Debug, Clone, PartialEq)]
pub struct Choices {
    /// Preprocessing options (the `[preprocess]` table as given).
    pub preprocess: toml::Table,
    /// The learner.
    pub learner: PluginSpec,
    /// The weighting function.
    pub weight: PluginSpec,
    /// The MAP solver.
    pub solver: PluginSpec,
    /// Whether the solver runs on a coarser grid first (`coarse = "auto"`, the default,
    /// `"off"`, or a stride). Task space; a robot body's whole-arm reproduction is
    /// solved directly.
    pub coarse: Coarsening,
    /// The no-tunnelling refinement and the verdict's thresholds (`refine = { passes,
    /// below, tolerance }`, `verdict = { min_clearance, max_event_sigmas, ... }`; keys
    /// given override the defaults).
    pub checks: Checks,
    /// Events applied in every case (besides each case's start, goal and via-points).
    pub events: Vec<PluginSpec>,
    /// The body: `point` (task space; parameter `radius`, m), a robot (`jaco2`, or
    /// `{ name = "urdf", path = "robot.urdf", ... }`: whole-arm reproduction; its file
    /// paths joined to the experiment's folder when parsed), or a registered body plugin.
    pub body: PluginSpec,
}

/// One reproduction case: a room and its start, goal and via-points.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Name (unique).
    pub name: String,
    /// How errors name it: `case[2]` for a `[[case]]` table, `case_grid[1][7]` for the
    /// 7th case of a `[[case_grid]]`.
    pub field: String,
    /// A scene of the data by name, or a scene TOML file; `None`: no obstacles.
    pub scene: Option<String>,
    /// Start position; default the prior's mean start.
    pub start: Option<Vec<f64>>,
    /// Goal position; default the prior's mean end.
    pub goal: Option<Vec<f64>>,
    /// Via-points `(t, position)`.
    pub via: Vec<(f64, Vec<f64>)>,
    /// Extra events of this case.
    pub events: Vec<PluginSpec>,
}

/// A named variant: the base choices with its overrides applied.
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    /// Name (unique).
    pub name: String,
    /// 1-based index of its `[[variant]]` table; `None` for the base variant of a file
    /// without `[[variant]]` tables.
    pub index: Option<usize>,
    /// Its choices.
    pub choices: Choices,
}

impl Variant {
    /// The field `key` of this variant in its experiment file, for errors:
    /// `variant[2].key`, or `key` for the base variant.
    pub fn field(&self, key: &str) -> String {
        match self.index {
            Some(k) => format!("variant[{k}].{key}"),
            None => key.to_string(),
        }
    }

    /// How errors name the variant: `variant[2] \`name\``, or `the base variant`.
    pub fn label(&self) -> String {
        match self.index {
            Some(k) => format!("variant[{k}] `{}`", self.name),
            None => "the base variant".to_string(),
        }
    }

    /// Whether the variant reproduces with a whole arm (a robot body: `body = "jaco2"`,
    /// `body = { name = "urdf", path = ... }`): joint-space trajectories, an end-effector
    /// path beside each, and the arm's figures.
    pub fn whole_arm(&self) -> bool {
        crate::body::is_robot(&self.choices.body.name)
    }
}

/// What to write besides priors, trajectories, metrics and the summary.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// Write plots (SVG and PNG).
    pub plots: bool,
}

/// A parsed, checked experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct Experiment {
    /// Name.
    pub name: String,
    /// The file it was read from, or a label for the built-in experiment.
    pub origin: String,
    /// The folder relative paths of cases are resolved from.
    pub base: PathBuf,
    /// The data.
    pub data: DataSource,
    /// Variants (at least one: the base choices under the name `base` when the file has
    /// no `[[variant]]`).
    pub variants: Vec<Variant>,
    /// Cases.
    pub cases: Vec<Case>,
    /// Outputs.
    pub outputs: Outputs,
    /// The resolved configuration as TOML text, every parameter spelled out (written
    /// beside the outputs as `config.toml`).
    pub resolved: String,
}

mod choices;
mod grid;
mod sections;
mod sweep;
mod variants;

use sections::{cases, data_source, unique};

/// Every combination of one index per axis, for axes of `sizes` entries, the last axis
/// varying fastest (a sweep's points, a grid's lattice). No axes: one empty combination.
pub(crate) fn index_product(sizes: &[usize]) -> Vec<Vec<usize>> {
    let mut points = vec![Vec::new()];
    for &n in sizes {
        points = points
            .into_iter()
            .flat_map(|p: Vec<usize>| {
                (0..n).map(move |i| {
                    let mut q = p.clone();
                    q.push(i);
                    q
                })
            })
            .collect();
    }
    points
}

/// A bad-input error at `field` of an experiment file.
pub(crate) fn err(origin: &str, field: &str, kind: InputKind, msg: impl Into<String>) -> Error {
    Error::input(origin, Location::Field(field.to_string()), kind, msg)
}

impl Experiment {
    /// Parse an experiment from TOML `text`; `origin` names it in errors and `base` is the
    /// folder relative paths start from. Checks every key, plugin and parameter.
    pub fn parse(text: &str, origin: &str, base: &Path, registry: &Registry) -> Result<Experiment> {
        let t = parse_toml(text, origin)?;
        deny_unknown(&t, TOP_KEYS, origin, "")?;
        let name = match t.get("name") {
            Some(v) => string(v, origin, "name")?,
            None => Path::new(origin)
                .file_stem()
                .map_or("experiment".into(), |s| s.to_string_lossy().into_owned()),
        };
        let data = match t.get("data") {
            Some(v) => data_source(table(v, origin, "data")?, origin, base)?,
            None => {
                return Err(err(
                    origin,
                    "data",
                    InputKind::MissingField,
                    "expected a [data] table",
                ))
            }
        };
        let mut base_choices = Choices::defaults(origin);
        base_choices.apply(&t, origin, "")?;
        base_choices.body = crate::body::with_paths_from(&base_choices.body, base);
        let variants = variants::variants(&t, origin, base, &base_choices)?;
        for v in &variants {
            v.choices.check(registry)?;
        }
        unique(variants.iter().map(|v| v.name.as_str()), origin, "variant")?;
        let cases = cases(&t, origin)?;
        unique(cases.iter().map(|c| c.name.as_str()), origin, "case")?;
        for c in &cases {
            for e in &c.events {
                registry.likelihood(e)?;
            }
        }
        let outputs = match t.get("outputs") {
            None => Outputs { plots: true },
            Some(v) => {
                let o = table(v, origin, "outputs")?;
                deny_unknown(o, &["plots"], origin, "outputs")?;
                Outputs {
                    plots: match o.get("plots") {
                        None => true,
                        Some(toml::Value::Boolean(b)) => *b,
                        Some(v) => {
                            return Err(err(
                                origin,
                                "outputs.plots",
                                InputKind::WrongType,
                                format!("found `{v}`, expected true or false"),
                            ))
                        }
                    },
                }
            }
        };
        let mut exp = Experiment {
            name,
            origin: origin.to_string(),
            base: base.to_path_buf(),
            data,
            variants,
            cases,
            outputs,
            resolved: String::new(),
        };
        exp.resolved = super::resolved::resolved_toml(&exp, registry)?;
        Ok(exp)
    }

    /// Read an experiment file.
    pub fn read(path: &Path, registry: &Registry) -> Result<Experiment> {
        let origin = path.display().to_string();
        let base = path.parent().unwrap_or(Path::new("."));
        Experiment::parse(&read_text(path)?, &origin, base, registry)
    }
}

/// Preprocessing options from a `[preprocess]` table.
pub fn preprocessing(t: &toml::Table, origin: &str) -> Result<Preprocessing> {
    toml::Value::Table(t.clone())
        .try_into()
        .map_err(|e: toml::de::Error| {
            err(
                origin,
                "preprocess",
                InputKind::InvalidValue,
                e.message().to_string(),
            )
        })
}
