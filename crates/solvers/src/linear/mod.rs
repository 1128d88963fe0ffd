//! The linear algebra of a Gauss-Newton step: the sparse normal equations
//! [`NormalEquations`] (pattern, slot table, assembly) and their factorisation, by the
//! block-tridiagonal kernel (`banded`) when every factor touches at most two consecutive
//! states, else by faer's sparse Cholesky.

pub(crate) mod banded;
pub mod normal;

pub use normal::NormalEquations;
