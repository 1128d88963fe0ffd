//! `learn` and `weights`: the pipeline of `clamp learn` and `clamp weights` on
//! demonstrations given as arrays or paths — preprocessing, importance weights, the
//! learner — with the same defaults (weight `obstacle-hinge` with a scene, `uniform`
//! without; learner `batch`), the GIL released while the work runs.

use std::sync::Arc;

use clamp::api::{Body, BodyContext, PointBody, Result, Scene};
use clamp::prior::{Align, Duration, Preprocessing, VelocitySource};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::arrays::to_numpy;
use crate::errors::IntoPy;
use crate::prior::PyPrior;
use crate::scene::scene_arg;
use crate::spec::{spec, spec_or};

/// The preprocessing options of the keywords (the command line's flags).
pub fn preprocessing(
    align: Option<&str>,
    velocity: Option<&str>,
    steps: Option<usize>,
    band: Option<usize>,
    smooth_window: Option<f64>,
    duration: Option<&Bound<'_, PyAny>>,
) -> PyResult<Preprocessing> {
    let duration = match duration.filter(|d| !d.is_none()) {
        None => Duration::default(),
        Some(d) => match d.extract::<f64>() {
            Ok(s) => Duration::parse(&s.to_string(), "duration").py()?,
            Err(_) => Duration::parse(&d.extract::<String>()?, "duration").py()?,
        },
    };
    Ok(Preprocessing {
        align: align
            .map_or(Ok(Align::None), |s| Align::parse(s, "align"))
            .py()?,
        velocity: VelocitySource::parse_or_auto(velocity, "velocity").py()?,
        steps,
        band,
        smooth_window,
        duration,
    })
}

/// Learn a prior from demonstrations (`clamp learn`).
#[pyfunction]
#[pyo3(signature = (demos, scene=None, learner=None, weight=None, align=None, velocity=None,
    steps=None, band=None, smooth_window=None, duration=None, names=None))]
#[allow(clippy::too_many_arguments)]
pub fn learn(
    py: Python<'_>,
    demos: &Bound<'_, PyAny>,
    scene: Option<&Bound<'_, PyAny>>,
    learner: Option<&Bound<'_, PyAny>>,
    weight: Option<&Bound<'_, PyAny>>,
    align: Option<&str>,
    velocity: Option<&str>,
    steps: Option<usize>,
    band: Option<usize>,
    smooth_window: Option<f64>,
    duration: Option<&Bound<'_, PyAny>>,
    names: Option<Vec<String>>,
) -> PyResult<PyPrior> {
    let with_scene = scene.is_some_and(|s| !s.is_none());
    let learner_spec = spec_or(learner, "learner", "batch")?;
    let weight_spec = spec_or(weight, "weight", default_weight(with_scene))?;
    let opts = preprocessing(align, velocity, steps, band, smooth_window, duration)?;
    let registry = clamp::registry().py()?;
    let learner = registry.learner(&learner_spec).py()?;
    let weight = registry.weight(&weight_spec).py()?;
    let demos = crate::demos::demos(demos, "demos", names)?;
    let scene = scene_arg(scene)?;
    let learned = py
        .detach(|| -> Result<_> {
            let trajectories = clamp::prior::preprocess(&demos, &opts)?;
            let weights =
                clamp::weights::weigh_preprocessed(weight.as_ref(), &demos, &trajectories, &scene)?;
            let mut learned = learner
                .learn(&trajectories, &weights)
                .map_err(|e| clamp::prior::name_demo(e, &demos))?;
            let note = clamp::prior::preprocess::note(&opts, &demos, &trajectories[0]);
            learned.report.notes.push(note);
            Ok(learned)
        })
        .py()?;
    Ok(PyPrior {
        prior: learned.prior,
        report: Some(learned.report),
    })
}

/// The default weight of `clamp learn`: the paper's obstacle hinge with a scene,
/// `uniform` without one.
pub fn default_weight(with_scene: bool) -> &'static str {
    if with_scene {
        "obstacle-hinge"
    } else {
        "uniform"
    }
}

/// The importance weight of every sample of every demonstration in `scene`
/// (`clamp weights`): one dict per demo with arrays `t`, `d` (clearance, m) and `w`.
#[pyfunction]
#[pyo3(signature = (demos, scene, weight=None, body=None, radius=0.0, names=None))]
pub fn weights<'py>(
    py: Python<'py>,
    demos: &Bound<'py, PyAny>,
    scene: &Bound<'py, PyAny>,
    weight: Option<&Bound<'py, PyAny>>,
    body: Option<&Bound<'py, PyAny>>,
    radius: f64,
    names: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyList>> {
    if !(radius.is_finite() && radius >= 0.0) {
        return Err(crate::errors::to_py(clamp::api::Error::input(
            "radius",
            clamp::api::Location::Whole,
            clamp::api::InputKind::InvalidValue,
            format!("found {radius}, expected a finite radius ≥ 0 (m)"),
        )));
    }
    let registry = clamp::registry().py()?;
    let weight_spec = spec_or(weight, "weight", default_weight(true))?;
    let weight = registry.weight(&weight_spec).py()?;
    let body_spec = body
        .filter(|b| !b.is_none())
        .map(|b| spec(b, "body"))
        .transpose()?;
    let demos = crate::demos::demos(demos, "demos", names)?;
    let scene: Arc<Scene> = scene_arg(Some(scene))?;
    let all = py
        .detach(|| -> Result<Vec<_>> {
            demos
                .iter()
                .map(|demo| {
                    let ctx = BodyContext {
                        position_dim: demo.position_dim(),
                    };
                    let body: Box<dyn Body> = match &body_spec {
                        Some(spec) => registry.body(spec, &ctx)?,
                        None => Box::new(PointBody::new(ctx.position_dim, radius)),
                    };
                    clamp::weights::weigh_demonstration_with(
                        weight.as_ref(),
                        demo,
                        scene.as_ref(),
                        body.as_ref(),
                    )
                })
                .collect()
        })
        .py()?;
    let out = PyList::empty(py);
    for (demo, w) in demos.iter().zip(all) {
        let d = PyDict::new(py);
        let n = demo.len();
        d.set_item("t", to_numpy(py, &[n], demo.times())?)?;
        let c: Vec<f64> = w.iter().map(|w| w.clearance).collect();
        let v: Vec<f64> = w.iter().map(|w| w.weight).collect();
        d.set_item("d", to_numpy(py, &[n], &c)?)?;
        d.set_item("w", to_numpy(py, &[n], &v)?)?;
        out.append(d)?;
    }
    Ok(out)
}
