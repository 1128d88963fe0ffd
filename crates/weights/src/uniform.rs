//! The `uniform` weight: every state weighs 1 (plain CLAMP).

use clamp_api::registry::{Builder, Params, Plugin};
use clamp_api::{Result, Weight, WeightContext, WeightFunction};

use crate::clearance::clearance;

/// `w ≡ 1`: every state counts fully, which is plain CLAMP. The clearance is still
/// computed and reported, so a run with uniform weights shows how close the demos came.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Uniform;

impl WeightFunction for Uniform {
    fn weight(&self, state: &[f64], ctx: &WeightContext<'_>) -> Weight {
        Weight {
            clearance: clearance(state, ctx),
            weight: 1.0,
        }
    }
}

fn build(_: &Params) -> Result<Box<dyn WeightFunction>> {
    Ok(Box::new(Uniform))
}

inventory::submit! {
    Plugin::new(
        "uniform",
        "every state weighs 1 (plain CLAMP); the clearance is still reported",
        &[],
        Builder::Weight(build),
    )
}
