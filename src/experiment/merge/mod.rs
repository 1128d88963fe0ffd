//! `clamp merge`: join the output folders of `clamp run --shard K/N` jobs into the folder
//! the unsharded run would have written — `config.toml`, `metrics.json` (every variant's
//! cases from all shards, in case order), `summary.md`, the variants' priors, weights and
//! trajectories, and the plots — once the shards are checked to come from one resolved
//! configuration, each shard once and none missing.

mod drawn;
mod shards;

use std::path::{Path, PathBuf};

use serde_json::Value;

use super::config::Experiment;
use super::data::Data;
use super::figures::{write_figures, Drawn};
use super::folder::Folder;
use super::layout::{Facts, Layout, VariantFiles};
use super::outputs::metrics_text;
use super::run::check_inputs;
use super::summary::summary_md;
use crate::api::io::write_atomic;
use crate::api::registry::Registry;
use crate::api::{Error, InputKind, Location, Result, Scene};
use shards::ShardDir;

fn copy(from: &Path, to: &Path) -> Result<()> {
    let bytes = std::fs::read(from).map_err(|e| Error::unreadable(from, &e))?;
    write_atomic(to, &bytes)
}

/// The merged `metrics.json`: the first shard's, with every variant's cases from all
/// shards in case order; each shard must hold exactly the cases of its share.
fn merged_metrics(exp: &Experiment, shards: &[ShardDir]) -> Result<Value> {
    let count = shards[0].shard.count;
    let mut variants = Vec::new();
    for v in &exp.variants {
        let mut entry: Option<Value> = None;
        let mut cases = Vec::new();
        for s in shards {
            let origin = s.dir.join("metrics.json").display().to_string();
            let found = s.metrics["variants"]
                .as_array()
                .and_then(|l| l.iter().find(|x| x["name"] == v.name.as_str()))
                .ok_or_else(|| {
                    Error::input(
                        origin.clone(),
                        Location::Field("variants".into()),
                        InputKind::MissingField,
                        format!("no variant `{}`, which its config.toml names", v.name),
                    )
                })?;
            let mine: Vec<u64> = (0..exp.cases.len() as u64)
                .filter(|i| s.shard.holds(*i as usize))
                .collect();
            let list = found["cases"].as_array().cloned().unwrap_or_default();
            let held: Vec<u64> = list.iter().filter_map(|c| c["index"].as_u64()).collect();
            if held != mine {
                return Err(Error::input(
                    origin,
                    Location::Field("variants.cases".into()),
                    InputKind::InvalidValue,
                    format!(
                        "variant `{}` holds cases {held:?} (0-based), but shard {}/{count} of \
                         {} cases runs cases {mine:?}",
                        v.name,
                        s.shard.index,
                        exp.cases.len()
                    ),
                ));
            }
            cases.extend(list);
            entry.get_or_insert_with(|| found.clone());
        }
        cases.sort_by_key(|c| c["index"].as_u64());
        let mut e = entry.expect("at least one shard");
        e["cases"] = Value::Array(cases);
        variants.push(e);
    }
    let mut m = shards[0].metrics.clone();
    m["shard"] = Value::Null;
    m["variants"] = Value::Array(variants);
    Ok(m)
}

/// Where each file of the merged layout comes from: the variants' priors and weights from
/// the first shard, each case's files from the shard that ran it.
fn sources(layouts: &[Layout]) -> Vec<VariantFiles> {
    let count = layouts.len();
    let cases: usize = layouts.iter().map(|l| l.cases.len()).sum();
    (0..layouts[0].variants.len())
        .map(|k| {
            let mut v = layouts[0].variants[k].clone();
            v.cases = (0..cases)
                .map(|i| layouts[i % count].variants[k].cases[i / count].clone())
                .collect();
            v
        })
        .collect()
}

