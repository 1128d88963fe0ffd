//! The learner state file that `clamp learn --state` writes, `clamp update` resumes and
//! the Python `Learner` saves and loads: the incremental learner's own state (its
//! `format`, `version`, `learner`, `params` and sufficient statistics) and a `pipeline`
//! section ([`Pipeline`]: the preprocessing, the weight and the reference demo on the
//! grid), so that demos added later are treated exactly as the first ones. One writer
//! ([`state_text`]) and one reader ([`resume`]) for every front end.

use serde::{Deserialize, Serialize};

use crate::api::io::{self, matrix, rows};
use crate::api::registry::PluginSpec;
use crate::api::{
    Demonstration, Error, IncrementalLearner, InputKind, Location, PriorLearner, Result,
    Trajectory, WeightFunction,
};
use crate::prior::Preprocessing;

/// The part of a learner state file that the pipeline owns (not the learner).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pipeline {
    /// Preprocessing options.
    pub preprocessing: Preprocessing,
    /// The weight plugin's name.
    pub weight: String,
    /// Its parameters as given.
    pub weight_params: toml::Table,
    /// Whether the parameters are command-line text.
    pub weight_textual: bool,
    /// The reference demo on the grid: row-major `D × (N+1)` states.
    pub reference: Vec<Vec<f64>>,
}

impl Pipeline {
    /// The pipeline of demos preprocessed with `preprocessing` onto the grid of
    /// `reference` (the first preprocessed demo) and weighed by `weight`.
    pub fn new(preprocessing: Preprocessing, weight: &PluginSpec, reference: &Trajectory) -> Self {
        Pipeline {
            preprocessing,
            weight: weight.name.clone(),
            weight_params: weight.table.clone(),
            weight_textual: weight.textual,
            reference: rows(reference.states()),
        }
    }

    /// The weight plugin it names, with its parameters as given; `origin` is the state
    /// file.
    pub fn weight_spec(&self, origin: &str) -> PluginSpec {
        PluginSpec {
            name: self.weight.clone(),
            table: self.weight_params.clone(),
            origin: origin.to_string(),
            prefix: "pipeline.weight_params".into(),
            textual: self.weight_textual,
        }
    }

    /// The weight function it names; `origin` is the state file.
    pub fn weight(&self, origin: &str) -> Result<Box<dyn WeightFunction>> {
        crate::registry()?.weight(&self.weight_spec(origin))
    }

    /// The reference trajectory on the grid of `names` and `times`.
    pub fn reference(&self, names: &[String], times: &[f64], origin: &str) -> Result<Trajectory> {
        let m = matrix(&self.reference, origin, "pipeline.reference")?;
        Trajectory::new(names.to_vec(), times.to_vec(), m).map_err(|e| {
            Error::input(
                origin,
                Location::Field("pipeline.reference".into()),
                InputKind::WrongShape,
                e.to_string(),
            )
        })
    }
}

/// Assimilate every preprocessed demo into `inc`; a refused one is named by its source.
pub fn assimilate(
    inc: &mut dyn IncrementalLearner,
    demos: &[Demonstration],
    trajectories: &[Trajectory],
    weights: &[Vec<f64>],
) -> Result<()> {
    for ((t, w), demo) in trajectories.iter().zip(weights).zip(demos) {
        inc.assimilate(t, w)
            .map_err(|e| e.with_origin(demo.source()))?;
    }
    Ok(())
}

/// Refuse to write a learner state that could not be read back (numbers that overflowed
/// while assimilating): `learner` resumes it first, as the reader will.
pub fn reads_back(learner: &dyn PriorLearner, state: &serde_json::Value) -> Result<()> {
    match learner.resume(state, "the new learner state") {
        Some(Err(e)) => Err(Error::Numerical(format!(
            "the learner state after assimilating the demos would not read back ({e}); \
             nothing written"
        ))),
        _ => Ok(()),
    }
}

/// The text of the state file of `inc` (built by `learner`) with `pipeline`: one line of
/// JSON; an `Err` where it would not read back ([`reads_back`]).
pub fn state_text(
    learner: &dyn PriorLearner,
    inc: &dyn IncrementalLearner,
    pipeline: &Pipeline,
) -> Result<String> {
    let mut state = inc.state();
    reads_back(learner, &state)?;
    state["pipeline"] = serde_json::to_value(pipeline).expect("pipeline serialises");
    let mut text = serde_json::to_string(&state).expect("state serialises");
    text.push('\n');
    Ok(text)
}

/// A learner state file read back, ready for more demos.
pub struct Resumed {
    /// The learner's name, as the state records it.
    pub name: String,
    /// The learner it names (its defaults; the state holds its parameters).
    pub learner: Box<dyn PriorLearner>,
    /// The incremental learner, resumed.
    pub inc: Box<dyn IncrementalLearner>,
    /// The pipeline section.
    pub pipeline: Pipeline,
    /// The reference demo on the prior's grid.
    pub reference: Trajectory,
}

/// Resume the state file text `text`; `origin` (the file) names it in errors.
pub fn resume(text: &str, origin: &str) -> Result<Resumed> {
    let value = io::parse_json(text, origin)?;
    io::check_format(
        &value,
        origin,
        crate::prior::STATE_FORMAT,
        &[crate::prior::STATE_VERSION],
    )?;
    let name = value
        .get("learner")
        .and_then(|v| v.as_str())
        .unwrap_or("incremental")
        .to_string();
    let learner = crate::registry()?.learner(&PluginSpec::named(&name, origin))?;
    let inc = learner.resume(&value, origin).ok_or_else(|| {
        Error::input(
            origin,
            Location::Field("learner".into()),
            InputKind::InvalidValue,
            format!("learner `{name}` cannot resume a state"),
        )
    })??;
    let Some(pipeline) = value.get("pipeline") else {
        return Err(Error::input(
            origin,
            Location::Field("pipeline".into()),
            InputKind::MissingField,
            "expected the pipeline section that `clamp learn --state` writes",
        ));
    };
    let pipeline: Pipeline = io::from_value(pipeline.clone(), origin)?;
    let before = inc.prior()?;
    let reference = pipeline.reference(before.prior.names(), before.prior.times(), origin)?;
    Ok(Resumed {
        name,
        learner,
        inc,
        pipeline,
        reference,
    })
}
