//! [`Factor`]: one term `½‖W h(x)‖²` of the MAP objective, as GTSAM's noise-model factors.

use nalgebra::DMatrix;

use crate::noise::NoiseModel;

/// How a solver that handles constraints (an SQP) may enforce a factor as hard
/// constraints instead of as a cost. Solvers without constraints ignore it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ConstraintKind {
    /// `h(x) = 0`: the residual itself is held at zero (start, goal).
    Equality,
    /// `g(x) ≥ margin` row by row, with the clearance `g` (signed distance minus sphere
    /// radius, one row per residual row) from [`Factor::clearance`]; the margin is the
    /// solver's choice.
    Clearance,
}

/// A factor of the MAP problem. It owns its keys (the state indices it touches), returns
/// its *unwhitened* residual and, when asked, one Jacobian per key; its [`NoiseModel`]
/// whitens both. Solvers know factors only through this trait.
pub trait Factor: Send + Sync {
    /// A short name of the kind of factor (`"prior"`, `"start"`, `"collision-hinge"`, ...),
    /// used to split the final cost by kind.
    fn kind(&self) -> &str;

    /// The state indices this factor reads, in the order of the Jacobians.
    fn keys(&self) -> &[usize];

    /// Residual dimension.
    fn dim(&self) -> usize;

    /// The noise model that whitens residual and Jacobians.
    fn noise(&self) -> &NoiseModel;

    /// Whether the residual is affine in the states (then Gauss-Newton is exact for it).
    fn is_linear(&self) -> bool {
        false
    }

    /// Whether every residual row that evaluates to exactly zero also has an all-zero
    /// Jacobian row (a hinge's inactive rows), so solvers may skip such rows when they
    /// assemble the normal equations. The default, `false`, promises nothing.
    fn zero_rows_are_inactive(&self) -> bool {
        false
    }

    /// Whether (and how) a constrained solver may enforce this factor as hard constraints.
    /// The default, `None`, keeps it a cost for every solver.
    fn constraint_kind(&self) -> Option<ConstraintKind> {
        None
    }

    /// For [`ConstraintKind::Clearance`] factors: the clearance `g(x)` of every row into
    /// `values` (`dim()` long), wanted `≥` a margin, and when asked its Jacobians
    /// (`keys().len()` matrices of `dim() × D`). Other factors are never asked; the
    /// default leaves the outputs untouched.
    fn clearance(
        &self,
        _states: &DMatrix<f64>,
        _values: &mut [f64],
        _jacobians: Option<&mut [DMatrix<f64>]>,
    ) {
    }

    /// For a factor whose rows are hinges `h_i = max(0, a_i(x))` (its zero rows are
    /// inactive, [`Factor::zero_rows_are_inactive`]): the unwhitened arguments `a_i(x)`
    /// of every row into `values` (`dim()` long; negative where a row is off: how far it
    /// is from switching on) and their Jacobians into `jacobians` (`keys().len()`
    /// matrices of `dim() × D`). Returns whether it did: the default returns `false` and
    /// leaves the outputs untouched, and a solver then models the factor by its
    /// residual alone. Gauss-Newton asks for the hinges a rejected step ran into, to
    /// model them one-sided (`max(0, a + JΔ)`) where they are off.
    fn hinge_arguments(
        &self,
        _states: &DMatrix<f64>,
        _values: &mut [f64],
        _jacobians: &mut [DMatrix<f64>],
    ) -> bool {
        false
    }

    /// Evaluate the unwhitened residual `h(x)` into `residual` (`dim()` long). `states` is
    /// the `D × (N+1)` matrix of all states (column `i` = state `i`). When `jacobians` is
    /// given (`keys().len()` matrices of `dim() × D`), fill `∂h/∂x_key` for each key.
    fn evaluate(
        &self,
        states: &DMatrix<f64>,
        residual: &mut [f64],
        jacobians: Option<&mut [DMatrix<f64>]>,
    );
}
