//! The output folder of a run. A run writes into a new or empty folder, or into one that
//! an earlier `clamp run` (or `clamp merge`) wrote — it holds the marker
//! [`MARKER`](super::layout::MARKER), the list of the files that run wrote — and then
//! replaces that run's outputs: the new files are written, the earlier files the new run
//! does not write again are removed, and the marker lists the new files. A file the
//! marker does not list is never removed, and a non-empty folder without a marker is
//! refused before any work.
//!
//! The order keeps the marker true at every moment: it first lists the earlier files and
//! the new ones together, then the outputs are written, the stale files removed, and the
//! marker rewritten with the new files only. A run killed half way leaves a folder whose
//! marker covers everything in it that clamp wrote.

use std::collections::HashSet;
use std::os::unix::fs::MetadataExt;
use std::path::{Component, Path, PathBuf};

use serde_json::{json, Value};

use super::layout::{Layout, MARKER};
use crate::api::io::{check_format, parse_json, read_text, write_atomic};
use crate::api::{Error, InputKind, Location, Result};

/// The `format` of the marker file.
pub const MARKER_FORMAT: &str = "clamp-run-outputs";

/// A folder claimed for a run's outputs, with what an earlier run left in it.
#[derive(Debug, Clone, PartialEq)]
pub struct Folder {
    root: PathBuf,
    /// Files an earlier run wrote, relative to the root.
    previous: Vec<PathBuf>,
    /// Folders an earlier run made, relative to the root.
    previous_folders: Vec<PathBuf>,
}

fn bad(origin: &Path, location: Location, kind: InputKind, msg: impl Into<String>) -> Error {
    Error::input(origin.display().to_string(), location, kind, msg)
}

/// A marker's path text as a path inside the folder: relative, `/`-separated, without
/// `.`, `..` or empty parts.
fn inside(text: &str, marker: &Path, field: &str) -> Result<PathBuf> {
    let p = PathBuf::from(text);
    let plain = !text.is_empty()
        && !text.contains('\\')
        && text.split('/').all(|c| !["", ".", ".."].contains(&c))
        && p.components().all(|c| matches!(c, Component::Normal(_)));
    if plain {
        Ok(p)
    } else {
        Err(bad(
            marker,
            Location::Field(field.into()),
            InputKind::InvalidValue,
            format!("found `{text}`, expected a relative path inside the folder"),
        ))
    }
}

/// The files and folders a marker lists.
fn read_marker(marker: &Path) -> Result<(Vec<PathBuf>, Vec<PathBuf>)> {
    let origin = marker.display().to_string();
    let v = parse_json(&read_text(marker)?, &origin)?;
    check_format(&v, &origin, MARKER_FORMAT, &[1])?;
    let obj = v.as_object().expect("checked by check_format");
    if let Some(k) = obj
        .keys()
        .find(|k| !["format", "version", "files", "folders"].contains(&k.as_str()))
    {
        return Err(bad(
            marker,
            Location::Field(k.clone()),
            InputKind::UnknownField,
            "accepted: format, version, files, folders",
        ));
    }
    let list = |key: &str| -> Result<Vec<PathBuf>> {
        let items = obj.get(key).and_then(Value::as_array).ok_or_else(|| {
            bad(
                marker,
                Location::Field(key.into()),
                InputKind::MissingField,
                "expected a list of relative paths",
            )
        })?;
        items
            .iter()
            .enumerate()
            .map(|(i, item)| {
                let field = format!("{key}[{i}]");
                let text = item.as_str().ok_or_else(|| {
                    bad(
                        marker,
                        Location::Field(field.clone()),
                        InputKind::WrongType,
                        format!("found `{item}`, expected a path"),
                    )
                })?;
                inside(text, marker, &field)
            })
            .collect()
    };
    Ok((list("files")?, list("folders")?))
}

