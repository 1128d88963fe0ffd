//! Whole-or-nothing file writes: every output of a command is first written to a
//! temporary file beside its target, and only when all of them are written are they
//! renamed over their targets ([`Transaction`]). A command that fails before the commit
//! changes no file; its temporary files are removed on error, on drop, and on SIGINT /
//! SIGTERM ([`remove_temporaries`], called by the binary's signal handler).
//!
//! Targets are resolved first: a symlink is written through to the file it names (the
//! link stays), a FIFO, device or socket is written directly (it cannot be replaced by a
//! rename), and `-` is standard output.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use crate::error::{Error, Location, Result};

/// Temporary files written and not yet renamed or removed, for [`remove_temporaries`].
static IN_FLIGHT: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Counter that makes temporary names unique within the process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Longest part of the target's name kept in a temporary file's name, so that the
/// temporary name stays within the file system's 255-byte limit for any legal target.
const NAME_KEPT: usize = 96;

/// How deep a chain of symlinks is followed before the target is refused.
const MAX_LINKS: usize = 40;

/// Remove every temporary file this process has written and not yet committed. Safe to
/// call from a signal-handling thread; the binary calls it on SIGINT, SIGTERM and SIGHUP.
pub fn remove_temporaries() {
    let list = match IN_FLIGHT.lock() {
        Ok(mut l) => std::mem::take(&mut *l),
        Err(poisoned) => std::mem::take(&mut *poisoned.into_inner()),
    };
    for p in list {
        let _ = fs::remove_file(p);
    }
}

/// Whether `name` has the shape of a temporary file name of this module
/// (`.NAME.PID.N.tmp`).
fn is_temporary_name(name: &str) -> bool {
    let Some(stem) = name.strip_prefix('.').and_then(|n| n.strip_suffix(".tmp")) else {
        return false;
    };
    let mut parts = stem.rsplitn(3, '.');
    let digits =
        |p: Option<&str>| p.is_some_and(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
    digits(parts.next()) && digits(parts.next()) && parts.next().is_some_and(|n| !n.is_empty())
}

/// Remove the temporary files a killed process left in `dir` (not its subfolders): the
/// files named as this module names its temporaries that this process is not writing.
/// For a folder only one run writes at a time (a run's records on `--resume`). Returns
/// how many were removed; unreadable folders and entries are skipped.
pub fn remove_stale_temporaries(dir: &Path) -> usize {
    let ours = IN_FLIGHT.lock().map(|l| l.clone()).unwrap_or_default();
    let mut removed = 0;
    for entry in fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        let stale = entry.file_type().is_ok_and(|t| t.is_file())
            && is_temporary_name(&entry.file_name().to_string_lossy())
            && !ours.contains(&path);
        if stale && fs::remove_file(&path).is_ok() {
            removed += 1;
        }
    }
    removed
}

fn track(tmp: &Path) {
    if let Ok(mut l) = IN_FLIGHT.lock() {
        l.push(tmp.to_path_buf());
    }
}

fn untrack(tmp: &Path) {
    if let Ok(mut l) = IN_FLIGHT.lock() {
        l.retain(|p| p != tmp);
    }
}

/// Where a write to `path` lands once symlinks are followed: the last link's target
/// (relative targets resolved against the link's folder), or `path` itself.
pub fn resolve_target(path: &Path) -> Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = fs::read_link(&p).map_err(|e| Error::io(path, &e))?;
                p = match p.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(Error::io(
        path,
        &std::io::Error::other(format!("more than {MAX_LINKS} symlinks to follow")),
    ))
}

/// How one output is written.
#[derive(Debug)]
enum Staged {
    /// A regular file: written to `tmp`, renamed over `target` at the commit.
    Rename {
        given: PathBuf,
        target: PathBuf,
        tmp: PathBuf,
    },
    /// A FIFO, device or socket: written directly at the commit.
    Direct { given: PathBuf, bytes: Vec<u8> },
    /// Standard output (`-`), written at the commit.
    Stdout { bytes: Vec<u8> },
}

/// Is `path` an existing file that a rename must not replace (FIFO, device, socket)?
fn is_special(path: &Path) -> bool {
    fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir())
}

fn temporary_path(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let kept: String = name.chars().take(NAME_KEPT).collect();
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    target.with_file_name(format!(".{kept}.{}.{n}.tmp", std::process::id()))
}

