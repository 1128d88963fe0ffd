//! The data of an experiment: demonstrations in recording order, the scene of each, and
//! the named scenes cases can refer to.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::config::{err, DataSource};
use crate::api::io::{parse_toml, read_demonstration, read_scene, read_text};
use crate::api::{Demonstration, InputKind, Result, Scene};
use crate::scenario::{placing, reaching};

/// Loaded demonstrations and scenes.
pub struct Data {
    /// Demonstrations in recording order, each with its scene attached.
    pub demos: Vec<Demonstration>,
    /// Scenes by name (scenario scene names, or file stems).
    pub scenes: BTreeMap<String, Arc<Scene>>,
    /// The goal all demos share, when the data is known to have one (the reaching
    /// scenario); cases without a goal use it, or else the prior's mean end.
    pub goal: Option<[f64; 3]>,
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().into_owned())
}

fn from_manifest(path: &Path) -> Result<Data> {
    let origin = path.display().to_string();
    let t = parse_toml(&read_text(path)?, &origin)?;
    let base = path.parent().unwrap_or(Path::new("."));
    let items = t.get("demo").and_then(|d| d.as_array()).ok_or_else(|| {
        err(
            &origin,
            "demo",
            InputKind::MissingField,
            "expected [[demo]] tables with `file` and `scene`",
        )
    })?;
    let mut scenes: BTreeMap<String, Arc<Scene>> = BTreeMap::new();
    let mut by_path: BTreeMap<PathBuf, Arc<Scene>> = BTreeMap::new();
    let mut demos = Vec::new();
    for (k, item) in items.iter().enumerate() {
        let field = format!("demo[{}]", k + 1);
        let get = |key: &str| {
            item.get(key).and_then(|v| v.as_str()).ok_or_else(|| {
                err(
                    &origin,
                    &format!("{field}.{key}"),
                    InputKind::MissingField,
                    format!("expected `{key} = \"...\"`"),
                )
            })
        };
        let file = base.join(get("file")?);
        let demo = read_demonstration(&file)?;
        let demo = match item.get("scene") {
            None => demo.with_scene(Arc::new(Scene::empty())),
            Some(_) => {
                let sp = base.join(get("scene")?);
                let scene = match by_path.get(&sp) {
                    Some(s) => s.clone(),
                    None => {
                        let s = Arc::new(read_scene(&sp)?);
                        by_path.insert(sp.clone(), s.clone());
                        scenes.insert(stem(&sp), s.clone());
                        s
                    }
                };
                demo.with_scene(scene)
            }
        };
        demos.push(demo);
    }
    // Scenes beside the manifest that no demo uses are rooms for cases (clamp synth
    // writes them there).
    if let Ok(dir) = std::fs::read_dir(base) {
        let mut extra: Vec<PathBuf> = dir
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "toml") && p != path)
            .filter(|p| !by_path.contains_key(p))
            .collect();
        extra.sort();
        for p in extra {
            if let Ok(s) = read_scene(&p) {
                scenes.entry(stem(&p)).or_insert_with(|| Arc::new(s));
            }
        }
    }
    Demonstration::check_consistent(&demos)?;
    Ok(Data {
        demos,
        scenes,
        goal: None,
    })
}

impl Data {
    /// Load the data of `source`.
    pub fn load(source: &DataSource) -> Result<Data> {
        match source {
            DataSource::Scenario { name, seed, demos } => {
                let s = if name == "reaching" {
                    reaching(demos.unwrap_or(8), *seed)?
                } else {
                    let k = demos.unwrap_or(3);
                    placing(k, k, *seed)?
                };
                Ok(Data {
                    goal: (name == "reaching").then_some(s.anchor),
                    demos: s.demos,
                    scenes: s.scenes.into_iter().collect(),
                })
            }
            DataSource::Manifest(p) => from_manifest(p),
            DataSource::Files { files, scene } => {
                let (name, scene) = match scene {
                    Some(p) => (stem(p), Arc::new(read_scene(p)?)),
                    None => ("room".to_string(), Arc::new(Scene::empty())),
                };
                let demos = files
                    .iter()
                    .map(|f| Ok(read_demonstration(f)?.with_scene(scene.clone())))
                    .collect::<Result<Vec<_>>>()?;
                Demonstration::check_consistent(&demos)?;
                Ok(Data {
                    demos,
                    scenes: [(name, scene)].into_iter().collect(),
                    goal: None,
                })
            }
        }
    }

    /// The scene a case names: a scene of the data, or a TOML file (relative to `base`);
    /// `None` is a room without obstacles.
    pub fn scene(
        &self,
        name: Option<&str>,
        base: &Path,
        origin: &str,
        field: &str,
    ) -> Result<Arc<Scene>> {
        let Some(name) = name else {
            return Ok(Arc::new(Scene::empty()));
        };
        if let Some(s) = self.scenes.get(name) {
            return Ok(s.clone());
        }
        let p = base.join(name);
        if p.is_file() {
            return Ok(Arc::new(read_scene(&p)?));
        }
        Err(err(
            origin,
            field,
            InputKind::InvalidValue,
            format!(
                "`{name}` is neither a scene of the data ({}) nor a scene file",
                self.scenes.keys().cloned().collect::<Vec<_>>().join(", ")
            ),
        ))
    }
}
