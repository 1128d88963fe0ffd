//! The data of an experiment: demonstrations in recording order, the scene of each, and
//! the named scenes cases can refer to.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use super::config::{err, DataSource};
use crate::api::io::{deny_unknown, parse_toml, read_demonstration, read_scene, read_text, table};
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
    /// Every file the data was read from (manifest, demonstrations, scenes).
    pub files: Vec<PathBuf>,
}

fn stem(p: &Path) -> String {
    p.file_stem()
        .map_or("scene".into(), |s| s.to_string_lossy().into_owned())
}

/// Keys of a manifest (`clamp synth` writes them) and of each of its `[[demo]]` tables.
const MANIFEST_KEYS: &[&str] = &["scenario", "demo"];
const MANIFEST_DEMO_KEYS: &[&str] = &["file", "scene"];

fn from_manifest(path: &Path) -> Result<Data> {
    let origin = path.display().to_string();
    let t = parse_toml(&read_text(path)?, &origin)?;
    deny_unknown(&t, MANIFEST_KEYS, &origin, "")?;
    let base = path.parent().unwrap_or(Path::new("."));
    let mut files = vec![path.to_path_buf()];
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
    if items.is_empty() {
        return Err(err(
            &origin,
            "demo",
            InputKind::TooFewRows,
            "found no [[demo]] table, expected at least one demonstration",
        ));
    }
    for (k, item) in items.iter().enumerate() {
        let field = format!("demo[{}]", k + 1);
        deny_unknown(
            table(item, &origin, &field)?,
            MANIFEST_DEMO_KEYS,
            &origin,
            &field,
        )?;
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
        files.push(file);
        let demo = match item.get("scene") {
            None => demo.with_scene(Arc::new(Scene::empty())),
            Some(_) => {
                let sp = base.join(get("scene")?);
                let scene = match by_path.get(&sp) {
                    Some(s) => s.clone(),
                    None => {
                        let s = Arc::new(read_scene(&sp)?);
                        files.push(sp.clone());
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
                files.push(p.clone());
                scenes.entry(stem(&p)).or_insert_with(|| Arc::new(s));
            }
        }
    }
    Demonstration::check_consistent(&demos)?;
    Ok(Data {
        demos,
        scenes,
        goal: None,
        files,
    })
}

impl Data {
    /// Load the data of `source`.
    pub fn load(source: &DataSource) -> Result<Data> {
        match source {
            DataSource::Scenario { name, seed, demos } => {
                let k = demos.unwrap_or_else(|| crate::scenario::default_demos(name));
                let s = if name == "reaching" {
                    reaching(k, *seed)?
                } else {
                    placing(k, k, *seed)?
                };
                Ok(Data {
                    goal: (name == "reaching").then_some(s.anchor),
                    demos: s.demos,
                    scenes: s.scenes.into_iter().collect(),
                    files: Vec::new(),
                })
            }
            DataSource::Manifest(p) => from_manifest(p),
            DataSource::Files { files, scene } => {
                let scene_file = scene.as_ref();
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
                    files: files.iter().chain(scene_file).cloned().collect(),
                })
            }
        }
    }

    /// The rooms the demos were recorded in, in order of first use: each scene (`None`:
    /// no scene) with the indices of its demos.
    pub fn rooms(&self) -> Vec<(Option<&Scene>, Vec<usize>)> {
        let mut rooms: Vec<(Option<&Scene>, Vec<usize>)> = Vec::new();
        for (k, d) in self.demos.iter().enumerate() {
            let scene = d.scene().map(|s| s.as_ref());
            let same = |s: &Option<&Scene>| match (s, &scene) {
                (Some(a), Some(b)) => std::ptr::eq(*a, *b),
                (None, None) => true,
                _ => false,
            };
            match rooms.iter_mut().find(|(s, _)| same(s)) {
                Some((_, ks)) => ks.push(k),
                None => rooms.push((scene, vec![k])),
            }
        }
        rooms
    }

    /// The scene file a case names (a path relative to `base` that is not a scene of the
    /// data), if any: an input of the run.
    pub fn scene_file(&self, name: Option<&str>, base: &Path) -> Option<PathBuf> {
        let name = name?;
        let p = base.join(name);
        (!self.scenes.contains_key(name) && p.is_file()).then_some(p)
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