/// Write what `fill` writes (through a buffer) to a new temporary file beside `target`;
/// never opens an existing file (a stale temporary of a dead process with the same name
/// is skipped). Errors name `given`; on one nothing is left behind.
fn write_temporary(
    given: &Path,
    target: &Path,
    fill: impl FnOnce(&mut dyn Write) -> Result<()>,
) -> Result<PathBuf> {
    loop {
        let tmp = temporary_path(target);
        let f = match fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => f,
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(Error::io(given, &e)),
        };
        track(&tmp);
        let mut w = std::io::BufWriter::new(f);
        let written = fill(&mut w).and_then(|()| {
            let f = w.into_inner().map_err(|e| Error::io(given, e.error()))?;
            f.sync_all().map_err(|e| Error::io(given, &e))
        });
        if let Err(e) = written {
            let _ = fs::remove_file(&tmp);
            untrack(&tmp);
            return Err(e);
        }
        return Ok(tmp);
    }
}

/// What `fill` writes, in memory.
fn in_memory(fill: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    fill(&mut bytes)?;
    Ok(bytes)
}

/// The outputs of one command, written whole and together: [`stage`](Self::stage) each
/// (written to a temporary file), then [`commit`](Self::commit) (all renamed). Dropped
/// without a commit, it removes its temporary files and changes nothing.
#[derive(Debug, Default)]
pub struct Transaction {
    staged: Vec<Staged>,
}

impl Transaction {
    /// An empty transaction.
    pub fn new() -> Self {
        Self::default()
    }

    /// Stage `bytes` for `path` (see the module doc for symlinks, special files and `-`).
    /// On failure nothing of this output is left behind.
    pub fn stage(&mut self, path: &Path, bytes: &[u8]) -> Result<()> {
        self.stage_with(path, |w| {
            w.write_all(bytes).map_err(|e| Error::io(path, &e))
        })
    }

    /// Stage for `path` what `fill` writes into the writer it is given, so that a large
    /// output is never held in memory whole (it is, for `-` and special files, which are
    /// written at the commit). On failure, of `fill` too, nothing of this output is left
    /// behind.
    pub fn stage_with(
        &mut self,
        path: &Path,
        fill: impl FnOnce(&mut dyn Write) -> Result<()>,
    ) -> Result<()> {
        if path.as_os_str() == "-" {
            let bytes = in_memory(fill)?;
            self.staged.push(Staged::Stdout { bytes });
            return Ok(());
        }
        let target = resolve_target(path)?;
        if fs::metadata(&target).is_ok_and(|m| m.is_dir()) {
            return Err(Error::io(
                path,
                &std::io::Error::other("is a folder; expected a file path"),
            ));
        }
        if is_special(&target) {
            let bytes = in_memory(fill)?;
            self.staged.push(Staged::Direct {
                given: path.to_path_buf(),
                bytes,
            });
            return Ok(());
        }
        let tmp = write_temporary(path, &target, fill)?;
        self.staged.push(Staged::Rename {
            given: path.to_path_buf(),
            target,
            tmp,
        });
        Ok(())
    }

    /// Rename every staged file over its target and write the direct ones. The renames
    /// come first: they are the ones that could fail on a full or read-only folder.
    pub fn commit(mut self) -> Result<()> {
        let staged = std::mem::take(&mut self.staged);
        let (renames, direct): (Vec<_>, Vec<_>) = staged
            .into_iter()
            .partition(|s| matches!(s, Staged::Rename { .. }));
        let mut result = Ok(());
        for s in renames {
            let Staged::Rename { given, target, tmp } = s else {
                unreachable!("partitioned")
            };
            let renamed = result.is_ok() && {
                let r = fs::rename(&tmp, &target);
                if let Err(e) = &r {
                    result = Err(Error::io(&given, e));
                }
                r.is_ok()
            };
            if !renamed {
                let _ = fs::remove_file(&tmp);
            }
            untrack(&tmp);
        }
        result?;
        for s in direct {
            match s {
                Staged::Direct { given, bytes } => fs::OpenOptions::new()
                    .write(true)
                    .open(&given)
                    .and_then(|mut f| f.write_all(&bytes))
                    .map_err(|e| Error::io(&given, &e))?,
                Staged::Stdout { bytes } => {
                    let mut out = std::io::stdout().lock();
                    out.write_all(&bytes)
                        .and_then(|()| out.flush())
                        .map_err(|e| Error::io(Path::new("-"), &e))?;
                }
                Staged::Rename { .. } => unreachable!("partitioned"),
            }
        }
        Ok(())
    }
}

impl Drop for Transaction {
    fn drop(&mut self) {
        for s in &self.staged {
            if let Staged::Rename { tmp, .. } = s {
                let _ = fs::remove_file(tmp);
                untrack(tmp);
            }
        }
    }
}

/// Write `bytes` to `path` whole or not at all (a [`Transaction`] of one output).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let mut t = Transaction::new();
    t.stage(path, bytes)?;
    t.commit()
}

