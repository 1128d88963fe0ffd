//! The built-in experiment of `clamp run` without a file: the paper's reaching skill,
//! learned with and without importance weights, reproduced from two starts in three rooms.

/// The name the built-in experiment reports as its origin.
pub const BUILTIN_NAME: &str = "<built-in reaching experiment>";

/// The built-in experiment (the same as `examples/reaching.toml`).
pub const BUILTIN_REACHING: &str = include_str!("../../examples/reaching.toml");
