//! [`PyPrior`]: a learned Gaussian trajectory prior — its time grid, its mean and
//! covariance rollouts, its transitions `x_{i+1} = Φ x_i + u + w, w ~ N(0, Q)` as arrays,
//! seeded samples, and the prior JSON file `clamp learn` writes.

use std::borrow::Cow;
use std::path::PathBuf;

use clamp::api::{io, GaussMarkovPrior, InputKind, LearnReport};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{matrix, stack, to_numpy, vector};
use crate::errors::{input, IntoPy};

/// A Gaussian trajectory prior over `N + 1` states `[positions; velocities]`.
#[pyclass(name = "Prior", module = "clamp", frozen)]
pub struct PyPrior {
    /// The prior.
    pub prior: GaussMarkovPrior,
    /// How it was learned, when it was learned here.
    pub report: Option<LearnReport>,
}

#[pymethods]
impl PyPrior {
    /// Read a prior JSON file (`clamp learn -o`'s format).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        Ok(PyPrior {
            prior: io::read_prior(&path).py()?,
            report: None,
        })
    }

    /// Parse prior JSON text; `origin` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, origin="prior"))]
    fn from_json(text: &str, origin: &str) -> PyResult<Self> {
        Ok(PyPrior {
            prior: io::parse_prior(text, origin).py()?,
            report: None,
        })
    }

    /// The prior as JSON text, exactly as `clamp learn` writes it.
    fn to_json(&self) -> String {
        io::format_prior(&self.prior)
    }

    /// Write the prior JSON file (whole or not at all).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        io::write_prior(&path, &self.prior).py()
    }

    /// The position coordinates' names.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.prior.names().to_vec()
    }

    /// The `N + 1` times of the grid (s).
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        to_numpy(py, &[self.prior.times().len()], self.prior.times())
    }

    /// The number of steps `N`.
    #[getter]
    fn steps(&self) -> usize {
        self.prior.steps()
    }

    /// The state dimension `D = 2 d`.
    #[getter]
    fn state_dim(&self) -> usize {
        self.prior.state_dim()
    }

    /// The mean `μ0` of the initial state, `(D,)`.
    #[getter]
    fn initial_mean<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let m = self.prior.initial_mean();
        to_numpy(py, &[m.len()], m.as_slice())
    }

    /// The covariance `Σ0` of the initial state, `(D, D)`.
    #[getter]
    fn initial_cov<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        matrix(py, self.prior.initial_cov())
    }

    /// The mean of every state, `(N + 1, D)`: `μ_{i+1} = Φ μ_i + u`.
    #[getter]
    fn mean<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let r = clamp::prior::rollout(&self.prior);
        let d = self.prior.state_dim();
        let data: Vec<f64> = r.means.iter().flat_map(|m| m.iter().copied()).collect();
        to_numpy(py, &[r.means.len(), d], &data)
    }

    /// The covariance of every state, `(N + 1, D, D)`: `Σ_{i+1} = Φ Σ_i Φᵀ + Q`.
    #[getter]
    fn covariances<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let r = clamp::prior::rollout(&self.prior);
        let d = self.prior.state_dim();
        stack(py, &r.covs.iter().collect::<Vec<_>>(), d, d)
    }

    /// The transitions as arrays: `{"phi": (N, D, D), "u": (N, D), "q": (N, D, D)}`.
    #[getter]
    fn transitions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = self.prior.transitions();
        let d = self.prior.state_dim();
        let out = PyDict::new(py);
        out.set_item(
            "phi",
            stack(py, &t.iter().map(|t| &t.phi).collect::<Vec<_>>(), d, d)?,
        )?;
        let u: Vec<f64> = t.iter().flat_map(|t| t.u.iter().copied()).collect();
        out.set_item("u", to_numpy(py, &[t.len(), d], &u)?)?;
        out.set_item(
            "q",
            stack(py, &t.iter().map(|t| &t.q).collect::<Vec<_>>(), d, d)?,
        )?;
        Ok(out)
    }

    /// `n` random trajectories `(n, N + 1, D)`, seeded, from the initial Gaussian or from
    /// `start` (a full state `(D,)`) when given.
    #[pyo3(signature = (n, seed=0, start=None))]
    fn sample<'py>(
        &self,
        py: Python<'py>,
        n: usize,
        seed: u64,
        start: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let start = start
            .filter(|s| !s.is_none())
            .map(|s| vector(s, "start"))
            .transpose()?;
        let prior = &self.prior;
        let samples = py
            .detach(|| clamp::prior::sample(prior, n, seed, start.as_deref()))
            .py()?;
        let (states, d) = (prior.steps() + 1, prior.state_dim());
        let mut data = Vec::with_capacity(n * states * d);
        for s in &samples {
            data.extend_from_slice(s.states().as_slice());
        }
        to_numpy(py, &[n, states, d], &data)
    }

    /// How it was learned (`learner`, `demos`, `regularisations`, `notes`); `None` for a
    /// prior read from a file.
    #[getter]
    fn report<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.report
            .as_ref()
            .map(|r| crate::json::of(py, r))
            .transpose()
    }

    fn __repr__(&self) -> String {
        format!(
            "<Prior over {} ({} steps, {:.3} s)>",
            self.prior.names().join(", "),
            self.prior.steps(),
            self.prior.times().last().copied().unwrap_or(0.0) - self.prior.times()[0]
        )
    }
}

/// The prior an argument gives: a [`PyPrior`] (borrowed: it is immutable) or a path to a
/// prior JSON file (read).
pub fn prior_arg<'a>(obj: &'a Bound<'_, PyAny>) -> PyResult<Cow<'a, GaussMarkovPrior>> {
    if let Ok(p) = obj.cast::<PyPrior>() {
        return Ok(Cow::Borrowed(&p.get().prior));
    }
    if let Ok(path) = obj.extract::<PathBuf>() {
        return io::read_prior(&path).map(Cow::Owned).py();
    }
    Err(input(
        "prior",
        InputKind::WrongType,
        "expected a Prior or the path of a prior JSON file",
    ))
}
