//! An experiment TOML (`clamp run`'s input) or the resolved `config.toml` a run writes
//! beside its outputs: read and checked as `clamp run` reads it (every key, plugin and
//! parameter, the data loaded), then its data, variants and cases.

use std::path::Path;

use clamp::api::registry::{PluginSpec, Registry};
use clamp::api::{Error, InputKind, Location, Result};
use clamp::experiment::{Case, Data, DataSource, Experiment, Variant};

use super::manifest::{demos_line, scenes_line};
use super::numbers::{count, vector};

/// The first words of the resolved configuration `clamp run` writes.
const RESOLVED_HEADER: &str = "# The resolved configuration of";

/// Whether `text` is the resolved configuration of a run (by its first line).
pub(super) fn is_resolved(text: &str) -> bool {
    text.starts_with(RESOLVED_HEADER)
}

/// The experiment file a resolved configuration says it was read from.
fn read_from(text: &str) -> Option<&str> {
    let line = text.lines().take(3).find(|l| l.contains("Read from "))?;
    let rest = &line[line.find("Read from ")? + "Read from ".len()..];
    Some(rest.strip_suffix('.').unwrap_or(rest))
}

/// Whether `e` is a data path of the file that does not exist.
fn missing_data(e: &Error) -> bool {
    matches!(e, Error::Input(i) if i.kind == InputKind::Unreadable
        && matches!(&i.location, Location::Field(f) if f.starts_with("data.")))
}

/// Parse the experiment as `clamp run` would (paths from the file's folder). A resolved
/// configuration whose data paths were written relative to the working directory of its
/// run is read from there, with a note that `clamp run` of it refuses them.
fn parse(
    text: &str,
    origin: &str,
    path: &Path,
    registry: &Registry,
) -> Result<(Experiment, Option<String>)> {
    let base = path.parent().unwrap_or(Path::new("."));
    match Experiment::parse(text, origin, base, registry) {
        Err(e) if is_resolved(text) && missing_data(&e) => {
            match Experiment::parse(text, origin, Path::new("."), registry) {
                Ok(exp) => Ok((
                    exp,
                    Some(format!(
                        "note: its data paths resolve from the working directory, not from \
                         its folder; `clamp run` of it says: {e}"
                    )),
                )),
                Err(_) => Err(e),
            }
        }
        other => other.map(|exp| (exp, None)),
    }
}

/// The data source in words.
fn source(d: &DataSource) -> String {
    match d {
        DataSource::Scenario { name, seed, demos } => format!(
            "built-in `{name}` (seed {seed}{})",
            demos.map_or(String::new(), |k| format!(", {}", count(k, "demo")))
        ),
        DataSource::Manifest(p) => format!("manifest {}", p.display()),
        DataSource::Files { files, scene } => format!(
            "{} recorded in {}",
            count(files.len(), "file"),
            scene
                .as_ref()
                .map_or("a room without obstacles".into(), |s| s
                    .display()
                    .to_string())
        ),
    }
}

/// A plugin with the parameters it was given: `obstacle-hinge(epsilon=0.3, sigma=0.01)`.
fn plugin(spec: &PluginSpec) -> String {
    if spec.table.is_empty() {
        return spec.name.clone();
    }
    let params: Vec<String> = spec
        .table
        .iter()
        .map(|(k, v)| format!("{k}={}", v.as_str().map_or(v.to_string(), str::to_string)))
        .collect();
    format!("{}({})", spec.name, params.join(", "))
}

/// A variant's choices in one line; the parameters of learner, solver and body only when
/// `given` (a file written by hand gives few, a resolved one every one).
fn variant_line(v: &Variant, given: bool) -> String {
    let c = &v.choices;
    let pre: Vec<String> = c
        .preprocess
        .iter()
        .map(|(k, v)| format!("{k}={}", v.as_str().map_or(v.to_string(), str::to_string)))
        .collect();
    let events: Vec<String> = c.events.iter().map(|e| e.name.clone()).collect();
    let named = |p: &PluginSpec| if given { plugin(p) } else { p.name.clone() };
    format!(
        "variant {}: learner {}, weight {}, solver {}, body {}, events [{}], preprocess [{}]",
        v.name,
        named(&c.learner),
        plugin(&c.weight),
        named(&c.solver),
        named(&c.body),
        events.join(", "),
        pre.join(", ")
    )
}

/// A case in one line; `goal` is the data's common goal, when it has one (the default
/// of a case without its own).
fn case_line(c: &Case, goal: Option<&[f64]>) -> String {
    let default_goal = goal.map_or("the prior's mean end".into(), |g| {
        format!("the data's goal {}", vector(g))
    });
    let mut s = format!(
        "case {}: scene {}, start {}, goal {}",
        c.name,
        c.scene.as_deref().unwrap_or("(none: no obstacles)"),
        c.start
            .as_deref()
            .map_or("the prior's mean start".into(), vector),
        c.goal.as_deref().map_or(default_goal, vector)
    );
    if !c.via.is_empty() {
        s.push_str(&format!(", {}", count(c.via.len(), "via-point")));
    }
    if !c.events.is_empty() {
        let names: Vec<&str> = c.events.iter().map(|e| e.name.as_str()).collect();
        s.push_str(&format!(", events [{}]", names.join(", ")));
    }
    s
}

/// The summary of experiment TOML `text` from `origin` at `path`.
pub(super) fn describe(text: &str, origin: &str, path: &Path) -> Result<String> {
    let registry = clamp::registry()?;
    let (exp, note) = parse(text, origin, path, registry)?;
    let data = Data::load(&exp.data)?;
    let resolved = is_resolved(text);
    let kind = if resolved {
        format!(
            "resolved configuration of a run (its config.toml; read from {})",
            read_from(text).unwrap_or("?")
        )
    } else {
        "experiment".into()
    };
    let mut s = format!(
        "{kind}: `{}`, {} × {}, data {}\n  {}\n  {}",
        exp.name,
        count(exp.variants.len(), "variant"),
        count(exp.cases.len(), "case"),
        source(&exp.data),
        demos_line(&data),
        scenes_line(&data)
    );
    for v in &exp.variants {
        s.push_str(&format!("\n  {}", variant_line(v, !resolved)));
    }
    for c in &exp.cases {
        s.push_str(&format!(
            "\n  {}",
            case_line(c, data.goal.as_ref().map(|g| &g[..]))
        ));
    }
    if let Some(n) = note {
        s.push_str(&format!("\n  {n}"));
    }
    Ok(s)
}
