//! [`Factor`]: one term `½‖W h(x)‖²` of the MAP objective, as GTSAM's noise-model factors.

use nalgebra::DMatrix;

use crate::noise::NoiseModel;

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
