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

use crate::api::io::{parse_toml, read_text};
use crate::api::registry::{PluginKind, PluginSpec, Registry};
use crate::api::{Error, InputKind, Location, Result};

/// Keys accepted at the top of an experiment file.
pub const TOP_KEYS: &[&str] = &[
    "name",
    "data",
    "preprocess",
    "learner",
    "weight",
    "solver",
    "events",
    "body",
    "case",
    "outputs",
    "variant",
];

/// Keys a `[[variant]]` may override (besides its `name`).
pub const VARIANT_KEYS: &[&str] = &[
    "preprocess",
    "learner",
    "weight",
    "solver",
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
    /// Events applied in every case (besides each case's start, goal and via-points).
    pub events: Vec<PluginSpec>,
    /// The body: `point` (task space; parameter `radius`, m) or a registered body plugin.
    pub body: PluginSpec,
}

/// One reproduction case: a room and its start, goal and via-points.
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Name (unique).
    pub name: String,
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
    /// Its choices.
    pub choices: Choices,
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

pub(crate) fn err(origin: &str, field: &str, kind: InputKind, msg: impl Into<String>) -> Error {
    Error::input(origin, Location::Field(field.to_string()), kind, msg)
}

fn deny_unknown(t: &toml::Table, accepted: &[&str], origin: &str, prefix: &str) -> Result<()> {
    for k in t.keys() {
        if !accepted.contains(&k.as_str()) {
            let field = if prefix.is_empty() {
                k.clone()
            } else {
                format!("{prefix}.{k}")
            };
            return Err(err(
                origin,
                &field,
                InputKind::UnknownField,
                format!("unknown key `{k}`; accepted: {}", accepted.join(", ")),
            ));
        }
    }
    Ok(())
}

fn string(v: &toml::Value, origin: &str, field: &str) -> Result<String> {
    v.as_str().map(str::to_string).ok_or_else(|| {
        err(
            origin,
            field,
            InputKind::WrongType,
            format!("found `{v}`, expected a string"),
        )
    })
}

fn table<'a>(v: &'a toml::Value, origin: &str, field: &str) -> Result<&'a toml::Table> {
    v.as_table().ok_or_else(|| {
        err(
            origin,
            field,
            InputKind::WrongType,
            format!("found `{v}`, expected a table"),
        )
    })
}

fn floats(v: &toml::Value, origin: &str, field: &str) -> Result<Vec<f64>> {
    let bad = || {
        err(
            origin,
            field,
            InputKind::WrongType,
            format!("found `{v}`, expected a list of numbers"),
        )
    };
    v.as_array()
        .ok_or_else(bad)?
        .iter()
        .map(|x| match x {
            toml::Value::Float(f) if f.is_finite() => Ok(*f),
            toml::Value::Integer(i) => Ok(*i as f64),
            _ => Err(bad()),
        })
        .collect()
}

fn plugin(v: &toml::Value, origin: &str, field: &str) -> Result<PluginSpec> {
    PluginSpec::from_toml(v, origin, field)
}

fn plugins(v: &toml::Value, origin: &str, field: &str) -> Result<Vec<PluginSpec>> {
    let arr = v.as_array().ok_or_else(|| {
        err(
            origin,
            field,
            InputKind::WrongType,
            "expected a list of plugins",
        )
    })?;
    arr.iter()
        .enumerate()
        .map(|(k, e)| plugin(e, origin, &format!("{field}[{k}]")))
        .collect()
}

/// Override `base` with `over`: a plugin given with a `name` (or as a word) replaces the
/// base one; a table without `name` changes only the parameters it gives.
fn override_plugin(
    base: &PluginSpec,
    over: &toml::Value,
    origin: &str,
    field: &str,
) -> Result<PluginSpec> {
    match over {
        toml::Value::Table(t) if !t.contains_key("name") => {
            let mut s = base.clone();
            for (k, v) in t {
                s.table.insert(k.clone(), v.clone());
            }
            s.textual = base.textual && t.values().all(|v| v.is_str());
            s.origin = origin.to_string();
            s.prefix = field.to_string();
            Ok(s)
        }
        other => plugin(other, origin, field),
    }
}

impl Choices {
    fn defaults(origin: &str) -> Choices {
        let named = |n: &str, f: &str| {
            let mut s = PluginSpec::named(n, origin);
            s.prefix = f.to_string();
            s
        };
        Choices {
            preprocess: toml::Table::new(),
            learner: named("batch", "learner"),
            weight: named("obstacle-hinge", "weight"),
            solver: named("gauss-newton", "solver"),
            events: vec![named("collision-hinge", "events[0]")],
            body: named("point", "body"),
        }
    }