/// Write to `path`, whole or not at all, what `fill` writes into the (buffered) writer it
/// is given: [`write_atomic`] for an output too large to be held in memory first. An
/// error of `fill` leaves `path` as it was.
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn Write) -> Result<()>,
) -> Result<()> {
    let mut t = Transaction::new();
    t.stage_with(path, fill)?;
    t.commit()
}

/// Read a whole text file; a missing or unreadable file is a bad-input error naming it.
pub fn read_text(path: &Path) -> Result<String> {
    // A regular file's text must fit the memory budget (a FIFO or device is read as it
    // comes: its size is not known).
    if let Ok(meta) = fs::metadata(path) {
        if meta.is_file() {
            let origin = path.display().to_string();
            let what = format!(
                "reading this file of {}",
                crate::budget::human(meta.len().into())
            );
            crate::budget::require(meta.len().into(), &origin, Location::Whole, &what)?;
        }
    }
    fs::read_to_string(path).map_err(|e| Error::unreadable(path, &e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn stale_temporaries_are_removed_and_nothing_else() {
        let dir = tempfile::tempdir().unwrap();
        for n in [
            ".start-2.json.10195.3.tmp",
            ".a.b.1.0.tmp",
            ".x.tmp",
            "start-2.json.1.2.tmp",
            ".start.json.12.x.tmp",
            "start-2.json",
        ] {
            fs::write(dir.path().join(n), "x").unwrap();
        }
        fs::create_dir(dir.path().join(".sub.1.2.tmp")).unwrap();
        assert_eq!(remove_stale_temporaries(dir.path()), 2);
        assert_eq!(
            names(dir.path()),
            [
                ".start.json.12.x.tmp",
                ".sub.1.2.tmp",
                ".x.tmp",
                "start-2.json",
                "start-2.json.1.2.tmp"
            ]
        );
        // One this process is writing stays.
        let target = dir.path().join("out.json");
        let tmp = temporary_path(&target);
        fs::write(&tmp, "x").unwrap();
        track(&tmp);
        assert_eq!(remove_stale_temporaries(dir.path()), 0);
        untrack(&tmp);
        assert_eq!(remove_stale_temporaries(dir.path()), 1);
    }

    #[test]
    fn replaces_whole_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "two");
        assert_eq!(names(dir.path()), ["a.txt"]);
    }

    #[test]
    fn a_streamed_write_that_fails_leaves_the_file_as_it_was() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write_atomic_with(&p, |w| w.write_all(b"one").map_err(|e| Error::io(&p, &e))).unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "one");
        let e = write_atomic_with(&p, |w| {
            w.write_all(b"half").map_err(|e| Error::io(&p, &e))?;
            Err(Error::Numerical("stopped".into()))
        })
        .unwrap_err();
        assert!(e.to_string().contains("stopped"), "{e}");
        assert_eq!(fs::read_to_string(&p).unwrap(), "one");
        assert_eq!(names(dir.path()), ["a.txt"]);
    }

    #[test]
    fn failed_write_keeps_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("missing-folder").join("a.txt");
        let e = write_atomic(&p, b"x").unwrap_err();
        assert!(matches!(e, Error::Io { .. }));
        assert!(!p.exists());
    }

    #[test]
    fn a_failed_stage_leaves_earlier_outputs_untouched() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.txt");
        fs::write(&a, "old").unwrap();
        let mut t = Transaction::new();
        t.stage(&a, b"new").unwrap();
        assert!(t.stage(&dir.path().join("no/b.txt"), b"x").is_err());
        drop(t);
        assert_eq!(fs::read_to_string(&a).unwrap(), "old");
        assert_eq!(names(dir.path()), ["a.txt"]);
    }

    #[test]
    fn writes_through_a_symlink_and_keeps_the_link() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("real.txt");
        fs::write(&target, "old").unwrap();
        let link = dir.path().join("link.txt");
        std::os::unix::fs::symlink("real.txt", &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(fs::read_to_string(&target).unwrap(), "new");
        // A dangling link creates its target.
        let dangling = dir.path().join("d.txt");
        std::os::unix::fs::symlink("made.txt", &dangling).unwrap();
        write_atomic(&dangling, b"x").unwrap();
        assert_eq!(
            fs::read_to_string(dir.path().join("made.txt")).unwrap(),
            "x"
        );
    }

    #[test]
    fn writes_a_device_directly() {
        write_atomic(Path::new("/dev/null"), b"x").unwrap();
        let m = fs::metadata("/dev/null").unwrap();
        assert!(!m.is_file(), "/dev/null must stay a device");
    }

    #[test]
    fn long_legal_names_fit_their_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("n".repeat(250));
        write_atomic(&p, b"x").unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "x");
    }

    #[test]
    fn stdout_is_written_directly() {
        write_atomic(Path::new("-"), b"").unwrap();
    }
}
