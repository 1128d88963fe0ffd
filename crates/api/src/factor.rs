//! [`Factor`]: one term `½‖W h(x)‖²` of the MAP objective, as GTSAM's noise-model factors.

use nalgebra::DMatrix;

use crate::noise::NoiseModel;

/// How a solver that handles constraints (an SQP) may enforce a factor as hard
/// constraints instead of as a cost, as its [`FactorStructure`] says. Solvers without
/// constraints ignore it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ConstraintKind {
    /// `h(x) = 0`: the residual itself is held at zero (start, goal).
    Equality,
    /// `g(x) ≥ margin` row by row, with the clearance `g` (signed distance minus sphere
    /// radius, one row per residual row) from [`ClearanceRows::clearance`]; the margin is
    /// the solver's choice.
    Clearance,
}

/// Whether a smooth or affine factor is only a cost, or a constraint a constrained
/// solver may hold at zero instead.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FactorRole {
    /// A term of the cost for every solver.
    Cost,
    /// `h(x) = 0` for a constrained solver (start, goal); a cost for the others.
    Equality,
}

/// What a factor is, for the solvers: declared once, by [`Factor::structure`], which
/// every factor must implement (there is no default to forget).
#[derive(Clone, Copy)]
pub enum FactorStructure<'a> {
    /// The residual is affine in the states: Gauss-Newton is exact for it, and its
    /// Jacobians are constant (solvers evaluate them once).
    Affine(FactorRole),
    /// Any other smooth residual (forward kinematics, a custom nonlinear event).
    Smooth(FactorRole),
    /// Every row is a hinge `h_i = max(0, a_i(x))`, the arguments `a_i` from
    /// [`HingeRows::arguments`]; a row that evaluates to exactly zero has a zero Jacobian
    /// row (solvers skip it). A joint limit.
    Hinge(&'a dyn HingeRows),
    /// Hinge rows on a clearance, `h_i = max(0, margin − g_i(x))` with `g_i` from
    /// [`ClearanceRows::clearance`]: a constrained solver may hold `g_i ≥` its own margin
    /// instead. The collision hinge.
    Clearance(&'a dyn ClearanceRows),
}

/// The arguments of a [`FactorStructure::Hinge`] factor's rows.
pub trait HingeRows {
    /// The unwhitened arguments `a_i(x)` of every row into `values` (`dim()` long;
    /// negative where a row is off: how far it is from switching on) and their Jacobians
    /// into `jacobians` (`keys().len()` matrices of `dim() × D`). Gauss-Newton asks for
    /// the hinges a rejected step ran into, to model them one-sided (`max(0, a + JΔ)`)
    /// where they are off.
    fn arguments(&self, states: &DMatrix<f64>, values: &mut [f64], jacobians: &mut [DMatrix<f64>]);
}

/// The clearance of a [`FactorStructure::Clearance`] factor's rows.
pub trait ClearanceRows {
    /// The margin `ε` of the hinge rows `max(0, ε − g_i(x))`.
    fn margin(&self) -> f64;

    /// The clearance `g(x)` of every row into `values` (`dim()` long), wanted `≥` a
    /// margin, and when asked its Jacobians (`keys().len()` matrices of `dim() × D`).
    fn clearance(
        &self,
        states: &DMatrix<f64>,
        values: &mut [f64],
        jacobians: Option<&mut [DMatrix<f64>]>,
    );
}

impl FactorStructure<'_> {
    /// Whether the residual is affine in the states.
    pub fn is_affine(&self) -> bool {
        matches!(self, FactorStructure::Affine(_))
    }

    /// Whether the rows are hinges (zero rows are inactive, with zero Jacobian rows).
    pub fn is_hinge(&self) -> bool {
        matches!(
            self,
            FactorStructure::Hinge(_) | FactorStructure::Clearance(_)
        )
    }

    /// Whether (and how) a constrained solver may enforce the factor as hard
    /// constraints; `None`: a cost for every solver.
    pub fn constraint_kind(&self) -> Option<ConstraintKind> {
        match self {
            FactorStructure::Affine(FactorRole::Equality)
            | FactorStructure::Smooth(FactorRole::Equality) => Some(ConstraintKind::Equality),
            FactorStructure::Clearance(_) => Some(ConstraintKind::Clearance),
            _ => None,
        }
    }

    /// The clearance rows, for a [`FactorStructure::Clearance`] factor.
    pub fn clearance(&self) -> Option<&dyn ClearanceRows> {
        match self {
            FactorStructure::Clearance(c) => Some(*c),
            _ => None,
        }
    }

    /// For a hinge factor: the unwhitened arguments `a_i(x)` of its rows and their
    /// Jacobians ([`HingeRows::arguments`]; for a clearance `ε − g`, `−∂g/∂x`). Returns
    /// whether the factor is a hinge (else the outputs are untouched).
    pub fn hinge_arguments(
        &self,
        states: &DMatrix<f64>,
        values: &mut [f64],
        jacobians: &mut [DMatrix<f64>],
    ) -> bool {
        match self {
            FactorStructure::Hinge(h) => h.arguments(states, values, jacobians),
            FactorStructure::Clearance(c) => {
                c.clearance(states, values, Some(jacobians));
                let eps = c.margin();
                values.iter_mut().for_each(|v| *v = eps - *v);
                jacobians.iter_mut().for_each(|j| j.neg_mut());
            }
            _ => return false,
        }
        true
    }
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

    /// What the factor is for the solvers: affine, smooth, or hinge rows (and whether a
    /// constrained solver may enforce it). A wrong declaration is a wrong answer: a
    /// factor declared affine is linearised once, and a hinge's zero rows are skipped.
    fn structure(&self) -> FactorStructure<'_>;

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