    /// Apply the keys of `t` (the top level or a variant) over these choices.
    fn apply(&mut self, t: &toml::Table, origin: &str, prefix: &str) -> Result<()> {
        let f = |k: &str| {
            if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            }
        };
        if let Some(v) = t.get("preprocess") {
            let p = table(v, origin, &f("preprocess"))?;
            deny_unknown(
                p,
                &["align", "velocity", "steps", "band"],
                origin,
                &f("preprocess"),
            )?;
            for (k, v) in p {
                self.preprocess.insert(k.clone(), v.clone());
            }
        }
        if let Some(v) = t.get("learner") {
            self.learner = override_plugin(&self.learner, v, origin, &f("learner"))?;
        }
        if let Some(v) = t.get("weight") {
            self.weight = override_plugin(&self.weight, v, origin, &f("weight"))?;
        }
        if let Some(v) = t.get("solver") {
            self.solver = override_plugin(&self.solver, v, origin, &f("solver"))?;
        }
        if let Some(v) = t.get("events") {
            self.events = plugins(v, origin, &f("events"))?;
        }
        if let Some(v) = t.get("body") {
            self.body = override_plugin(&self.body, v, origin, &f("body"))?;
        }
        Ok(())
    }

    /// Check every plugin choice against the registry (names, parameters, types) and build
    /// each once, so range errors also surface before any work starts.
    pub fn check(&self, registry: &Registry) -> Result<()> {
        registry.learner(&self.learner)?;
        registry.weight(&self.weight)?;
        registry.solver(&self.solver)?;
        for e in &self.events {
            registry.likelihood(e)?;
        }
        if self.body.name == "point" {
            super::body::point_radius(&self.body)?;
        } else {
            registry.check(PluginKind::Body, &self.body)?;
        }
        super::pipeline::preprocessing(&self.preprocess, &self.learner.origin)?;
        Ok(())
    }
}

fn data_source(t: &toml::Table, origin: &str, base: &Path) -> Result<DataSource> {
    deny_unknown(
        t,
        &["scenario", "seed", "demos", "manifest", "files", "scene"],
        origin,
        "data",
    )?;
    let seed = match t.get("seed") {
        None => 1,
        Some(toml::Value::Integer(i)) if *i >= 0 => *i as u64,
        Some(v) => {
            return Err(err(
                origin,
                "data.seed",
                InputKind::WrongType,
                format!("found `{v}`, expected a non-negative integer"),
            ))
        }
    };
    let demos = match t.get("demos") {
        None => None,
        Some(toml::Value::Integer(i)) if *i >= 1 => Some(*i as usize),
        Some(v) => {
            return Err(err(
                origin,
                "data.demos",
                InputKind::WrongType,
                format!("found `{v}`, expected a positive integer"),
            ))
        }
    };
    let path = |v: &toml::Value, field: &str| -> Result<PathBuf> {
        let p = base.join(string(v, origin, field)?);
        if p.exists() {
            Ok(p)
        } else {
            Err(err(
                origin,
                field,
                InputKind::Unreadable,
                format!("no file {}", p.display()),
            ))
        }
    };
    if let Some(s) = t.get("scenario") {
        let name = string(s, origin, "data.scenario")?;
        if !["reaching", "placing"].contains(&name.as_str()) {
            return Err(err(
                origin,
                "data.scenario",
                InputKind::InvalidValue,
                format!("`{name}`, expected reaching or placing"),
            ));
        }
        return Ok(DataSource::Scenario { name, seed, demos });
    }
    if let Some(m) = t.get("manifest") {
        return Ok(DataSource::Manifest(path(m, "data.manifest")?));
    }
    if let Some(f) = t.get("files") {
        let arr = f.as_array().ok_or_else(|| {
            err(
                origin,
                "data.files",
                InputKind::WrongType,
                "expected a list of CSV paths",
            )
        })?;
        let files = arr
            .iter()
            .enumerate()
            .map(|(k, v)| path(v, &format!("data.files[{k}]")))
            .collect::<Result<Vec<_>>>()?;
        if files.is_empty() {
            return Err(err(
                origin,
                "data.files",
                InputKind::TooFewRows,
                "expected at least one demonstration",
            ));
        }
        let scene = t.get("scene").map(|v| path(v, "data.scene")).transpose()?;
        return Ok(DataSource::Files { files, scene });
    }
    Err(err(
        origin,
        "data",
        InputKind::MissingField,
        "expected `scenario`, `manifest` or `files`",
    ))
}

