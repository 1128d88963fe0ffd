//! The one check that a command's outputs never clobber its inputs: every output path
//! differs from every other output and from every input, compared after following
//! symlinks and `..` (and, for files that exist, by device and inode, so hard links are
//! caught too). Every command fills a [`FilePlan`] and checks it before any work.

use std::fs;
use std::os::unix::fs::MetadataExt;
use std::path::{Component, Path, PathBuf};

use super::atomic::resolve_target;
use crate::error::{Error, InputKind, Location, Result};

/// The identity of a path for comparison: the file's (device, inode) when it exists, and
/// its absolute, normalised, symlink-resolved path.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Identity {
    inode: Option<(u64, u64)>,
    path: PathBuf,
}

impl Identity {
    fn same(&self, other: &Identity) -> bool {
        match (self.inode, other.inode) {
            (Some(a), Some(b)) => a == b,
            _ => self.path == other.path,
        }
    }
}

/// `..` and `.` removed lexically from an absolute path.
fn normalise(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}

fn identity(path: &Path) -> Option<Identity> {
    let target = resolve_target(path).ok()?;
    let absolute = if target.is_absolute() {
        target
    } else {
        std::env::current_dir().ok()?.join(target)
    };
    // The folder may hold symlinks too: canonicalise it when it exists.
    let path = match (absolute.parent(), absolute.file_name()) {
        (Some(dir), Some(name)) => fs::canonicalize(dir)
            .map(|d| d.join(name))
            .unwrap_or_else(|_| normalise(&absolute)),
        _ => normalise(&absolute),
    };
    let inode = fs::metadata(&path).ok().map(|m| (m.dev(), m.ino()));
    Some(Identity { inode, path })
}

/// Is `path` one that many outputs may share: standard output (`-`) or a character
/// device such as `/dev/null`?
fn shareable(path: &Path) -> bool {
    use std::os::unix::fs::FileTypeExt;
    path.as_os_str() == "-" || fs::metadata(path).is_ok_and(|m| m.file_type().is_char_device())
}

/// The files a command reads and writes, each with the flag or field that named it.
#[derive(Debug, Default)]
pub struct FilePlan {
    inputs: Vec<(String, PathBuf)>,
    outputs: Vec<(String, PathBuf)>,
}

impl FilePlan {
    /// An empty plan.
    pub fn new() -> Self {
        Self::default()
    }

    /// Add an input file named by `label` (e.g. `demo 2`, `--scene`).
    pub fn input(&mut self, label: impl Into<String>, path: &Path) -> &mut Self {
        self.inputs.push((label.into(), path.to_path_buf()));
        self
    }

    /// Add every file of `paths` as an input labelled `label N` (1-based).
    pub fn inputs(&mut self, label: &str, paths: &[PathBuf]) -> &mut Self {
        for (i, p) in paths.iter().enumerate() {
            self.input(format!("{label} {}", i + 1), p);
        }
        self
    }

    /// Add an output file named by `label` (e.g. `-o`, `--report`).
    pub fn output(&mut self, label: impl Into<String>, path: &Path) -> &mut Self {
        self.outputs.push((label.into(), path.to_path_buf()));
        self
    }

    /// Refuse (bad input naming the output's flag and the other file's) an output that is
    /// an input or another output. Standard output and character devices (`/dev/null`)
    /// may be shared by outputs, never with an input.
    pub fn check(&self) -> Result<()> {
        let ids: Vec<_> = self.inputs.iter().map(|(_, p)| identity(p)).collect();
        let mut seen: Vec<(&str, &Path, Identity)> = Vec::new();
        for (label, path) in &self.outputs {
            let Some(me) = identity(path) else { continue };
            for ((ilabel, ipath), id) in self.inputs.iter().zip(&ids) {
                if id.as_ref().is_some_and(|id| id.same(&me)) {
                    return Err(clash(
                        label,
                        path,
                        &format!("the input {ilabel} (`{}`)", ipath.display()),
                    ));
                }
            }
            if !shareable(path) {
                if let Some((olabel, opath, _)) = seen.iter().find(|(_, _, id)| id.same(&me)) {
                    return Err(clash(
                        label,
                        path,
                        &format!("the output {olabel} (`{}`)", opath.display()),
                    ));
                }
            }
            seen.push((label, path, me));
        }
        Ok(())
    }
}

fn clash(label: &str, path: &Path, other: &str) -> Error {
    Error::input(
        label,
        Location::Whole,
        InputKind::InvalidValue,
        format!(
            "`{}` is the same file as {other}; expected an output path that names no input \
             and no other output",
            path.display()
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_an_output_that_is_an_input_by_any_name() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path().join("d.csv");
        fs::write(&d, "t,x\n").unwrap();
        fs::create_dir(dir.path().join("sub")).unwrap();
        let dotted = dir.path().join("sub/../d.csv");
        let link = dir.path().join("link.csv");
        std::os::unix::fs::symlink(&d, &link).unwrap();
        let hard = dir.path().join("hard.csv");
        fs::hard_link(&d, &hard).unwrap();
        for out in [&d, &dotted, &link, &hard] {
            let e = FilePlan::new()
                .input("demo 1", &d)
                .output("-o", out)
                .check()
                .unwrap_err();
            assert!(e.is_bad_input());
            assert!(e.to_string().contains("demo 1"), "{e}");
        }
        FilePlan::new()
            .input("demo 1", &d)
            .output("-o", &dir.path().join("p.json"))
            .check()
            .unwrap();
    }

    #[test]
    fn refuses_two_outputs_of_one_file_but_shares_devices() {
        let dir = tempfile::tempdir().unwrap();
        let x = dir.path().join("x.csv");
        let e = FilePlan::new()
            .output("-o", &x)
            .output("--report", &dir.path().join("./x.csv"))
            .check()
            .unwrap_err();
        assert!(e.to_string().starts_with("--report"), "{e}");
        FilePlan::new()
            .output("-o", Path::new("/dev/null"))
            .output("--report", Path::new("/dev/null"))
            .output("--ee-out", Path::new("-"))
            .check()
            .unwrap();
    }
}
