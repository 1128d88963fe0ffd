//! Experiments (`clamp run`): one TOML file names the data, the learning and reproduction
//! choices, the reproduction cases and `[[variant]]` overrides; every variant runs on the
//! same data and cases, and the outputs compare them.

mod builtin;
mod case;
mod config;
mod data;
mod difference;
mod figures;
mod finished;
mod folder;
mod layout;
mod learn;
mod merge;
mod metrics;
mod outcome;
mod outputs;
mod pipeline;
mod records;
mod reproduce;
mod resolved;
mod run;
mod summary;

pub use builtin::{BUILTIN_NAME, BUILTIN_REACHING};
pub use case::PreparedCase;
pub use config::{
    preprocessing, Case, Choices, DataSource, Experiment, Outputs, Variant, TOP_KEYS, VARIANT_KEYS,
};
pub use data::Data;
pub use figures::{write_figures, Drawn, DrawnCase};
pub use finished::FinishedCase;
pub use folder::{Folder, MARKER_FORMAT};
pub use layout::{
    CaseFiles, Facts, Layout, PlotFiles, VariantFiles, VariantPlots, WorkFiles, MARKER, NAME_MAX,
};
pub use learn::weigh_in_rooms;
pub use merge::merge;
pub use metrics::{path_metrics, PathMetrics};
pub use outcome::{CaseOutcome, PriorMetrics, VariantOutcome};
pub use outputs::{metrics_text, slug, weights_csv, write_outputs, METRICS_FORMAT};
pub use records::{config_hash, RECORD_FORMAT, WORK_DIR};
pub use resolved::resolved_toml;
pub use run::{run, run_with, RunOptions, RunOutcome, Shard};
pub use summary::{summary_md, Summary};