fn case(t: &toml::Table, origin: &str, field: &str) -> Result<Case> {
    deny_unknown(
        t,
        &["name", "scene", "start", "goal", "via", "events"],
        origin,
        field,
    )?;
    let name = match t.get("name") {
        Some(v) => string(v, origin, &format!("{field}.name"))?,
        None => {
            return Err(err(
                origin,
                field,
                InputKind::MissingField,
                "a case needs a `name`",
            ))
        }
    };
    let mut via = Vec::new();
    if let Some(v) = t.get("via") {
        let arr = v.as_array().ok_or_else(|| {
            err(
                origin,
                &format!("{field}.via"),
                InputKind::WrongType,
                "expected a list of { t, position }",
            )
        })?;
        for (k, item) in arr.iter().enumerate() {
            let f = format!("{field}.via[{k}]");
            let it = table(item, origin, &f)?;
            deny_unknown(it, &["t", "position"], origin, &f)?;
            let t = it
                .get("t")
                .and_then(|x| x.as_float().or(x.as_integer().map(|i| i as f64)))
                .ok_or_else(|| {
                    err(
                        origin,
                        &format!("{f}.t"),
                        InputKind::MissingField,
                        "expected a time `t` (s)",
                    )
                })?;
            let p = it.get("position").ok_or_else(|| {
                err(
                    origin,
                    &format!("{f}.position"),
                    InputKind::MissingField,
                    "expected a `position`",
                )
            })?;
            via.push((t, floats(p, origin, &format!("{f}.position"))?));
        }
    }
    Ok(Case {
        name,
        scene: t
            .get("scene")
            .map(|v| string(v, origin, &format!("{field}.scene")))
            .transpose()?,
        start: t
            .get("start")
            .map(|v| floats(v, origin, &format!("{field}.start")))
            .transpose()?,
        goal: t
            .get("goal")
            .map(|v| floats(v, origin, &format!("{field}.goal")))
            .transpose()?,
        via,
        events: t
            .get("events")
            .map(|v| plugins(v, origin, &format!("{field}.events")))
            .transpose()?
            .unwrap_or_default(),
    })
}

fn unique<'a>(names: impl Iterator<Item = &'a str>, origin: &str, what: &str) -> Result<()> {
    let mut seen = std::collections::HashSet::new();
    for n in names {
        if !seen.insert(n) {
            return Err(err(
                origin,
                what,
                InputKind::InvalidValue,
                format!("name `{n}` is used twice"),
            ));
        }
    }
    Ok(())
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
        let mut variants = Vec::new();
        if let Some(v) = t.get("variant") {
            let arr = v.as_array().ok_or_else(|| {
                err(
                    origin,
                    "variant",
                    InputKind::WrongType,
                    "expected [[variant]] tables",
                )
            })?;
            for (k, item) in arr.iter().enumerate() {
                let field = format!("variant[{}]", k + 1);
                let vt = table(item, origin, &field)?;
                let mut accepted = vec!["name"];
                accepted.extend_from_slice(VARIANT_KEYS);
                deny_unknown(vt, &accepted, origin, &field)?;
                let name = match vt.get("name") {
                    Some(n) => string(n, origin, &format!("{field}.name"))?,
                    None => format!("variant-{}", k + 1),
                };
                let mut choices = base_choices.clone();
                choices.apply(vt, origin, &field)?;
                variants.push(Variant { name, choices });
            }
        }
        if variants.is_empty() {
            variants.push(Variant {
                name: "base".into(),
                choices: base_choices,
            });
        }
        for v in &variants {
            v.choices.check(registry)?;
        }
        unique(variants.iter().map(|v| v.name.as_str()), origin, "variant")?;
        let cases = match t.get("case") {
            None => Vec::new(),
            Some(v) => {
                let arr = v.as_array().ok_or_else(|| {
                    err(
                        origin,
                        "case",
                        InputKind::WrongType,
                        "expected [[case]] tables",
                    )
                })?;
                arr.iter()
                    .enumerate()
                    .map(|(k, c)| {
                        let field = format!("case[{}]", k + 1);
                        case(table(c, origin, &field)?, origin, &field)
                    })
                    .collect::<Result<Vec<_>>>()?
            }
        };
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
