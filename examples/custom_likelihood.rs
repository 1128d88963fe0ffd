//! A new likelihood event written outside clamp's crates, registered with `inventory`, and
//! used from an experiment config — the way a downstream crate extends clamp.
//!
//! The event `ceiling` keeps the end effector below a height: for every state, the hinge
//! `h = max(0, z − height)` with standard deviation `sigma`. Run it with
//!
//! ```sh
//! cargo run --release --example custom_likelihood
//! ```
//!
//! which reproduces the built-in placing skill (lifting over a crate) under a ceiling and
//! prints how high the path goes with and without it.

use clamp::api::nalgebra::DMatrix;
use clamp::api::registry::{Builder, ParamDefault, ParamSpec, ParamType, Params, Plugin};
use clamp::api::{
    EventContext, Factor, FactorStructure, HingeRows, Likelihood, NoiseModel, Result,
};
use clamp::experiment::{run, Experiment};

/// The event: a ceiling at `height` (m) on the third position coordinate.
struct Ceiling {
    height: f64,
    sigma: f64,
}

/// One hinge factor on one state.
struct CeilingFactor {
    key: [usize; 1],
    height: f64,
    noise: NoiseModel,
}

impl HingeRows for CeilingFactor {
    fn arguments(&self, states: &DMatrix<f64>, values: &mut [f64], jacobians: &mut [DMatrix<f64>]) {
        values[0] = states[(2, self.key[0])] - self.height;
        jacobians[0].fill(0.0);
        jacobians[0][(0, 2)] = 1.0;
    }
}

impl Factor for CeilingFactor {
    fn kind(&self) -> &str {
        "ceiling"
    }

    fn keys(&self) -> &[usize] {
        &self.key
    }

    fn dim(&self) -> usize {
        1
    }

    fn noise(&self) -> &NoiseModel {
        &self.noise
    }

    // Its one row is a hinge `max(0, z − height)`: declared, so the solvers skip it
    // where it is off and model it one-sided when a step runs into it.
    fn structure(&self) -> FactorStructure<'_> {
        FactorStructure::Hinge(self)
    }

    fn evaluate(
        &self,
        states: &DMatrix<f64>,
        residual: &mut [f64],
        jacobians: Option<&mut [DMatrix<f64>]>,
    ) {
        let z = states[(2, self.key[0])];
        let active = z > self.height;
        residual[0] = if active { z - self.height } else { 0.0 };
        if let Some(j) = jacobians {
            j[0].fill(0.0);
            if active {
                j[0][(0, 2)] = 1.0;
            }
        }
    }
}

impl Likelihood for Ceiling {
    fn factors(&self, ctx: &EventContext<'_>) -> Result<Vec<Box<dyn Factor>>> {
        Ok((0..ctx.times.len())
            .map(|i| {
                Box::new(CeilingFactor {
                    key: [i],
                    height: self.height,
                    noise: NoiseModel::isotropic(self.sigma),
                }) as Box<dyn Factor>
            })
            .collect())
    }
}

fn build(p: &Params) -> Result<Box<dyn Likelihood>> {
    Ok(Box::new(Ceiling {
        height: p.f64("height")?,
        sigma: p.positive("sigma")?,
    }))
}

inventory::submit! {
    Plugin::new(
        "ceiling",
        "keeps the end effector below a height (hinge on z)",
        &[
            ParamSpec::new("height", ParamType::Float, ParamDefault::Required, "largest height z (m)"),
            ParamSpec::new("sigma", ParamType::Float, ParamDefault::Float(0.005), "standard deviation of the hinge (m, > 0)"),
        ],
        Builder::Likelihood(build),
    )
}

const EXPERIMENT: &str = r#"
name = "placing-under-a-ceiling"
learner = "batch"
weight = "uniform"
[data]
scenario = "placing"
demos = 3
[preprocess]
steps = 40
[[case]]
name = "free"
scene = "clean"
[[case]]
name = "ceiling"
scene = "clean"
events = [{ name = "ceiling", height = 0.12 }]
"#;

fn main() -> Result<()> {
    let registry = clamp::registry()?;
    let exp = Experiment::parse(
        EXPERIMENT,
        "custom_likelihood.rs",
        std::path::Path::new("."),
        registry,
    )?;
    let out = std::env::temp_dir().join(format!("clamp-custom-likelihood-{}", std::process::id()));
    let outcome = run(&exp, &out, None, registry)?;
    for case in &outcome.variants[0].cases {
        let top = (0..case.trajectory.len())
            .map(|i| case.trajectory.position(i)[2])
            .fold(f64::MIN, f64::max);
        println!("{:<8} highest z = {top:.3} m", case.case);
    }
    std::fs::remove_dir_all(&out).ok();
    Ok(())
}
