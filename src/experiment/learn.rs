//! Learning a variant's prior: its demos preprocessed onto its grid (before any other
//! work, so that the cases can be checked against that grid), weighed in the rooms they
//! were recorded in, and learned (recording the prior after every update of an
//! incremental learner).

use super::config::{preprocessing, Experiment, Variant};
use super::data::Data;
use crate::api::registry::Registry;
use crate::api::{
    Demonstration, Error, GaussMarkovPrior, LearnReport, Location, PointBody, Result, Scene,
    Trajectory, WeightFunction,
};
use crate::prior::preprocess;

/// What learning produced: the preprocessed demos, their weights, the prior after each
/// update and the learner's report.
pub(super) struct Learning {
    pub trajectories: Vec<Trajectory>,
    pub weights: Vec<Vec<f64>>,
    pub priors: Vec<GaussMarkovPrior>,
    pub report: LearnReport,
}

/// An error of the preprocessing options moved to the variant's `preprocess` field of
/// the experiment file (the library names them `preprocessing: field steps`).
fn relocate(e: Error, exp: &Experiment, variant: &Variant) -> Error {
    match e {
        Error::Input(mut ie) if ie.origin == "preprocessing" => {
            ie.origin = exp.origin.clone();
            if let Location::Field(f) = &ie.location {
                ie.location = Location::Field(variant.field(&format!("preprocess.{f}")));
            }
            if variant.index.is_some() {
                ie.message = format!("{} ({})", ie.message, variant.label());
            }
            Error::Input(ie)
        }
        other => other,
    }
}

/// The data's demos preprocessed with the variant's options: the grid of its prior.
pub(super) fn preprocessed(
    exp: &Experiment,
    data: &Data,
    variant: &Variant,
) -> Result<Vec<Trajectory>> {
    let opts = preprocessing(&variant.choices.preprocess, &exp.origin)?;
    preprocess(&data.demos, &opts).map_err(|e| relocate(e, exp, variant))
}

/// The weight of every state of `trajectories` (preprocessed from `demos`, in order) in
/// the room its demo was recorded in (an empty room when it has none), for a point body.
pub fn weigh_in_rooms(
    weight: &dyn WeightFunction,
    trajectories: &[Trajectory],
    demos: &[Demonstration],
) -> Result<Vec<Vec<f64>>> {
    trajectories
        .iter()
        .zip(demos)
        .map(|(t, demo)| {
            let empty = Scene::empty();
            let scene = demo.scene().map_or(&empty, |s| s.as_ref());
            let body = PointBody::new(t.position_dim(), 0.0);
            Ok(
                crate::weights::weigh_trajectory_from(weight, t, demo.source(), scene, &body)?
                    .into_iter()
                    .map(|w| w.weight)
                    .collect(),
            )
        })
        .collect()
}

/// Weigh the preprocessed demos `trajectories` in their rooms and learn the variant's
/// prior(s).
pub(super) fn learn(
    data: &Data,
    variant: &Variant,
    trajectories: Vec<Trajectory>,
    registry: &Registry,
) -> Result<Learning> {
    let c = &variant.choices;
    let weight = registry.weight(&c.weight)?;
    let weights = weigh_in_rooms(weight.as_ref(), &trajectories, &data.demos)?;
    let learner = registry.learner(&c.learner)?;
    let (priors, report) = match learner.incremental() {
        Some(mut inc) => {
            let mut priors = Vec::new();
            let mut report = LearnReport::default();
            for ((t, w), demo) in trajectories.iter().zip(&weights).zip(&data.demos) {
                inc.assimilate(t, w)
                    .map_err(|e| e.with_origin(demo.source()))?;
                let l = inc.prior()?;
                priors.push(l.prior);
                report = l.report;
            }
            (priors, report)
        }
        None => {
            let l = learner
                .learn(&trajectories, &weights)
                .map_err(|e| crate::prior::name_demo(e, &data.demos))?;
            (vec![l.prior], l.report)
        }
    };
    let mut report = report;
    // Parsed without error before the demos were preprocessed (`preprocessed`).
    if let Ok(opts) = preprocessing(&c.preprocess, "experiment") {
        report.notes.push(crate::prior::preprocess::note(
            &opts,
            &data.demos,
            &trajectories[0],
        ));
    }
    Ok(Learning {
        trajectories,
        weights,
        priors,
        report,
    })
}
