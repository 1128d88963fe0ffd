//! A case as the stages see it: [`PreparedCase`] (the case with its index and scene) and
//! how errors name it ([`case_field`]).

use std::sync::Arc;

use super::config::{Case, Variant};
use crate::api::Scene;

/// A case ready to run: its index in the experiment, the case and its scene.
pub struct PreparedCase<'a> {
    /// Index in the experiment's case list.
    pub index: usize,
    /// The case.
    pub case: &'a Case,
    /// Its scene.
    pub scene: Arc<Scene>,
}

/// How errors name `case` as reproduced by `variant`: `variant[2].case[1]`, or
/// `case[1]` for the base variant (`case_grid[1][7]` for a generated case).
pub(super) fn case_field(variant: &Variant, case: &Case) -> String {
    variant.field(&case.field)
}