/// Every file of `files` paired with its merged path in `into`.
fn pairs<'a>(from: &'a VariantFiles, into: &'a VariantFiles) -> Vec<(&'a Path, &'a Path)> {
    let mut p = vec![
        (from.prior.as_path(), into.prior.as_path()),
        (&from.weights, &into.weights),
    ];
    p.extend(
        from.priors_after
            .iter()
            .zip(&into.priors_after)
            .map(|(a, b)| (a.as_path(), b.as_path())),
    );
    for (a, b) in from.cases.iter().zip(&into.cases) {
        p.push((&a.trajectory, &b.trajectory));
        if let (Some(x), Some(y)) = (&a.end_effector, &b.end_effector) {
            p.push((x, y));
        }
    }
    p
}

/// Join the shard folders `dirs` into `out` (module docs); returns the merged metrics.
pub fn merge(dirs: &[PathBuf], out: &Path, registry: &Registry) -> Result<Value> {
    if dirs.is_empty() {
        return Err(Error::input(
            "clamp merge",
            Location::Whole,
            InputKind::TooFewRows,
            "no shard folders given",
        ));
    }
    let shards = shards::check(
        dirs.iter()
            .map(|d| shards::read(d))
            .collect::<Result<_>>()?,
    )?;
    let first = &shards[0];
    let config = first.dir.join("config.toml");
    let exp = Experiment::parse(
        &first.config,
        &config.display().to_string(),
        &first.dir,
        registry,
    )?;
    let data = Data::load(&exp.data)?;
    let facts = Facts {
        demos: data.demos.len(),
        rooms: data.rooms().len(),
    };
    let every: Vec<usize> = (0..exp.cases.len()).collect();
    let layout = Layout::new(&exp, &facts, &every, out, registry)?;
    let layouts = shards
        .iter()
        .map(|s| {
            let mine: Vec<usize> = every
                .iter()
                .copied()
                .filter(|&i| s.shard.holds(i))
                .collect();
            Layout::new(&exp, &facts, &mine, &s.dir, registry)
        })
        .collect::<Result<Vec<_>>>()?;
    let merged = merged_metrics(&exp, &shards)?;
    let from = sources(&layouts);
    let mut inputs: Vec<PathBuf> = data.files.clone();
    for s in &shards {
        inputs.push(s.dir.join("metrics.json"));
        inputs.push(s.dir.join("config.toml"));
    }
    for (a, b) in from.iter().zip(&layout.variants) {
        inputs.extend(pairs(a, b).into_iter().map(|(f, _)| f.to_path_buf()));
    }
    check_inputs(&inputs, &layout)?;
    let folder = Folder::claim(out)?;
    let metrics_origin = first.dir.join("metrics.json").display().to_string();
    let read = match &layout.plots {
        None => Vec::new(),
        Some(_) => exp
            .variants
            .iter()
            .zip(&from)
            .zip(merged["variants"].as_array().expect("merged variants"))
            .map(|((v, f), m)| {
                let cases = m["cases"].as_array().cloned().unwrap_or_default();
                drawn::read_variant(&exp, &data, v, f, &cases, &metrics_origin, registry)
            })
            .collect::<Result<Vec<_>>>()?,
    };
    let scenes = exp
        .cases
        .iter()
        .map(|c| {
            let field = format!("{}.scene", c.field);
            data.scene(c.scene.as_deref(), &exp.base, &exp.origin, &field)
        })
        .collect::<Result<Vec<_>>>()?;
    folder.write(&layout, &inputs, || {
        for (a, b) in from.iter().zip(&layout.variants) {
            for (f, t) in pairs(a, b) {
                copy(f, t)?;
            }
        }
        write_atomic(&layout.metrics, metrics_text(&merged).as_bytes())?;
        write_atomic(&layout.summary, summary_md(&merged).as_bytes())?;
        write_atomic(&layout.config, first.config.as_bytes())?;
        if let Some(files) = &layout.plots {
            let drawn: Vec<Drawn<'_>> = read.iter().map(|r| r.drawn()).collect();
            let cases: Vec<(&str, &Scene)> = exp
                .cases
                .iter()
                .zip(&scenes)
                .map(|(c, s)| (c.name.as_str(), s.as_ref()))
                .collect();
            write_figures(files, &exp.name, &data, &drawn, &cases)?;
        }
        Ok(())
    })?;
    Ok(merged)
}