fn marker_text(files: &[PathBuf], folders: &[PathBuf]) -> String {
    let s = |l: &[PathBuf]| -> Vec<String> {
        l.iter()
            .map(|p| p.to_string_lossy().replace('\\', "/"))
            .collect()
    };
    let v = json!({
        "format": MARKER_FORMAT,
        "version": 1,
        "files": s(files),
        "folders": s(folders),
    });
    serde_json::to_string_pretty(&v).expect("json") + "\n"
}

/// `(device, inode)` of an existing file.
fn identity(p: &Path) -> Option<(u64, u64)> {
    std::fs::metadata(p).ok().map(|m| (m.dev(), m.ino()))
}

fn relative(layout: &Layout, paths: Vec<PathBuf>) -> Vec<PathBuf> {
    paths
        .into_iter()
        .map(|p| {
            p.strip_prefix(&layout.root)
                .map(Path::to_path_buf)
                .unwrap_or(p)
        })
        .collect()
}

impl Folder {
    /// Claim `root` for a run's outputs, reading only: a folder that does not exist yet,
    /// an empty one, or one an earlier run wrote (its marker is read and checked). Any
    /// other folder, or a path that is not a folder, is refused as bad input.
    pub fn claim(root: &Path) -> Result<Folder> {
        let fresh = Folder {
            root: root.to_path_buf(),
            previous: Vec::new(),
            previous_folders: Vec::new(),
        };
        let meta = match std::fs::metadata(root) {
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(fresh),
            Err(e) => return Err(Error::unreadable(root, &e)),
            Ok(m) => m,
        };
        if !meta.is_dir() {
            return Err(bad(
                root,
                Location::Whole,
                InputKind::InvalidValue,
                "is not a folder; expected a folder for the run's outputs",
            ));
        }
        let marker = root.join(MARKER);
        if marker.exists() {
            let (previous, previous_folders) = read_marker(&marker)?;
            return Ok(Folder {
                previous,
                previous_folders,
                ..fresh
            });
        }
        let mut names: Vec<String> = std::fs::read_dir(root)
            .map_err(|e| Error::unreadable(root, &e))?
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        if names.is_empty() {
            return Ok(fresh);
        }
        names.sort();
        let more = names.len() > 4;
        names.truncate(4);
        Err(bad(
            root,
            Location::Whole,
            InputKind::InvalidValue,
            format!(
                "the folder holds files ({}{}) but no {MARKER}, so no clamp run wrote it; \
                 expected a new or empty folder, or one a clamp run wrote (a rerun replaces \
                 exactly the files its {MARKER} lists)",
                names.join(", "),
                if more { ", …" } else { "" }
            ),
        ))
    }

    /// Begin writing a run's outputs: make the layout's folders and list the earlier and
    /// the new files in the marker, so that whatever the run writes from now on (the
    /// records of its finished pairs, then its outputs) is covered by the marker even if
    /// the run is killed.
    pub fn begin(&self, layout: &Layout) -> Result<()> {
        let mk = |d: &Path| std::fs::create_dir_all(d).map_err(|e| Error::io(d, &e));
        mk(&layout.root)?;
        for d in layout.folders() {
            mk(&d)?;
        }
        let mut all = self.previous.clone();
        all.extend(relative(layout, layout.files()));
        let mut all_folders = self.previous_folders.clone();
        all_folders.extend(relative(layout, layout.folders()));
        write_atomic(&layout.marker, marker_text(&all, &all_folders).as_bytes())
    }

    /// Write a run's outputs: [`begin`](Folder::begin), then [`finish`](Folder::finish).
    pub fn write(
        self,
        layout: &Layout,
        inputs: &[PathBuf],
        write: impl FnOnce() -> Result<()>,
    ) -> Result<()> {
        self.begin(layout)?;
        self.finish(layout, inputs, write)
    }

