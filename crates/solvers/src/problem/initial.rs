//! The default initial guess: the exact Gaussian conditioning of the prior on the
//! quadratic (affine) events, i.e. the minimiser of the factors declared
//! [`clamp_api::FactorStructure::Affine`]. When nothing collides it is itself the answer.

use clamp_api::{Error, FactorGraph, Result};
use nalgebra::DMatrix;

use crate::linear::NormalEquations;
use crate::linearize::Linearization;

/// The minimiser of the affine factors of `graph` (one sparse solve, plus one step of
/// iterative refinement), as `D × (N+1)` states.
pub fn conditional_mean(graph: &FactorGraph) -> Result<DMatrix<f64>> {
    let mask: Vec<bool> = graph
        .factors
        .iter()
        .map(|f| f.structure().is_affine())
        .collect();
    let mut ne = NormalEquations::new(graph, mask.clone())?;
    let mut lin = Linearization::new(graph);
    let mut x = DMatrix::zeros(graph.state_dim, graph.num_states);
    let mut step = vec![0.0; ne.size()];
    for pass in 0..2 {
        lin.evaluate(graph, &x, Some(&mask), true);
        ne.assemble(graph, &lin);
        if pass == 0 && !ne.factor(0.0, 0.0) {
            return Err(Error::Numerical(
                "the quadratic part of the problem is not positive definite \
                     (does the graph hold the prior's factors?)"
                    .into(),
            ));
        }
        ne.solve_step(&mut step);
        for (xi, s) in x.iter_mut().zip(&step) {
            *xi += s;
        }
    }
    if x.iter().any(|v| !v.is_finite()) {
        return Err(Error::Numerical(
            "the conditional mean is not finite".into(),
        ));
    }
    Ok(x)
}
