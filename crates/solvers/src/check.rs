//! The check every solver makes on its input: the initial guess fits the graph and is
//! finite.

use clamp_api::{Error, FactorGraph, InputKind, Location, Result};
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
