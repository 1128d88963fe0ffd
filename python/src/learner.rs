//! [`PyLearner`]: an incremental learner fed one batch of demonstrations at a time, whose
//! state is the file `clamp learn --state` and `clamp update` read and write (the
//! learner's own state and the `pipeline` section: preprocessing, weight, the reference
//! demo on the grid), so learning can move between Python and the command line.

use std::path::PathBuf;
use std::sync::Mutex;

use clamp::api::io;
use clamp::api::registry::PluginSpec;
use clamp::api::{Error, IncrementalLearner, InputKind, Location, PriorLearner, Trajectory};
use clamp::learner_state::{assimilate, resume, state_text, Pipeline};
use clamp::prior::Preprocessing;
use pyo3::prelude::*;

use crate::errors::{to_py, IntoPy};
use crate::learn::{default_weight, preprocessing};
use crate::prior::PyPrior;
use crate::scene::scene_arg;
use crate::spec::spec_or;

/// An incremental learner (`learner="incremental"` by default): `update(demos)` assimilates
/// demonstrations, `prior` is the prior of all so far.
#[pyclass(name = "Learner", module = "clamp")]
pub struct PyLearner {
    inc: Mutex<Box<dyn IncrementalLearner>>,
    learner: Box<dyn PriorLearner>,
    name: String,
    opts: Preprocessing,
    weight: PluginSpec,
    reference: Option<Trajectory>,
}

#[pymethods]
impl PyLearner {
    #[new]
    #[pyo3(signature = (learner=None, weight=None, align=None, velocity=None, steps=None,
        band=None, smooth_window=None, duration=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        learner: Option<&Bound<'_, PyAny>>,
        weight: Option<&Bound<'_, PyAny>>,
        align: Option<&str>,
        velocity: Option<&str>,
        steps: Option<usize>,
        band: Option<usize>,
        smooth_window: Option<f64>,
        duration: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let spec = spec_or(learner, "learner", "incremental")?;
        let registry = clamp::registry().py()?;
        let built = registry.learner(&spec).py()?;
        let Some(inc) = built.incremental() else {
            return Err(to_py(Error::input(
                "learner",
                Location::Whole,
                InputKind::InvalidValue,
                format!(
                    "learner `{}` is not incremental and has no state; use learner=\"incremental\"",
                    spec.name
                ),
            )));
        };
        let weight = spec_or(weight, "weight", default_weight(true))?;
        registry.weight(&weight).py()?;
        Ok(PyLearner {
            inc: Mutex::new(inc),
            learner: built,
            name: spec.name,
            opts: preprocessing(align, velocity, steps, band, smooth_window, duration)?,
            weight,
            reference: None,
        })
    }

    /// Assimilate demonstrations (a list, as `learn` takes them) recorded in `scene`;
    /// the first call's first demo sets the time grid.
    #[pyo3(signature = (demos, scene=None, names=None))]
    fn update(
        &mut self,
        py: Python<'_>,
        demos: &Bound<'_, PyAny>,
        scene: Option<&Bound<'_, PyAny>>,
        names: Option<Vec<String>>,
    ) -> PyResult<()> {
        let demos = crate::demos::demos(demos, "demos", names)?;
        let scene = scene_arg(scene)?;
        let weight = clamp::registry().py()?.weight(&self.weight).py()?;
        let (opts, reference) = (self.opts, self.reference.clone());
        let inc = self.inc.get_mut().unwrap_or_else(|e| e.into_inner());
        let first = py
            .detach(|| -> clamp::api::Result<Option<Trajectory>> {
                let trajectories = match &reference {
                    None => clamp::prior::preprocess(&demos, &opts)?,
                    Some(r) => clamp::prior::preprocess_onto(r, &demos, &opts)?,
                };
                let weights = clamp::weights::weigh_preprocessed(
                    weight.as_ref(),
                    &demos,
                    &trajectories,
                    &scene,
                )?;
                assimilate(inc.as_mut(), &demos, &trajectories, &weights)?;
                Ok(trajectories.into_iter().next())
            })
            .py()?;
        if self.reference.is_none() {
            self.reference = first;
        }
        Ok(())
    }

    /// The number of demonstrations assimilated.
    #[getter]
    fn count(&self) -> usize {
        self.lock().count()
    }

    /// The prior of everything assimilated so far.
    #[getter]
    fn prior(&self) -> PyResult<PyPrior> {
        let learned = self.lock().prior().py()?;
        Ok(PyPrior {
            prior: learned.prior,
            report: Some(learned.report),
        })
    }

    /// The state as the JSON text `clamp learn --state` writes (one line).
    fn state_json(&self) -> PyResult<String> {
        let Some(reference) = &self.reference else {
            return Err(to_py(Error::input(
                "state",
                Location::Whole,
                InputKind::TooFewRows,
                "no demonstrations assimilated yet: nothing to save",
            )));
        };
        let pipeline = Pipeline::new(self.opts, &self.weight, reference);
        state_text(self.learner.as_ref(), self.lock().as_ref(), &pipeline).py()
    }

    /// Write the state file (`clamp update --state` resumes it).
    fn save_state(&self, path: PathBuf) -> PyResult<()> {
        io::write_atomic(&path, self.state_json()?.as_bytes()).py()
    }

    /// Resume a state file written by `save_state`, `clamp learn --state` or `clamp update`.
    #[staticmethod]
    fn load_state(path: PathBuf) -> PyResult<Self> {
        let origin = path.display().to_string();
        let r = resume(&io::read_text(&path).py()?, &origin).py()?;
        Ok(PyLearner {
            inc: Mutex::new(r.inc),
            learner: r.learner,
            name: r.name,
            opts: r.pipeline.preprocessing,
            weight: r.pipeline.weight_spec(&origin),
            reference: Some(r.reference),
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "<Learner {} after {} demos>",
            self.name,
            self.lock().count()
        )
    }
}

impl PyLearner {
    fn lock(&self) -> std::sync::MutexGuard<'_, Box<dyn IncrementalLearner>> {
        self.inc.lock().unwrap_or_else(|e| e.into_inner())
    }
}
