//! Experiments (`clamp run`): one TOML file names the data, the learning and reproduction
//! choices, the reproduction cases and `[[variant]]` overrides; every variant runs on the
//! same data and cases, and the outputs compare them.

mod arm_case;
mod body;
mod builtin;
mod config;
mod data;
mod figures;
mod merge;
mod metrics;
mod outputs;
mod pipeline;
mod resolved;
mod run;

pub use body::{build_body, point_radius};
pub use builtin::{BUILTIN_NAME, BUILTIN_REACHING};
pub use config::{Case, Choices, DataSource, Experiment, Outputs, Variant, TOP_KEYS, VARIANT_KEYS};
pub use data::Data;
pub use figures::write_figures;
pub use merge::merge;
pub use metrics::{path_metrics, PathMetrics};
pub use outputs::{metrics_json, slug, summary_md, write_outputs, METRICS_FORMAT};
pub use pipeline::{
    preprocessing, run_variant, CaseOutcome, PreparedCase, PriorMetrics, VariantOutcome,
};
pub use resolved::resolved_toml;
pub use run::{run, RunOutcome, Shard};
