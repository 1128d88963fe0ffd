//! Helpers shared by the end-to-end tests of the `clamp` command.
#![allow(dead_code)] // each test crate uses the helpers it needs

use std::path::Path;
use std::process::{Command, Output};

/// Run the `clamp` binary built for these tests with `args`.
pub fn clamp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_clamp"))
        .args(args)
        .output()
        .expect("the clamp binary runs")
}

/// Write `text` to `dir/name` and return the path as a string.
pub fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}
