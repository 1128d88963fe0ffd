//! `remove_temporaries` (what the binary's signal handler calls) removes every staged,
//! uncommitted file. Alone in its test binary: it removes the process's temporaries.

use std::fs;

use clamp_api::io::{remove_temporaries, Transaction};

#[test]
fn remove_temporaries_removes_uncommitted_ones() {
    let dir = tempfile::tempdir().unwrap();
    let mut t = Transaction::new();
    t.stage(&dir.path().join("a.txt"), b"x").unwrap();
    t.stage(&dir.path().join("b.txt"), b"y").unwrap();
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 2);
    remove_temporaries();
    assert_eq!(fs::read_dir(dir.path()).unwrap().count(), 0);
    // The commit after a cleanup fails (its temporaries are gone) and writes nothing.
    assert!(t.commit().is_err());
    assert!(!dir.path().join("a.txt").exists());
}
