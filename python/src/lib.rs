//! # clamp for Python
//!
//! The Python module `clamp`: the pipeline of the `clamp` command line — learn a
//! Gaussian trajectory prior from demonstrations, weigh them, reproduce the skill by MAP
//! inference for a point or a whole arm, forward and inverse kinematics, experiments —
//! on numpy arrays, calling the root crate's public API (the same code as the command
//! line, so the same inputs give the same numbers). Plugins are named as on the command
//! line (`"NAME:key=value,..."` or a dict); bad input raises [`errors::InputError`]
//! (a `ValueError`) with the command line's message; the GIL is released while
//! learning and solving. Built by maturin (`pip install ./python`).

mod arrays;
mod demos;
mod errors;
mod json;
mod kinematics;
mod learn;
mod learner;
mod misc;
mod prior;
mod reproduce;
mod scene;
mod spec;

use pyo3::prelude::*;

/// The `clamp` module.
#[pymodule]
#[pyo3(name = "clamp")]
fn clamp_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("InputError", py.get_type::<errors::InputError>())?;
    m.add("NumericalError", py.get_type::<errors::NumericalError>())?;
    m.add_class::<scene::PyObstacle>()?;
    m.add_class::<scene::PyBox>()?;
    m.add_class::<scene::PySphere>()?;
    m.add_class::<scene::PyCylinder>()?;
    m.add_class::<scene::PyCapsule>()?;
    m.add_class::<scene::PyScene>()?;
    m.add_class::<prior::PyPrior>()?;
    m.add_class::<learner::PyLearner>()?;
    m.add_class::<reproduce::PyReproduction>()?;
    m.add_function(wrap_pyfunction!(learn::learn, m)?)?;
    m.add_function(wrap_pyfunction!(learn::weights, m)?)?;
    m.add_function(wrap_pyfunction!(reproduce::reproduce, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::fk, m)?)?;
    m.add_function(wrap_pyfunction!(kinematics::ik, m)?)?;
    m.add_function(wrap_pyfunction!(misc::plugins, m)?)?;
    m.add_function(wrap_pyfunction!(misc::run, m)?)?;
    Ok(())
}
