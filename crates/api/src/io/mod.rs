//! Readers and writers of the files people exchange (DESIGN.md, "Files people exchange").
//! Every reader names the file and the line or field of the first problem; every writer
//! writes whole or not at all.

mod atomic;
mod demo_csv;
mod files;
mod json_budget;
mod json_text;
mod prior_json;
mod scene_toml;
mod table;
mod toml_text;
mod trajectory_csv;

pub use atomic::{
    read_text, remove_stale_temporaries, remove_temporaries, resolve_target, write_atomic,
    write_atomic_with, Transaction,
};
pub use demo_csv::{
    format_demonstration, parse_demonstration, read_demonstration, write_demonstration,
};
pub use files::FilePlan;
pub use json_text::{check_format, from_value, matrix, parse_json, rows};
pub use prior_json::{
    format_prior, parse_prior, prior_from_json, prior_to_json, read_prior, write_prior,
    PRIOR_FORMAT, PRIOR_VERSION,
};
pub use scene_toml::{format_scene, parse_scene, read_scene, write_scene};
pub use toml_text::{deny_unknown, float, float_list, floats, parse_toml, string, table};
pub use trajectory_csv::{
    check_readable, format_trajectory, parse_trajectory, read_trajectory, write_trajectory,
};
