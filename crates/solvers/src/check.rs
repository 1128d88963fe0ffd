//! The checks every solver makes: the initial guess fits the graph and is finite, and
//! its parameters are in their ranges.

use clamp_api::{Error, FactorGraph, InputKind, Location, Result};

/// A parameter out of its range: the field and what was expected.
pub(crate) type FieldProblem = (&'static str, String);

/// The first of `fields` that is not a finite value `≥ 0`.
pub(crate) fn non_negative(
    fields: &[(&'static str, f64)],
) -> std::result::Result<(), FieldProblem> {
    match fields.iter().find(|(_, v)| !(v.is_finite() && *v >= 0.0)) {
        Some(&(name, v)) => Err((name, format!("found {v}, expected a finite value ≥ 0"))),
        None => Ok(()),
    }
}

/// A field problem of the parameters of `solver` made in code, as bad input.
pub(crate) fn parameter_error(solver: &str, (field, msg): FieldProblem) -> Error {
    Error::input(
        format!("{solver} parameters"),
        Location::Field(field.into()),
        InputKind::InvalidValue,
        msg,
    )
}
use nalgebra::DMatrix;

/// `initial` must be `D × (N+1)` and finite.
pub fn check_initial(graph: &FactorGraph, initial: &DMatrix<f64>) -> Result<()> {
    if initial.nrows() != graph.state_dim || initial.ncols() != graph.num_states {
        return Err(Error::input(
            "initial guess",
            Location::Whole,
            InputKind::WrongShape,
            format!(
                "found {}×{}, expected {}×{} (state dimension × states)",
                initial.nrows(),
                initial.ncols(),
                graph.state_dim,
                graph.num_states
            ),
        ));
    }
    if let Some(k) = initial.iter().position(|v| !v.is_finite()) {
        return Err(Error::input(
            "initial guess",
            Location::Field(format!(
                "states[{}][{}]",
                k / graph.state_dim,
                k % graph.state_dim
            )),
            InputKind::NonFinite,
            "expected finite states",
        ));
    }
    Ok(())
}