    /// Finish writing a run's outputs once [`begin`](Folder::begin) listed them: run
    /// `write` (which writes every file of `layout`), remove the earlier files the new
    /// run did not write again (never one that is now a new output or one of `inputs`,
    /// by any name), the earlier folders left empty, and list the new files in the
    /// marker.
    pub fn finish(
        self,
        layout: &Layout,
        inputs: &[PathBuf],
        write: impl FnOnce() -> Result<()>,
    ) -> Result<()> {
        let files = relative(layout, layout.files());
        let folders = relative(layout, layout.folders());
        let new: HashSet<&PathBuf> = files.iter().collect();
        write()?;
        let keep: HashSet<(u64, u64)> = layout
            .files()
            .iter()
            .map(PathBuf::as_path)
            .chain(inputs.iter().map(PathBuf::as_path))
            .filter_map(identity)
            .collect();
        for rel in self.previous.iter().filter(|p| !new.contains(p)) {
            let p = self.root.join(rel);
            let Ok(m) = std::fs::symlink_metadata(&p) else {
                continue;
            };
            let ours = m.is_file() || m.file_type().is_symlink();
            if ours && !identity(&p).is_some_and(|id| keep.contains(&id)) {
                std::fs::remove_file(&p).map_err(|e| Error::io(&p, &e))?;
            }
        }
        let mut stale: Vec<&PathBuf> = self
            .previous_folders
            .iter()
            .filter(|d| !folders.contains(d))
            .collect();
        stale.sort_by_key(|d| std::cmp::Reverse(d.components().count()));
        for d in stale {
            // Only an empty folder goes: a file clamp did not write keeps its folder.
            let _ = std::fs::remove_dir(self.root.join(d));
        }
        write_atomic(&layout.marker, marker_text(&files, &folders).as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_marker_lists_only_paths_inside_the_folder() {
        let m = Path::new("out/.clamp-run.json");
        for good in ["a.csv", "weighted/prior.json", "plots/x.svg"] {
            assert_eq!(inside(good, m, "files[0]").unwrap(), PathBuf::from(good));
        }
        for bad in [
            "",
            "../a",
            "/etc/passwd",
            "a//b",
            "a/./b",
            "a/",
            "a\\..\\b",
            ".",
        ] {
            assert!(inside(bad, m, "files[0]").is_err(), "{bad}");
        }
    }

    #[test]
    fn a_marker_reads_back_what_it_lists() {
        let dir = tempfile::tempdir().unwrap();
        let marker = dir.path().join(MARKER);
        let files = vec![PathBuf::from("config.toml"), PathBuf::from("w/a.csv")];
        let folders = vec![PathBuf::from("w")];
        std::fs::write(&marker, marker_text(&files, &folders)).unwrap();
        assert_eq!(read_marker(&marker).unwrap(), (files, folders));
        std::fs::write(
            &marker,
            r#"{"format": "clamp-run-outputs", "version": 1, "files": [], "folders": [], "x": 1}"#,
        )
        .unwrap();
        let e = read_marker(&marker).unwrap_err().to_string();
        assert!(e.contains("`x`") && e.contains("unknown field"), "{e}");
    }

    #[test]
    fn a_folder_is_claimed_when_new_empty_or_marked() {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out");
        assert!(Folder::claim(&out).unwrap().previous.is_empty());
        std::fs::create_dir(&out).unwrap();
        assert!(Folder::claim(&out).unwrap().previous.is_empty());
        std::fs::write(out.join("mine.txt"), "x").unwrap();
        let e = Folder::claim(&out).unwrap_err();
        assert!(
            e.is_bad_input() && e.to_string().contains("mine.txt"),
            "{e}"
        );
        std::fs::write(
            out.join(MARKER),
            marker_text(&[PathBuf::from("a.csv")], &[]),
        )
        .unwrap();
        assert_eq!(
            Folder::claim(&out).unwrap().previous,
            [PathBuf::from("a.csv")]
        );
        let file = dir.path().join("file");
        std::fs::write(&file, "x").unwrap();
        assert!(Folder::claim(&file).unwrap_err().is_bad_input());
    }
}
